#pragma once
// The one exception type that crosses module edges for bad input, I/O and decode failures.
// The CLI catches it and prints what() as a single line; programmer errors use assert.

#include <stdexcept>
#include <string>

namespace tc {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "FILE: problem" — every user-facing message names the file it is about.
inline Error fileError(const std::string& file, const std::string& problem) { return Error(file + ": " + problem); }

}  // namespace tc
