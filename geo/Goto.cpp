#include "geo/Goto.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include <GeographicLib/GeoCoords.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/Math.hpp>

#include "geo/Error.h"

namespace tc::geo {

LatLon parseGoto(const std::string& text) {
  std::string s = text;
  // "lat, lon" is what people paste; GeoCoords wants whitespace between the two.
  for (char& c : s)
    if (c == ',' || c == ';') c = ' ';
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) throw Error("--goto: empty position");
  // UTM with a latitude band ("32V 676986 6399189", as GPS units and maps write it): GeoCoords
  // takes only a hemisphere, so the band becomes one and is checked against the latitude after.
  // N and S stay hemispheres (GeoCoords' reading; they are also bands, 0-8 N and 32-40 N).
  char band = 0;
  {
    const size_t end = s.find_first_of(" \t", first);
    const std::string zone = s.substr(first, end == std::string::npos ? std::string::npos : end - first);
    size_t digits = 0;
    while (digits < zone.size() && std::isdigit(static_cast<unsigned char>(zone[digits]))) ++digits;
    if (digits >= 1 && digits <= 2 && zone.size() == digits + 1 && end != std::string::npos) {
      const char b = char(std::toupper(static_cast<unsigned char>(zone[digits])));
      if (b >= 'C' && b <= 'X' && b != 'I' && b != 'O' && b != 'N' && b != 'S') {
        band = b;
        s[first + digits] = b <= 'M' ? 's' : 'n';
      }
    }
  }
  try {
    const GeographicLib::GeoCoords g(s);
    if (band) {
      // Bands C..X from 80 S, 8 degrees each (no I or O), X 12 degrees (72..84 N).
      static const std::string kBands = "CDEFGHJKLMNPQRSTUVWX";
      const double south = -80.0 + 8.0 * double(kBands.find(band)), north = band == 'X' ? 84.0 : south + 8.0;
      if (g.Latitude() < south - 0.5 || g.Latitude() > north + 0.5) {
        char b[160];
        std::snprintf(b, sizeof b, "latitude %.4f is not in band %c, %g..%g degrees", g.Latitude(), band, south, north);
        throw Error("--goto: '" + text + "' is not a position (" + b + ")");
      }
    }
    // GeoCoords reads "nan" as a number (an MGRS/UTM "NAN 448252411933" gives a NaN latitude).
    if (!std::isfinite(g.Latitude()) || !std::isfinite(g.Longitude()))
      throw Error("--goto: '" + text + "' is not a position (not a finite latitude and longitude)");
    double lon = GeographicLib::Math::AngNormalize(g.Longitude());
    if (lon >= 180) lon -= 360;
    return {g.Latitude(), lon};
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("--goto: '" + text + "' is not a position (" + e.what() + ")");
  }
}

CameraPose lookAtPose(const Georef& georef, glm::dvec3 t, double rangeM, double headingDeg, double pitchDeg) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  // The grid heading at the target; the same grid heading at the camera (convergence differs
  // between the two places in UTM), so the optical axis is the straight line through t.
  const double gridHeading = headingDeg - georef.gridConvergenceDeg(georef.gridToGeo({t.x, t.y}));
  const double h = gridHeading * kDeg, p = pitchDeg * kDeg;
  const glm::dvec3 f{std::sin(h) * std::cos(p), std::cos(h) * std::cos(p), std::sin(p)};  // local east, north, up
  const glm::dvec3 c{t.x - rangeM * f.x / georef.metresPerColumn(), t.y + rangeM * f.y / georef.metresPerRow(),
                     t.z - rangeM * f.z};
  const LatLon ll = georef.gridToGeo({c.x, c.y});
  return {ll.latDeg, ll.lonDeg, c.z, gridHeading + georef.gridConvergenceDeg(ll), pitchDeg, 0};
}

namespace {
double shortArc(double a, double b) { return std::remainder(b - a, 360.0); }  // signed, in (-180, 180]
}  // namespace

GotoPath::GotoPath(const CameraPose& from, const CameraPose& to, double seconds) : from_(from), to_(to) {
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  double azi2 = 0;
  g.Inverse(from.latDeg, from.lonDeg, to.latDeg, to.lonDeg, distance_, azimuth_, azi2);
  arc_ = std::min(distance_ / 3.0, 3.0e6);  // the climb at the middle of the hop
  duration_ = seconds > 0 ? seconds : std::clamp(1.0 + 0.5 * std::log10(1.0 + distance_ / 100.0), 1.0, 4.5);
}

CameraPose GotoPath::at(double t) const {
  if (t >= duration_) return to_;
  const double u = std::clamp(t / duration_, 0.0, 1.0), e = u * u * (3.0 - 2.0 * u);  // smoothstep
  CameraPose p;
  double lat = 0, lon = 0;
  GeographicLib::Geodesic::WGS84().Direct(from_.latDeg, from_.lonDeg, azimuth_, e * distance_, lat, lon);
  p.latDeg = lat;
  p.lonDeg = GeographicLib::Math::AngNormalize(lon);
  p.altM = from_.altM + e * (to_.altM - from_.altM) + arc_ * 4.0 * e * (1.0 - e);
  p.headingDeg = from_.headingDeg + e * shortArc(from_.headingDeg, to_.headingDeg);
  p.pitchDeg = from_.pitchDeg + e * (to_.pitchDeg - from_.pitchDeg);
  p.rollDeg = from_.rollDeg + e * shortArc(from_.rollDeg, to_.rollDeg);
  return p;
}

}  // namespace tc::geo
