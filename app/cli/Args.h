#pragma once
// Minimal command-line parsing for the terracast subcommands: positionals, "--name value",
// "--name=value" and flags. Unknown options are errors (tc::Error).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "geo/Number.h"

namespace tc::cli {

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::set<std::string> flags;

  bool has(const std::string& k) const { return values.count(k) || flags.count(k); }
  std::optional<std::string> get(const std::string& k) const;
  /// Option `k` as a number within `range` (geo::parseNumber: strict, finite; "" is not 0), or
  /// `fallback` when not given; tc::Error "K: 'TEXT' is not a number in LO..HI UNIT".
  double number(const std::string& k, double fallback, const geo::NumberRange& range) const;
  /// The same for an integer option within [lo, hi].
  int integer(const std::string& k, int fallback, int lo, int hi, const char* unit = "") const;
};

Args parseArgs(const std::vector<std::string>& argv, const std::set<std::string>& valued,
               const std::set<std::string>& flags);

/// "WxH" -> (W, H); throws tc::Error naming `option`.
std::pair<int, int> parseSize(const std::string& s, const std::string& option = "--size");
/// "WxH,WxH,..." -> sizes; throws tc::Error naming `option`.
std::vector<std::pair<int, int>> parseSizes(const std::string& list, const std::string& option = "--sizes");
/// The paper's three resolutions (the benches' default --sizes).
inline constexpr const char* kPaperSizes = "1024x768,1280x1024,1920x1080";

}  // namespace tc::cli
