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

double Args::number(const std::string& k, double fallback) const {
  auto v = get(k);
  if (!v) return fallback;
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v->size() || !std::isfinite(x)) throw Error(k + ": '" + *v + "' is not a number");
  return x;
}

int Args::integer(const std::string& k, int fallback) const {
  const double x = number(k, fallback);
  if (x != std::floor(x) || std::abs(x) > 1e9) throw Error(k + ": '" + *get(k) + "' is not an integer");
  return int(x);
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
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw Error(option + ": '" + s + "' is not WIDTHxHEIGHT (1..16384)");
  return {w, h};
}

std::vector<std::pair<int, int>> parseSizes(const std::string& list, const std::string& option) {
  if (list.empty() || list.back() == ',') throw Error(option + ": '" + list + "' is not WIDTHxHEIGHT,... (1..16384)");
  std::vector<std::pair<int, int>> sizes;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) sizes.push_back(parseSize(item, option));
  return sizes;
}

}  // namespace tc::cli
