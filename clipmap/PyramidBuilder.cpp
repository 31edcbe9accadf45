#include "clipmap/PyramidBuilder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include "clipmap/Crc32.h"
#include "clipmap/Manifest.h"
#include "clipmap/StoreDirectory.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"

namespace tc::clipmap {

namespace fs = std::filesystem;

void reduceMax2x2(const float* child, int64_t childW, int64_t childRows, float* parent) {
  const int64_t pw = (childW + 1) / 2, ph = (childRows + 1) / 2;
  for (int64_t pr = 0; pr < ph; ++pr) {
    const float* r0 = child + 2 * pr * childW;
    const float* r1 = 2 * pr + 1 < childRows ? r0 + childW : nullptr;
    float* out = parent + pr * pw;
    for (int64_t pc = 0; pc < pw; ++pc) {
      const int64_t c0 = 2 * pc, c1 = 2 * pc + 1;
      // fmax returns the other operand when one is NaN, so nodata never wins.
      float m = r0[c0];
      if (c1 < childW) m = std::fmax(m, r0[c1]);
      if (r1) {
        m = std::fmax(m, r1[c0]);
        if (c1 < childW) m = std::fmax(m, r1[c1]);
      }
      out[pc] = m;
    }
  }
}

namespace {

class ScopedFd {
 public:
  explicit ScopedFd(int fd = -1) : fd_(fd) {}
  ScopedFd(ScopedFd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  ScopedFd& operator=(ScopedFd&& o) noexcept {
    if (this != &o) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  ~ScopedFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

void writeAll(int fd, const void* data, size_t bytes, off_t off, const std::string& path) {
  const auto* p = static_cast<const char*>(data);
  size_t done = 0;
  while (done < bytes) {
    const ssize_t w = ::pwrite(fd, p + done, bytes - done, off + off_t(done));
    if (w <= 0) throw fileError(path, std::string("write failed: ") + std::strerror(errno));
    done += size_t(w);
  }
}

/// Checksums and writes finished tiles on worker threads, so the disk and the CRC overlap the
/// source read and the 2x2 reduction. Bounded queue (back-pressure); the first worker error is
/// rethrown to the builder's thread at the next submit() or at finish().
class TileWriter {
 public:
  TileWriter(int threads, size_t maxQueued, Codec codec, int zstdLevel)
      : max_(maxQueued), codec_(codec), level_(zstdLevel) {
    for (int i = 0; i < threads; ++i) pool_.emplace_back([this] { work(); });
  }
  ~TileWriter() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
      jobs_.clear();  // an aborted build: what is queued no longer matters
    }
    cv_.notify_all();
    for (auto& t : pool_) t.join();
  }
  /// Writes the tile at `off` (raw), or encoded at the end of its level file (`fileEnd`, kept
  /// under the writer's lock), recording where in `info`.
  /// `encoded`: the tile already encoded (lerc, on the builder's thread); else encoded here.
  void submit(int fd, off_t off, std::vector<float> texels, TileInfo* info, const std::string* path, uint64_t* fileEnd,
              std::vector<char> encoded = {}) {
    std::unique_lock<std::mutex> lock(mu_);
    space_.wait(lock, [&] { return jobs_.size() < max_ || !error_.empty(); });
    if (!error_.empty()) throw Error(error_);
    jobs_.push_back({fd, off, std::move(texels), info, path, fileEnd, std::move(encoded)});
    lock.unlock();
    cv_.notify_one();
  }
  /// A tile buffer of n texels, recycled from a written tile where one is free (its contents
  /// are stale: the caller writes every texel). Fresh 1 MiB buffers cost a page fault a page.
  std::vector<float> buffer(size_t n) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!free_.empty()) {
        std::vector<float> b = std::move(free_.back());
        free_.pop_back();
        if (b.size() == n) return b;
      }
    }
    return std::vector<float>(n);
  }
  void finish() {
    std::unique_lock<std::mutex> lock(mu_);
    space_.wait(lock, [&] { return (jobs_.empty() && busy_ == 0) || !error_.empty(); });
    if (!error_.empty()) throw Error(error_);
  }

 private:
  struct Job {
    int fd;
    off_t off;
    std::vector<float> texels;
    TileInfo* info;
    const std::string* path;
    uint64_t* fileEnd;
    std::vector<char> encoded;
  };
  void work() {
    for (;;) {
      Job j;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        j = std::move(jobs_.front());
        jobs_.pop_front();
        ++busy_;
      }
      space_.notify_all();
      std::string err;
      try {
        const size_t bytes = j.texels.size() * sizeof(float);
        j.info->crc = crc32(j.texels.data(), bytes);  // each job owns its own TileInfo entry
        if (codec_ == Codec::Raw) {
          writeAll(j.fd, j.texels.data(), bytes, j.off, *j.path);
        } else {
          const std::vector<char> enc = j.encoded.empty() ? encodeTile(codec_, j.texels.data(), bytes, 0, 0, 0, level_)
                                                        : std::move(j.encoded);
          uint64_t at = 0;
          {
            std::lock_guard<std::mutex> lock(mu_);
            at = *j.fileEnd;
            *j.fileEnd += enc.size();
          }
          j.info->offset = at;
          j.info->length = uint32_t(enc.size());
          writeAll(j.fd, enc.data(), enc.size(), off_t(at), *j.path);
        }
      } catch (const std::exception& e) {
        err = e.what();
      }
      {
        std::lock_guard<std::mutex> lock(mu_);
        --busy_;
        if (!err.empty() && error_.empty()) error_ = err;
        if (free_.size() < max_ / 2) free_.push_back(std::move(j.texels));
      }
      space_.notify_all();
    }
  }
  size_t max_;
  Codec codec_;
  int level_;
  std::mutex mu_;
  std::condition_variable cv_, space_;
  std::deque<Job> jobs_;
  std::vector<std::vector<float>> free_;  ///< written tiles' buffers, for buffer()
  int busy_ = 0;
  bool stop_ = false;
  std::string error_;
  std::vector<std::thread> pool_;
};

struct Level {
  LevelInfo info;
  std::vector<float> band;  ///< info.width x tileH texels of the current tile row
  int64_t rowsInBand = 0;
  int nextTileRow = 0;
  ScopedFd fd;
  std::string path;
  uint64_t fileEnd = 0;  ///< with a codec: the bytes of encoded tiles written so far
};

class Builder {
 public:
  Builder(layers::RasterSource& src, const std::string& dir, const BuildOptions& opt)
      : src_(src), dir_(dir), opt_(opt) {
    const geo::Georef& g = src.georef();
    m_.source = src.name();
    m_.crs = g.crs();
    m_.datum = opt.heightDatum.value_or(src.heightDatum());
    m_.transform = g.transform();
    m_.width = g.width();
    m_.height = g.height();
    m_.tileW = m_.tileH = opt.tileSize;
    const int L = levelCountFor(m_.width, m_.height, m_.tileW, m_.tileH);
    for (int l = 0; l < L; ++l) {
      Level lv;
      lv.info = levelInfoFor(m_.width, m_.height, m_.tileW, m_.tileH, l);
      lv.band.resize(size_t(lv.info.width) * size_t(m_.tileH));
      lv.path = dir + "/" + levelFileName(l);
      lv.fd = ScopedFd(::open(lv.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
      if (lv.fd.get() < 0) throw fileError(lv.path, std::string("cannot create: ") + std::strerror(errno));
      const off_t size = opt.codec == Codec::Raw ? off_t(uint64_t(lv.info.tilesX) * uint64_t(lv.info.tilesY) * m_.tileBytes()) : 0;
      if (::ftruncate(lv.fd.get(), size) != 0)
        throw fileError(lv.path, std::string("cannot size: ") + std::strerror(errno));
      m_.levels.push_back(lv.info);
      m_.tiles.emplace_back(size_t(lv.info.tilesX) * size_t(lv.info.tilesY));
      levels_.push_back(std::move(lv));
    }
    m_.codec = opt.codec;
    m_.codecMaxError = opt.codec == Codec::Lerc ? opt.maxError : 0;
    // Every core: with a codec the writers encode (zstd) as well as checksum and write.
    const int cores = std::clamp(int(std::thread::hardware_concurrency()), 2, 64);
    writer_ = std::make_unique<TileWriter>(cores, size_t(4 * cores), opt.codec, opt.zstdLevel);
  }

  BuildStats run() {
    Level& l0 = levels_[0];
    // The source is read a band ahead on its own thread (decoding, converting), while this one
    // cuts, reduces and hands out the band before it.
    auto rowsOf = [&](int ty) { return std::min<int64_t>(m_.tileH, m_.height - int64_t(ty) * m_.tileH); };
    std::vector<float> ahead(l0.band.size());
    auto readBand = [&](int ty) { src_.readRows(int64_t(ty) * m_.tileH, rowsOf(ty), ahead.data()); };
    std::future<void> reading = std::async(std::launch::async, readBand, 0);
    for (int ty = 0; ty < l0.info.tilesY; ++ty) {
      reading.get();
      std::swap(l0.band, ahead);
      if (opt_.cancel && opt_.cancel->load()) throw Error(dir_ + ": build interrupted");
      if (ty + 1 < l0.info.tilesY) reading = std::async(std::launch::async, readBand, ty + 1);
      l0.rowsInBand = rowsOf(ty);
      emitBand(0);
      if (opt_.progress) opt_.progress(int64_t(ty) * m_.tileH + rowsOf(ty), m_.height);
    }
    writer_->finish();  // every tile written and its CRC known before the manifest
    // H_min from level 0 (mins of maxes above it are not mins), H_max from the top tile.
    double hmin = std::numeric_limits<double>::infinity();
    for (const TileInfo& t : m_.tiles[0])
      if (!std::isnan(t.minM)) hmin = std::min(hmin, double(t.minM));
    const TileInfo& top = m_.tiles.back()[0];
    if (std::isnan(top.maxM)) throw fileError(src_.name(), "contains no valid samples (all nodata)");
    m_.hMinM = hmin;
    m_.hMaxM = top.maxM;
    for (Level& lv : levels_)
      if (::fsync(lv.fd.get()) != 0) throw fileError(lv.path, "fsync failed");
    const std::string text = m_.serialize();
    geo::writeFileAtomically(dir_ + "/" + kManifestName, text);
    BuildStats st;
    st.levels = m_.levelCount();
    for (const auto& t : m_.tiles) st.tiles += int64_t(t.size());
    st.bytes = text.size();
    for (const Level& lv : levels_) st.bytes += m_.codec == Codec::Raw ? uint64_t(lv.info.tilesX) * uint64_t(lv.info.tilesY) * m_.tileBytes() : lv.fileEnd;
    st.rawBytes = uint64_t(st.tiles) * m_.tileBytes() + text.size();
    st.hMinM = m_.hMinM;
    st.hMaxM = m_.hMaxM;
    st.maxErrorM = maxErrorM_;
    return st;
  }

 private:
  /// Encodes a tile with lerc and replaces it by what decodes. Level 0 within the max error e of
  /// the source (the largest error seen kept); a coarser level lifted by e before encoding, so
  /// that each decoded sample is at least the max of its decoded children (retried lifted a
  /// little more where float rounding left one below).
  /// Thread-safe (each tile on its own): the level-0 error seen goes to `maxErr`.
  std::vector<char> lercTile(int l, std::vector<float>& tile, double& maxErr) const {
    const size_t bytes = tile.size() * sizeof(float);
    const double e = opt_.maxError;
    thread_local std::vector<float> in, out;
    thread_local std::vector<char> scratch;
    in.resize(tile.size());
    out.resize(tile.size());
    for (int attempt = 0; attempt < 4; ++attempt) {
      const double lift = l == 0 ? 0.0 : e * (1.0 + 0.25 * attempt) + 1e-4 * attempt;
      for (size_t i = 0; i < tile.size(); ++i) in[i] = std::isnan(tile[i]) ? tile[i] : float(double(tile[i]) + lift);
      std::vector<char> enc = encodeTile(Codec::Lerc, in.data(), bytes, m_.tileW, m_.tileH, e);
      if (!decodeTile(Codec::Lerc, enc.data(), enc.size(), out.data(), bytes, scratch))
        throw fileError(src_.name(), "lerc cannot decode a tile it encoded");
      bool bounds = true;
      double err = 0;
      for (size_t i = 0; i < tile.size(); ++i) {
        if (std::isnan(tile[i]) != std::isnan(out[i])) throw fileError(src_.name(), "lerc lost a tile's nodata mask");
        if (std::isnan(tile[i])) continue;
        err = std::max(err, std::abs(double(out[i]) - double(tile[i])));
        bounds = bounds && out[i] >= tile[i];
      }
      if (l == 0 || bounds) {
        if (l == 0) maxErr = std::max(maxErr, err);
        std::copy(out.begin(), out.end(), tile.begin());
        return enc;
      }
    }
    throw fileError(src_.name(), "lerc cannot keep a coarser level above its children; build with a smaller max error");
  }

  void emitBand(int l) {
    Level& lv = levels_[size_t(l)];
    const int ty = lv.nextTileRow;
    const int64_t rows = lv.rowsInBand;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int nx = lv.info.tilesX;
    std::vector<std::vector<float>> tiles(static_cast<size_t>(nx));
    for (int tx = 0; tx < nx; ++tx) {
      std::vector<float>& tile = tiles[size_t(tx)] = writer_->buffer(size_t(m_.tileW) * size_t(m_.tileH));
      const int64_t col0 = int64_t(tx) * m_.tileW;
      const int64_t cols = std::min<int64_t>(m_.tileW, lv.info.width - col0);
      for (int64_t r = 0; r < m_.tileH; ++r) {
        float* dst = tile.data() + r * m_.tileW;
        if (r < rows) {
          std::copy_n(lv.band.data() + r * lv.info.width + col0, cols, dst);
          std::fill(dst + cols, dst + m_.tileW, nan);  // padding beyond the grid
        } else {
          std::fill(dst, dst + m_.tileW, nan);
        }
      }
    }
    // Lossy: what readers will decode replaces each tile here and in the band, so the tiles'
    // ranges and the parent level come from it. The band's tiles are encoded on every core.
    std::vector<std::vector<char>> encoded(static_cast<size_t>(nx));
    if (m_.codec == Codec::Lerc) {
      std::atomic<int> next{0};
      std::vector<double> errs(static_cast<size_t>(nx), 0.0);
      std::mutex mu;
      std::string failure;
      auto work = [&] {
        for (int tx; (tx = next.fetch_add(1)) < nx;) {
          try {
            encoded[size_t(tx)] = lercTile(l, tiles[size_t(tx)], errs[size_t(tx)]);
          } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mu);
            if (failure.empty()) failure = e.what();
          }
        }
      };
      const int threads = std::min(nx, std::clamp(int(std::thread::hardware_concurrency()), 1, 64));
      std::vector<std::thread> pool;
      for (int k = 1; k < threads; ++k) pool.emplace_back(work);
      work();
      for (std::thread& t : pool) t.join();
      if (!failure.empty()) throw Error(failure);
      for (double e : errs) maxErrorM_ = std::max(maxErrorM_, e);
    }
    for (int tx = 0; tx < nx; ++tx) {
      std::vector<float>& tile = tiles[size_t(tx)];
      const int64_t col0 = int64_t(tx) * m_.tileW;
      const int64_t cols = std::min<int64_t>(m_.tileW, lv.info.width - col0);
      float mn = std::numeric_limits<float>::infinity(), mx = -mn;
      for (int64_t r = 0; r < rows; ++r) {
        const float* t = tile.data() + r * m_.tileW;
        if (m_.codec == Codec::Lerc) std::copy_n(t, cols, lv.band.data() + r * lv.info.width + col0);
        for (int64_t c = 0; c < cols; ++c)
          if (!std::isnan(t[c])) {
            mn = std::min(mn, t[c]);
            mx = std::max(mx, t[c]);
          }
      }
      TileInfo& ti = m_.tiles[size_t(l)][size_t(ty) * size_t(lv.info.tilesX) + size_t(tx)];
      ti.minM = mn <= mx ? mn : nan;
      ti.maxM = mn <= mx ? mx : nan;
      const off_t off = off_t((uint64_t(ty) * uint64_t(lv.info.tilesX) + uint64_t(tx)) * m_.tileBytes());
      writer_->submit(lv.fd.get(), off, std::move(tile), &ti, &lv.path, &lv.fileEnd, std::move(encoded[size_t(tx)]));
    }
    if (size_t(l) + 1 < levels_.size()) {
      Level& up = levels_[size_t(l) + 1];
      // tileH is even and every band but a level's last has tileH rows, so child band ty lands
      // in rows [(ty % 2) * tileH/2, ...) of the parent band.
      reduceMax2x2(lv.band.data(), lv.info.width, rows, up.band.data() + up.rowsInBand * up.info.width);
      up.rowsInBand += (rows + 1) / 2;
      const int64_t upDone = int64_t(up.nextTileRow) * m_.tileH + up.rowsInBand;
      if (up.rowsInBand == m_.tileH || upDone == up.info.height) emitBand(l + 1);
    }
    lv.rowsInBand = 0;
    lv.nextTileRow++;
  }

  layers::RasterSource& src_;
  std::string dir_;
  const BuildOptions& opt_;
  Manifest m_;
  std::vector<Level> levels_;
  double maxErrorM_ = 0;  ///< lerc: level 0's largest error so far
  std::unique_ptr<TileWriter> writer_;  // declared last: joined before the level files close
};

}  // namespace

void publishDirectory(const std::string& tmp, const std::string& outDir, bool replace) {
  std::error_code ec;
  const std::string parent = fs::path(outDir).parent_path().empty() ? "." : fs::path(outDir).parent_path().string();
  if (replace) {
    // One atomic swap: at every moment outDir is a complete store, the old or the new one; tmp
    // (a *.partial-* name, never opened) then holds the old store and is removed.
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, outDir.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(tmp, ec);
      geo::syncDirectory(parent);
      return;
    }
    // A file system without RENAME_EXCHANGE: the old store aside, the new one in, and the old
    // one back if that fails (it was removed even then before issue 11).
    const std::string old = outDir + ".old-" + std::to_string(::getpid());
    fs::rename(outDir, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      throw fileError(outDir, "cannot replace: " + ec.message());
    }
    fs::rename(tmp, outDir, ec);
    if (ec) {
      std::error_code ec2;
      fs::rename(old, outDir, ec2);
      fs::remove_all(tmp, ec2);
      throw fileError(outDir, "cannot move the finished store into place (the old one is kept): " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(tmp, outDir, ec);
    if (ec) {
      std::error_code ec2;
      fs::remove_all(tmp, ec2);
      throw fileError(outDir, "cannot move the finished store into place: " + ec.message());
    }
  }
  geo::syncDirectory(parent);
}

BuildStats buildAtomically(const std::string& outDirIn, bool force,
                           const std::function<BuildStats(const std::string& tmp)>& build) {
  std::string outDir = outDirIn;
  while (outDir.size() > 1 && outDir.back() == '/') outDir.pop_back();
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(outDir, ec));
  if (exists && !force) throw fileError(outDir, "already exists (use --force to replace it)");
  if (exists) requireReplaceableStore(outDir);  // --force never deletes what is not a store
  const std::string tmp = outDir + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec)) throw fileError(tmp, "cannot create directory: " + ec.message());
  BuildStats st;
  try {
    st = build(tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  publishDirectory(tmp, outDir, exists);
  return st;
}

BuildStats buildStore(layers::RasterSource& source, const std::string& outDir, const BuildOptions& opt) {
  if (opt.tileSize < 16 || opt.tileSize > 8192 || opt.tileSize % 2)
    throw Error("--tile-size must be even and in 16..8192");
  std::error_code ec;
  const bool replacing = opt.force && fs::exists(fs::symlink_status(outDir, ec));
  if (replacing) checkColorLayersFit(outDir, source.georef().crs());  // before the work, not after
  return buildAtomically(outDir, opt.force, [&](const std::string& tmp) {
    BuildStats st;
    {
      Builder b(source, tmp, opt);
      st = b.run();
    }
    if (replacing) carryColorLayers(outDir, tmp);  // a --force rebuild keeps the colour layers
    if (opt.beforePublish) opt.beforePublish(tmp);
    if (opt.cancel && opt.cancel->load()) throw Error(outDir + ": build interrupted");
    return st;
  });
}

}  // namespace tc::clipmap
