#include "geo/Flight.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "geo/Error.h"
#include "geo/InputFile.h"

namespace tc::geo {

namespace {
double wrap180(double a) { return a - 360.0 * std::floor((a + 180.0) / 360.0); }
double lerpAngle(double a, double b, double f) { return a + wrap180(b - a) * f; }
std::string fmtNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

Flight Flight::fromKeyframes(std::vector<Keyframe> k, const std::string& name) {
  if (k.size() < 2) throw fileError(name, "a flight needs at least two keyframes");
  for (size_t i = 1; i < k.size(); ++i)
    if (!(k[i].t > k[i - 1].t)) throw fileError(name, "keyframe times must increase");
  Flight f;
  f.keys_ = std::move(k);
  return f;
}

Flight Flight::load(const std::string& path) {
  // A flight of a million keyframes is about 60 MiB of CSV.
  std::istringstream in(readInputFile(path, "flight file", uint64_t(256) << 20));
  return parse(in, path);
}

Flight Flight::parse(std::istream& in, const std::string& path) {
  std::vector<Keyframe> keys;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (keys.empty() && line.find_first_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos &&
        line.find("t") != std::string::npos && line.find("lat") != std::string::npos)
      continue;  // the header
    std::stringstream ss(line);
    std::string item;
    std::vector<double> v;
    while (std::getline(ss, item, ',')) {
      size_t used = 0;
      double x = NAN;
      try {
        x = std::stod(item, &used);
      } catch (const std::exception&) {
      }
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size() || !std::isfinite(x))
        throw fileError(path, "line " + std::to_string(lineNo) + ": '" + item + "' is not a number");
      v.push_back(x);
    }
    if (v.size() != 7)
      throw fileError(path, "line " + std::to_string(lineNo) +
                                ": expected t,lat,lon,alt,heading,pitch,roll (7 numbers), got " +
                                std::to_string(v.size()));
    if (std::abs(v[1]) > 90 || std::abs(v[5]) > 90)
      throw fileError(path, "line " + std::to_string(lineNo) + ": latitude or pitch outside [-90, 90]");
    // The sidecar's camera ranges (and a time span of ~30 years): beyond them the interpolation
    // overflows (1e308 - -1e308) and the poses become NaN.
    if (std::abs(v[0]) > 1e9 || std::abs(v[2]) > 1e3 || v[3] < -1e5 || v[3] > 1e9 || std::abs(v[4]) > 1e4 ||
        std::abs(v[6]) > 1e4)
      throw fileError(path, "line " + std::to_string(lineNo) +
                                ": t, lon, alt, heading or roll outside +-1e9 s, +-1000 deg, -1e5..1e9 m, +-1e4 deg");
    if (!keys.empty() && !(v[0] > keys.back().t))
      throw fileError(path, "line " + std::to_string(lineNo) + ": time " + fmtNumber(v[0]) + " does not increase");
    keys.push_back({v[0], {v[1], v[2], v[3], v[4], v[5], v[6]}});
  }
  return fromKeyframes(std::move(keys), path);
}

CameraPose Flight::at(double t) const {
  if (!(t > keys_.front().t)) return keys_.front().pose;  // NaN too (upper_bound needs an order)
  if (t >= keys_.back().t) return keys_.back().pose;
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t, [](double x, const Keyframe& k) { return x < k.t; });
  const Keyframe& b = *it;
  const Keyframe& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  CameraPose p;
  p.latDeg = a.pose.latDeg + (b.pose.latDeg - a.pose.latDeg) * f;
  p.lonDeg = wrap180(lerpAngle(a.pose.lonDeg, b.pose.lonDeg, f));
  p.altM = a.pose.altM + (b.pose.altM - a.pose.altM) * f;
  p.headingDeg = lerpAngle(a.pose.headingDeg, b.pose.headingDeg, f);
  p.pitchDeg = a.pose.pitchDeg + (b.pose.pitchDeg - a.pose.pitchDeg) * f;
  p.rollDeg = lerpAngle(a.pose.rollDeg, b.pose.rollDeg, f);
  return p;
}

std::string Flight::csvHeader() { return "t,lat,lon,alt,heading,pitch,roll\n"; }

std::string Flight::csvRow(double t, const CameraPose& p) {
  char row[256];
  std::snprintf(row, sizeof row, "%.4f,%.9f,%.9f,%.3f,%.4f,%.4f,%.4f\n", t, p.latDeg, p.lonDeg, p.altM, p.headingDeg,
                p.pitchDeg, p.rollDeg);
  return row;
}

}  // namespace tc::geo
