#pragma once
// The one exception type that crosses module edges for bad input, I/O and decode failures.
// The CLI catches it and prints what() as a single line; programmer errors use assert.

#include <stdexcept>
#include <string>
#include <string_view>

namespace tc {

/// `s` made safe to print on a terminal: printable ASCII and well-formed UTF-8 stay as they are;
/// control bytes (newline and escape included), C1 controls and bytes that are not UTF-8 become
/// `\xNN`. Idempotent. Text from files (a manifest's source path, a CPT's token, a GDAL message)
/// passes through here before anyone prints it, so a bad file cannot drive the terminal.
inline std::string printable(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  auto cont = [&](size_t i) { return i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80; };
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = 0;  // bytes of a well-formed, printable UTF-8 sequence starting at i
    if (c >= 0x20 && c < 0x7F) {
      n = 1;
    } else if (c >= 0xC2 && c <= 0xDF && cont(i + 1)) {
      n = (c == 0xC2 && static_cast<unsigned char>(s[i + 1]) < 0xA0) ? 0 : 2;  // C2 80..9F: C1 controls
    } else if (c >= 0xE0 && c <= 0xEF && cont(i + 1) && cont(i + 2)) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      n = (c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0) ? 0 : 3;  // overlong, surrogates
    } else if (c >= 0xF0 && c <= 0xF4 && cont(i + 1) && cont(i + 2) && cont(i + 3)) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      n = (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90) ? 0 : 4;  // overlong, > U+10FFFF
    }
    if (n > 0) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
      ++i;
    }
  }
  return out;
}

/// what() is always printable() text: one line, no control bytes.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(printable(what)) {}
  explicit Error(const char* what) : Error(std::string(what)) {}
};

/// "FILE: problem" — every user-facing message names the file it is about.
inline Error fileError(const std::string& file, const std::string& problem) { return Error(file + ": " + problem); }

}  // namespace tc
