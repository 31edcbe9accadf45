#include "app/cli/Args.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "geo/Error.h"

namespace tc::cli {

std::optional<std::string> Args::get(const std::string& k) const {
  auto it = values.find(k);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

double Args::number(const std::string& k, double fallback, const geo::NumberRange& range) const {
  const auto v = get(k);
  return v ? geo::parseNumber(k + ":", *v, range) : fallback;
}

int Args::integer(const std::string& k, int fallback, int lo, int hi, const char* unit) const {
  const auto v = get(k);
  return v ? int(geo::parseInteger(k + ":", *v, lo, hi, unit)) : fallback;
}

Args parseArgs(const std::vector<std::string>& argv, const std::set<std::string>& valued,
               const std::set<std::string>& flags) {
  Args a;
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(s[1]) || s[1] == '.'))) {
      std::string key = s, val;
      bool inl = false;
      if (auto eq = s.find('='); eq != std::string::npos) {
        key = s.substr(0, eq);
        val = s.substr(eq + 1);
        inl = true;
      }
      if (valued.count(key)) {
        if (!inl) {
          if (i + 1 >= argv.size()) throw Error(key + " needs a value");
          val = argv[++i];
        }
        a.values[key] = val;
      } else if (flags.count(key) && !inl) {
        a.flags.insert(key);
      } else {
        throw Error("unknown option " + key);
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

std::pair<int, int> parseSize(const std::string& s, const std::string& option) {
  const size_t x = s.find('x');
  const std::optional<double> w = geo::parseFinite(std::string_view(s).substr(0, x)),
                              h = x == std::string::npos ? std::nullopt : geo::parseFinite(s.substr(x + 1));
  auto side = [](std::optional<double> v) { return v && *v == std::floor(*v) && *v >= 1 && *v <= 16384; };
  if (!side(w) || !side(h)) throw Error(option + ": '" + s + "' is not WIDTHxHEIGHT (1..16384)");
  return {int(*w), int(*h)};
}

std::vector<std::pair<int, int>> parseSizes(const std::string& list, const std::string& option) {
  if (list.empty() || list.back() == ',') throw Error(option + ": '" + list + "' is not WIDTHxHEIGHT,... (1..16384)");
  std::vector<std::pair<int, int>> sizes;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) sizes.push_back(parseSize(item, option));
  return sizes;
}

}  // namespace tc::cli
