#pragma once
// One fuzz target (tests/fuzz/fuzz_*.cpp): a function of the input's bytes that must end in a
// result or a tc::Error. Anything else — another exception, a sanitizer report, a crash — is a
// finding. Built two ways (tests/fuzz/CMakeLists.txt): with -DTC_FUZZ=ON under clang, each target
// is its own libFuzzer binary (TC_FUZZ_LIBFUZZER defined: the macro exports
// LLVMFuzzerTestOneInput); in every build, all targets link into fuzz_replay, which runs the
// files of tests/corpus/<target>/ through the same functions (ctest fuzz_corpus_*).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "geo/Error.h"

namespace tc::fuzz {

using TargetFn = int (*)(const uint8_t* data, size_t size);
/// Registers a target for fuzz_replay (static initialisation; returns true).
bool registerTarget(const char* name, TargetFn fn);

/// Runs f; a tc::Error is a fine outcome, any other exception aborts (a finding).
template <class F>
int guarded(F&& f) {
  try {
    f();
  } catch (const tc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: an exception other than tc::Error escaped: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: a non-std exception escaped\n");
    std::abort();
  }
  return 0;
}

/// A property the target checks on a result it accepted (abort with a message when false).
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: check failed: %s\n", what);
    std::abort();
  }
}

inline std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

}  // namespace tc::fuzz

#ifdef TC_FUZZ_LIBFUZZER
#define TC_FUZZ_TARGET(name)                                                                   \
  static int tcFuzz_##name(const uint8_t* data, size_t size);                                  \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {                    \
    return tcFuzz_##name(data, size);                                                          \
  }                                                                                            \
  static int tcFuzz_##name(const uint8_t* data, size_t size)
#else
#define TC_FUZZ_TARGET(name)                                                                   \
  static int tcFuzz_##name(const uint8_t* data, size_t size);                                  \
  [[maybe_unused]] static const bool tcFuzzRegistered_##name = tc::fuzz::registerTarget(#name, tcFuzz_##name); \
  static int tcFuzz_##name(const uint8_t* data, size_t size)
#endif
