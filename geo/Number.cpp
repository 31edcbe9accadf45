#include "geo/Number.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "geo/Error.h"

namespace tc::geo {

namespace {
/// Bounds for messages: "0.01", "1e+09", "-360" (%g: short, and what the viewer always printed).
std::string bound(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

std::optional<double> parseFinite(std::string_view text) {
  // A leading '+' is what people type; from_chars takes only '-'.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string NumberRange::describe() const {
  return std::string(integer ? "an integer" : "a number") + " in " + bound(lo) + ".." + bound(hi) +
         (*unit ? std::string(" ") + unit : "");
}

double parseNumber(std::string_view what, std::string_view text, const NumberRange& range) {
  const std::optional<double> v = parseFinite(text);
  if (!v || !(*v >= range.lo && *v <= range.hi) || (range.integer && *v != std::floor(*v)))
    throw Error(std::string(what) + " '" + std::string(text) + "' is not " + range.describe());
  return *v;
}

int64_t parseInteger(std::string_view what, std::string_view text, int64_t lo, int64_t hi, const char* unit) {
  // Within +-2^53 every integer is exact as a double; the ranges here are far smaller.
  return int64_t(parseNumber(what, text, {double(lo), double(hi), unit, true}));
}

}  // namespace tc::geo
