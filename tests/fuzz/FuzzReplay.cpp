// fuzz_replay TARGET PATH...: runs every file under each PATH (a file or a directory, recursively,
// in name order) through fuzz target TARGET, as the libFuzzer binary would run one input. A
// finding aborts (the ctest fails); the normal build replays tests/corpus/ this way without clang.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <vector>

#include "tests/fuzz/FuzzTarget.h"

namespace tc::fuzz {

namespace {
std::map<std::string, TargetFn>& targets() {
  static std::map<std::string, TargetFn> t;
  return t;
}
}  // namespace

bool registerTarget(const char* name, TargetFn fn) {
  targets()[name] = fn;
  return true;
}

}  // namespace tc::fuzz

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const auto& targets = tc::fuzz::targets();
  if (argc < 3 || !targets.count(argv[1])) {
    std::cerr << "usage: fuzz_replay TARGET PATH... (targets:";
    for (const auto& [name, fn] : targets) std::cerr << " " << name;
    std::cerr << ")\n";
    return 2;
  }
  const tc::fuzz::TargetFn fn = targets.at(argv[1]);
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::cerr << "fuzz_replay: " << p.string() << ": no such file or directory\n";
      return 2;
    }
  }
  if (files.empty()) {
    std::cerr << "fuzz_replay: no input files\n";
    return 2;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::cerr << "fuzz_replay " << argv[1] << ": " << f.string() << "\n";
    fn(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << files.size() << " files replayed through " << argv[1] << ", no finding\n";
  return 0;
}
