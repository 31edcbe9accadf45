#include "clipmap/TileLoader.h"

#include <algorithm>

namespace tc::clipmap {

TileLoader::TileLoader(const Store& store, int workers, const LoadModel& model) : store_(store), model_(model) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { run(); });
}

TileLoader::~TileLoader() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    queue_.clear();
    work_.clear();
  }
  cv_.notify_all();
  readyCv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void TileLoader::submit(const TileRequest& r) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto at = std::upper_bound(queue_.begin(), queue_.end(), r.priority,
                                     [](double p, const TileRequest& q) { return p < q.priority; });
    queue_.insert(at, r);
  }
  cv_.notify_one();
}

bool TileLoader::cancel(const TileKey& key) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = std::find_if(queue_.begin(), queue_.end(), [&](const TileRequest& q) { return q.key == key; });
  if (it == queue_.end()) return false;
  queue_.erase(it);
  return true;
}

std::vector<TileResult> TileLoader::poll() {
  std::unique_lock<std::mutex> lock(mu_);
  std::vector<TileResult> out;
  if (!model_.frameLocked) {
    out.swap(done_);
    return out;
  }
  // One frame of the model: start the next requests (made in earlier frames: they count as
  // started at the end of the last one), then hand back those due now, in the order they were
  // started (waiting for a worker that is behind).
  ++frame_;
  const uint64_t latency = uint64_t(std::max(1, model_.latencyFrames));
  for (int k = 0; k < std::max(1, model_.tilesPerFrame) && !queue_.empty(); ++k) {
    started_.push_back({queue_.front(), frame_ - 1 + latency, false, {}});
    queue_.pop_front();
    work_.push_back(startedBase_ + started_.size() - 1);
  }
  cv_.notify_all();
  while (!started_.empty() && started_.front().due <= frame_) {
    readyCv_.wait(lock, [&] { return stop_ || started_.front().ready; });
    if (stop_) break;
    out.push_back(std::move(started_.front().result));
    started_.pop_front();
    ++startedBase_;
  }
  return out;
}

size_t TileLoader::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size() + (model_.frameLocked ? started_.size() : inFlight_);
}

TileResult TileLoader::read(const TileRequest& req) const {
  const Manifest& m = store_.manifest();
  TileResult res;
  res.key = req.key;
  res.generation = req.generation;
  res.texels = std::make_shared<std::vector<float>>(size_t(m.tileW) * size_t(m.tileH));
  const auto [l, tx, ty] = req.key;
  res.status = store_.readTile(l, tx, ty, res.texels->data());
  if (res.status != TileStatus::Ok) res.texels.reset();
  return res;
}

void TileLoader::run() {
  for (;;) {
    TileRequest req;
    uint64_t seq = 0;  // Frames: the start's index
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (model_.frameLocked) {
        cv_.wait(lock, [&] { return stop_ || !work_.empty(); });
        if (stop_) return;
        seq = work_.front();
        work_.pop_front();
        req = started_[size_t(seq - startedBase_)].req;
      } else {
        cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        req = queue_.front();
        queue_.pop_front();
        ++inFlight_;
      }
    }
    // The read and the CRC check happen outside the lock: this is the slow part.
    TileResult res = read(req);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (model_.frameLocked) {
        // Still there: poll() waits for `ready` before it drops a start.
        Started& s = started_[size_t(seq - startedBase_)];
        s.result = std::move(res);
        s.ready = true;
      } else {
        --inFlight_;
        done_.push_back(std::move(res));
      }
    }
    if (model_.frameLocked) readyCv_.notify_all();
  }
}

}  // namespace tc::clipmap
