#pragma once
// Numbers typed by a user (command-line options, script arguments, camera poses): one strict
// parser, so that every number means the same everywhere — the whole text one finite decimal
// number (not empty, no spaces, no hex, no nan or inf), within a range the error names.
// Locale-independent (std::from_chars). Any thread.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tc::geo {

/// The whole of `text` as a finite decimal number ("-12.5", "1e-3", "+7", ".5"); nullopt for
/// anything else ("", " 1", "1 ", "0x10", "nan", "inf", "1e999", "1,5").
std::optional<double> parseFinite(std::string_view text);

/// The valid values of one number: [lo, hi] in `unit`, integers only if `integer`.
struct NumberRange {
  double lo, hi;
  const char* unit = "";
  bool integer = false;
  /// "a number in LO..HI UNIT" / "an integer in LO..HI UNIT".
  std::string describe() const;
};

/// `text` read strictly and checked against `range`; otherwise tc::Error
/// "WHAT 'TEXT' is not a number in LO..HI UNIT" (`what` e.g. "--step:" or "goto: RANGE").
double parseNumber(std::string_view what, std::string_view text, const NumberRange& range);

/// The same for an integer option: int64 within [lo, hi].
int64_t parseInteger(std::string_view what, std::string_view text, int64_t lo, int64_t hi, const char* unit = "");

}  // namespace tc::geo
