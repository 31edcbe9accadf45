#include "app/render/GlobeFrame.h"

#include <algorithm>
#include <cmath>

#include "geo/Error.h"
#include "geo/Globe.h"

namespace tc::render {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

EarthModel earthFor(const RenderOptions& o, const geo::Georef& georef) {
  if (o.earth != EarthModel::Auto || georef.crs().kind != geo::CrsKind::Geographic) return o.earth;
  return o.refine == RefineMode::Bicubic ? EarthModel::Flat : EarthModel::Globe;  // the globe refines linear only
}

bool castOnGlobe(const RenderOptions& o, const geo::Georef& georef) {
  return georef.crs().kind == geo::CrsKind::Geographic && earthFor(o, georef) == EarthModel::Globe;
}

const char* toString(FrameModel m) {
  static constexpr const char* kNames[] = {"flat", "curved", "globe"};
  return kNames[std::clamp(int(m), 0, 2)];
}

namespace {
double centreLatitudeDeg(const geo::Georef& g) {
  try {
    return g.gridToGeo({double(g.width()) / 2, double(g.height()) / 2}).latDeg;
  } catch (const std::exception&) {
    return 0;
  }
}
}  // namespace

glm::dvec2 curvatureCoefficients(const geo::Georef& georef) {
  const double lat = centreLatitudeDeg(georef);
  return {0.5 / geo::primeVerticalRadiusM(lat), 0.5 / geo::meridionalRadiusM(lat)};
}

double flatFrameErrorPx(const geo::Georef& g, double hMinM, double hMaxM, const geo::Camera& cam) {
  double d = 0;
  for (double col : {0.0, double(g.width())})
    for (double row : {0.0, double(g.height())})
      for (double z : {hMinM, hMaxM}) {
        const glm::dvec3 rel{(col - cam.posGrid.x) * g.metresPerColumn(), (cam.posGrid.y - row) * g.metresPerRow(),
                             z - cam.posGrid.z};
        d = std::max(d, std::sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z));
      }
  // Looking down with no ray at or above the horizon, nothing is seen beyond where the highest
  // ray meets the box's bottom: (z - H_min) / sin(-its elevation).
  double elevMax = -1;
  for (double sx : {-1.0, 0.0, 1.0})
    for (double sy : {-1.0, 0.0, 1.0}) {
      if (sx == 0 && sy == 0) continue;
      const glm::dvec3 r = cam.forward + sx * cam.tanHalfFovY() * cam.aspect() * cam.right + sy * cam.tanHalfFovY() * cam.up;
      elevMax = std::max(elevMax, r.z / std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z));
    }
  if (elevMax < 0 && cam.posGrid.z > hMinM) d = std::min(d, (cam.posGrid.z - hMinM) / -elevMax);
  const double lat = centreLatitudeDeg(g);
  const double r = std::min(geo::meridionalRadiusM(lat), geo::primeVerticalRadiusM(lat));
  const double pixelAngle = 2.0 * cam.tanHalfFovY() / double(cam.height);
  return d / (2.0 * r) / pixelAngle;
}

FrameModel frameModel(EarthModel earth, const geo::Georef& georef, double hMinM, double hMaxM, const geo::Camera& cam,
                      double maxErrorPx) {
  const bool geographic = georef.crs().kind == geo::CrsKind::Geographic;
  if (earth == EarthModel::Globe) return geographic ? FrameModel::Globe : FrameModel::Curved;
  if (earth == EarthModel::Flat) return FrameModel::Flat;
  return flatFrameErrorPx(georef, hMinM, hMaxM, cam) < 0.5 * maxErrorPx ? FrameModel::Flat : FrameModel::Curved;
}

GlobeFrame globeFrame(const geo::Georef& georef, const geo::Camera& cam) {
  const geo::LatLon ll = georef.gridToGeo({cam.posGrid.x, cam.posGrid.y});
  const double latDeg = std::clamp(ll.latDeg, -90.0, 90.0);
  // The local axes (x east, y north, z up) in the ENU basis at the camera (geo/Globe.h: at a
  // pole the limit along the camera's meridian), as geo::makeGlobeCamera composes them.
  const geo::EnuBasis enu = geo::enuBasis(latDeg, ll.lonDeg);
  auto toEcef = [&](const glm::dvec3& v) { return v.x * enu.east + v.y * enu.north + v.z * enu.up; };
  GlobeFrame f;
  f.posEcef = geo::ecefFromGeodetic(latDeg, ll.lonDeg, cam.posGrid.z);
  f.rightEcef = toEcef(cam.right);
  f.upEcef = toEcef(cam.up);
  f.forwardEcef = toEcef(cam.forward);
  return f;
}

std::vector<double> globeBuffer(const geo::Georef& georef) {
  if (georef.crs().kind != geo::CrsKind::Geographic)
    throw Error("the globe's edge buffer: needs a geographic store (this one is " + georef.crs().describe() + ")");
  const double a = geo::wgs84EquatorialRadiusM(), b = geo::wgs84PolarRadiusM(), e2 = geo::wgs84EccentricitySq();
  const int64_t w = georef.width(), h = georef.height();
  std::vector<double> out;
  out.reserve(size_t(4 * (2 + w + 1 + h + 1)));
  out.insert(out.end(), {0, 0, 0, 0, a, b, e2, 0});
  const geo::GeoTransform& gt = georef.transform();
  for (int64_t i = 0; i <= w; ++i) {
    const double lon = (gt.x0 + double(i) * gt.dx) * kDegToRad;
    out.insert(out.end(), {std::sin(lon), std::cos(lon), 0, 0});
  }
  for (int64_t j = 0; j <= h; ++j) {
    const double latDeg = std::clamp(gt.y0 + double(j) * gt.dy, -90.0, 90.0), lat = latDeg * kDegToRad;
    const double s = std::sin(lat), nRadius = a / std::sqrt(1 - e2 * s * s);
    // Exact at the poles (std::cos(pi/2) is 6e-17): the pole edge is then the axis itself, and a
    // point on the axis is on it, not 1e-10 m beyond (a ray straight down the axis missed).
    const bool pole = std::abs(latDeg) == 90;
    // The grid row where the edge really lies: j, or for an edge beyond a pole clamped to it
    // (ETOPO5's first row spans 90.04..89.96 N) the row of the pole, so hits report grid rows.
    const double gridRow = latDeg == gt.y0 + double(j) * gt.dy ? double(j) : (latDeg - gt.y0) / gt.dy;
    out.insert(out.end(), {pole ? (latDeg > 0 ? 1.0 : -1.0) : s, pole ? 0.0 : std::cos(lat), nRadius, gridRow});
  }
  return out;
}

double shellHeightOf(const glm::dvec3& p) {
  const double a = geo::wgs84EquatorialRadiusM(), b = geo::wgs84PolarRadiusM();
  const double r2 = p.x * p.x + p.y * p.y, z2 = p.z * p.z;
  double h = std::sqrt(r2 + z2) - std::sqrt((a * a * r2 + b * b * z2) / std::max(r2 + z2, 1.0));  // about the height
  for (int k = 0; k < 6; ++k) {  // F(h) = r2 / (a + h)^2 + z2 / (b + h)^2 - 1, decreasing in h
    const double A = a + h, B = b + h;
    const double F = r2 / (A * A) + z2 / (B * B) - 1.0, dF = -2.0 * (r2 / (A * A * A) + z2 / (B * B * B));
    if (dF == 0.0) break;
    h -= F / dF;
  }
  return h;
}

glm::dvec4 globeCamera(const glm::dvec3& camEcef) { return {camEcef, shellHeightOf(camEcef)}; }

void globeRelTable(const std::vector<double>& edges, int64_t width, int64_t height, const glm::dvec3& cam,
                   std::vector<float>& out) {
  const double e2 = edges[6];
  const double rho2 = cam.x * cam.x + cam.y * cam.y;
  out.clear();
  out.reserve(size_t(4 * (width + 1 + height + 1)));
  const double* col = edges.data() + 8;
  for (int64_t i = 0; i <= width; ++i, col += 4) {
    const double s = col[0], c = col[1];
    out.insert(out.end(), {float(-s * cam.x + c * cam.y), float(s), float(c), 0.0f});
  }
  const double* row = col;
  for (int64_t j = 0; j <= height; ++j, row += 4) {
    const double s = row[0], c = row[1], n = row[2];
    const double zz = cam.z + e2 * n * s;  // z - z0, z0 = -e^2 N sin(lat)
    out.insert(out.end(), {float(zz * zz * c * c - s * s * rho2), float(zz), float(s), float(c)});
  }
}

}  // namespace tc::render
