#pragma once
// Helpers shared by the tests: an in-memory height source, temporary directories, the data and
// store directories, and running the terracast binary.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "geo/Georef.h"
#include "layers/RasterSource.h"

namespace tc::test {

/// A height grid held in memory, north row first; NaN = nodata.
class MemorySource final : public layers::RasterSource {
 public:
  MemorySource(int64_t w, int64_t h, std::vector<float> data, double pixelM = 10.0)
      : data_(std::move(data)), name_("memory") {
    const geo::Crs crs = geo::Crs::utm(32, true, "test grid, UTM 32N");
    georef_ = geo::Georef(crs, {500000.0, pixelM, 6400000.0, -pixelM}, w, h);
  }
  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return name_; }
  void readRows(int64_t row0, int64_t count, float* dst) override {
    std::copy_n(data_.data() + row0 * width(), count * width(), dst);
    ++reads;
  }
  int reads = 0;

 private:
  std::vector<float> data_;
  std::string name_;
  geo::Georef georef_;
};

/// A fresh empty directory under the test temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tc-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The start of a command line that runs a windowed program on a virtual X server (Mesa GLX):
/// `xvfb-run` with its X authority file in `dir` (one of the test's TempDirs), so that xvfb-run
/// makes and removes no temporary directory of its own (its cleanup can fail after the program,
/// exit 5, hiding the program's exit status).
inline std::string xvfbRun(const TempDir& dir) {
  return "xvfb-run -a -f '" + dir / "Xauthority" + "' -s '-screen 0 1280x1024x24' ";
}

/// Root of the fetched real data (scripts/fetch_data.sh) and of the test stores.
/// $TC_DATA_DIR / $TC_STORE_DIR override the build-time paths (e.g. on the GPU device).
inline std::string dataDir() {
  const char* e = std::getenv("TC_DATA_DIR");
  return e ? e : TC_DATA_DIR;
}
inline std::string storeDir() {
  const char* e = std::getenv("TC_STORE_DIR");
  return e ? e : TC_STORE_DIR;
}

struct CmdResult {
  int rc = -1;
  std::string err, out;
};

/// Runs `terracast ARGS` (the binary under test, TC_TERRACAST) in directory cwd; ARGS is shell
/// text. Captures stdout and stderr (through cwd/stderr.txt).
inline CmdResult runTerracast(const std::string& args, const std::string& cwd,
                              const std::string& binary = TC_TERRACAST) {
  const std::string errFile = cwd + "/stderr.txt";
  const std::string cmd = "cd '" + cwd + "' && '" + binary + "' " + args + " 2>'" + errFile + "'";
  CmdResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream f(errFile);
  r.err.assign(std::istreambuf_iterator<char>(f), {});
  return r;
}

}  // namespace tc::test
