// The map furniture's words (app/draw/Furniture.h): parts, notations, positions, placemark lists.
// Apart from the layout so the options model (and the sidecar's fuzz target) need no font.
#include <GeographicLib/DMS.hpp>
#include <GeographicLib/GeoCoords.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "app/draw/Furniture.h"
#include "geo/Error.h"

namespace tc::draw {

namespace {

struct PartName {
  const char* name;
  unsigned bit;
};
constexpr PartName kParts[] = {
    {"legend", kLegend}, {"scale", kScaleBar}, {"north", kNorthArrow}, {"readout", kReadout}};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::string fmt(const char* f, auto... args) {
  char b[128];
  std::snprintf(b, sizeof b, f, args...);
  return b;
}

}  // namespace

std::vector<Placemark> parsePlacemarks(const std::string& text) {
  std::vector<Placemark> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ';');) {
    if (trim(item).empty()) continue;
    const size_t a = item.find(','), b = a == std::string::npos ? a : item.find(',', a + 1);
    const auto bad = [&](const std::string& why) {
      return Error("'" + text + "' is not " + kPlacemarkValues + (item == text ? "" : " (in '" + item + "'") +
                   (why.empty() ? "" : (item == text ? " (" : ": ") + why) + (item == text && why.empty() ? "" : ")"));
    };
    if (b == std::string::npos) throw bad("");
    char* end = nullptr;
    const std::string latText = trim(item.substr(0, a)), lonText = trim(item.substr(a + 1, b - a - 1));
    Placemark p;
    p.latDeg = std::strtod(latText.c_str(), &end);
    const bool latOk = !latText.empty() && *end == 0 && std::isfinite(p.latDeg) && std::abs(p.latDeg) <= 90;
    p.lonDeg = std::strtod(lonText.c_str(), &end);
    const bool lonOk = !lonText.empty() && *end == 0 && std::isfinite(p.lonDeg) && std::abs(p.lonDeg) <= 360;
    if (!latOk) throw bad("latitude '" + latText + "' is not a number in -90..90");
    if (!lonOk) throw bad("longitude '" + lonText + "' is not a number in -360..360");
    p.text = trim(item.substr(b + 1));
    out.push_back(p);
  }
  return out;
}

std::string formatPlacemarks(const std::vector<Placemark>& placemarks) {
  std::string s;
  for (const Placemark& p : placemarks) s += (s.empty() ? "" : ";") + fmt("%.9g,%.9g,", p.latDeg, p.lonDeg) + p.text;
  return s;
}

unsigned parseFurniture(const std::string& text, const NearestName& nearest) {
  const std::string t = trim(text);
  if (t == "none" || t.empty()) return 0;
  if (t == "all") return kAllFurniture;
  unsigned parts = 0;
  std::stringstream ss(t);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::string p = trim(item);
    unsigned bit = 0;
    for (const PartName& n : kParts)
      if (p == n.name) bit = n.bit;
    if (bit == 0) {
      std::vector<std::string> names = {"none", "all"};
      for (const PartName& n : kParts) names.emplace_back(n.name);
      const std::string near = nearest ? nearest(p, names) : std::string();
      throw Error("'" + text + "' is not " + kFurnitureValues +
                  (p == t ? std::string() : " ('" + p + "' is not one of them)") +
                  (near.empty() ? "" : "; did you mean " + near + "?"));
    }
    parts |= bit;
  }
  return parts;
}

std::string formatFurniture(unsigned parts) {
  parts &= kAllFurniture;
  if (parts == 0) return "none";
  if (parts == kAllFurniture) return "all";
  std::string s;
  for (const PartName& n : kParts)
    if (parts & n.bit) s += (s.empty() ? "" : ",") + std::string(n.name);
  return s;
}

const char* toString(Notation n) { return kNotationNames[int(n)]; }

Notation parseNotation(const std::string& text) {
  for (int i = 0; i < 4; ++i)
    if (text == kNotationNames[i]) return Notation(i);
  throw Error("'" + text + "' is not a position notation (valid: decimal, dms, utm, mgrs)");
}

std::string formatPosition(double latDeg, double lonDeg, Notation n) {
  using GeographicLib::DMS;
  if (!std::isfinite(latDeg) || !std::isfinite(lonDeg)) return "-";
  lonDeg = std::remainder(lonDeg, 360.0);
  switch (n) {
    case Notation::Decimal:
      return fmt("%.6f°%c %.6f°%c", std::abs(latDeg), latDeg < 0 ? 'S' : 'N', std::abs(lonDeg), lonDeg < 0 ? 'W' : 'E');
    case Notation::Dms: {
      std::string t = DMS::Encode(latDeg, DMS::SECOND, 1, DMS::LATITUDE) + " " +
                      DMS::Encode(lonDeg, DMS::SECOND, 1, DMS::LONGITUDE);
      for (size_t k; (k = t.find('d')) != std::string::npos;) t.replace(k, 1, "\u00b0");  // ASCII d to a degree sign
      return t;
    }
    case Notation::Utm:
    case Notation::Mgrs:
      try {
        const GeographicLib::GeoCoords g(latDeg, lonDeg);
        if (n == Notation::Mgrs) return g.MGRSRepresentation(0);  // 0: metres (5 + 5 digits)
        std::string s = g.UTMUPSRepresentation(0);                // "32n 424254 6395672"
        for (char& c : s)
          if (c == 'n' || c == 's') c = char(c - 'a' + 'A');
        return s;
      } catch (const std::exception&) {
        return "-";
      }
  }
  return "-";
}

}  // namespace tc::draw
