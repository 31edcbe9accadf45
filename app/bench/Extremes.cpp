#include "app/bench/Extremes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "app/bench/BenchViewSet.h"
#include "app/reference/Pinhole.h"
#include "app/render/CameraGround.h"

namespace tc::bench {

namespace {

/// splitmix64: a fixed generator (std distributions differ between standard libraries), seeded
/// per camera so that camera i depends on (seed, i) only and a prefix of a set is a smaller set.
class Rng {
 public:
  Rng(uint64_t seed, int index) : s_(seed * 0x9E3779B97F4A7C15ull + uint64_t(index) * 0xD1B54A32D192ED03ull + 1) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double u() { return double(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double in(double a, double b) { return a + (b - a) * u(); }
  double logIn(double a, double b) { return a * std::pow(b / a, u()); }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[size_t(next() % v.size())];
  }

 private:
  uint64_t s_;
};

constexpr double kMinClearanceM = 0.01, kMaxClearanceM = 4.0e7;  // 1 cm .. 40,000 km

/// The highest level-0 cell touching grid point (col, row) (up to four at a corner), NaN cells
/// ignored; `fallback` where there is none (outside the grid, a nodata hole).
double groundAt(const reference::HeightPyramid& pyr, double col, double row, double fallback) {
  constexpr double eps = 1e-6;
  double h = -INFINITY;
  for (int64_t cy = int64_t(std::floor(row - eps)); cy <= int64_t(std::floor(row + eps)); ++cy)
    for (int64_t cx = int64_t(std::floor(col - eps)); cx <= int64_t(std::floor(col + eps)); ++cx) {
      const float v = pyr.at(0, cx, cy);
      if (!std::isnan(v)) h = std::max(h, double(v));
    }
  return std::isfinite(h) ? h : fallback;
}

std::vector<std::string> categoriesFor(StoreKind k) {
  std::vector<std::string> c = {"altitude", "grazing", "straight down", "straight up", "tile/level corner",
                                "inside the box", "field of view", "rolled", "below ground"};
  if (k == StoreKind::Global) c.insert(c.end(), {"pole", "antimeridian", "far above"});
  else c.insert(c.end(), {"grid corner", "grid edge", "outside the grid"});
  if (k == StoreKind::Utm) c.push_back("outside the UTM zone");
  return c;
}

}  // namespace

StoreKind storeKind(const geo::Georef& g) {
  if (g.crs().kind != geo::CrsKind::Geographic) return StoreKind::Utm;
  return g.wrapsLongitude() ? StoreKind::Global : StoreKind::Regional;
}

const char* toString(StoreKind k) {
  return k == StoreKind::Global ? "global" : k == StoreKind::Regional ? "regional" : "projected";
}

std::string poseText(const geo::CameraPose& p) {
  char b[256];
  std::snprintf(b, sizeof b, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", p.latDeg, p.lonDeg, p.altM, p.headingDeg,
                p.pitchDeg, p.rollDeg);
  return b;
}

std::vector<ExtremeCamera> extremeCameras(const reference::HeightPyramid& pyr, int count, uint64_t seed) {
  const clipmap::Manifest& m = pyr.manifest();
  const geo::Georef g = m.georef();
  const StoreKind kind = storeKind(g);
  const std::vector<std::string> cats = categoriesFor(kind);
  const double W = double(m.width), H = double(m.height);
  const double spanM = std::max(W * g.metresPerColumn(), H * g.metresPerRow());
  std::vector<ExtremeCamera> out;
  for (int i = 0; i < count; ++i) {
    Rng r(seed, i);
    ExtremeCamera c;
    c.index = i;
    c.category = cats[size_t(i) % cats.size()];
    c.lod = i % 3 == 0 ? render::LodMode::Exact : i % 3 == 1 ? render::LodMode::Paper : render::LodMode::Pixel;
    double col = r.in(0, W), row = r.in(0, H);
    double clearance = r.logIn(kMinClearanceM, kMaxClearanceM);
    double heading = r.in(0, 360), pitch = r.in(-90, 30), roll = 0;
    bool geoGiven = false;   // lat/lon set directly (poles, the antimeridian, outside the zone)
    bool belowGround = false, insideBox = false;
    const std::string& cat = c.category;
    if (cat == "grazing") {
      pitch = r.pick<double>({-0.001, 0.0, 0.001, -0.01});
      clearance = r.logIn(kMinClearanceM, 2000);
    } else if (cat == "straight down") {
      pitch = -90;
      heading = r.pick<double>({0.0, 90.0, heading});
    } else if (cat == "straight up") {
      pitch = 90;
      clearance = r.logIn(kMinClearanceM, 1e4);
    } else if (cat == "tile/level corner") {
      // A corner of a tile of level l (level-0 cells: tile side * 2^l), exactly or a hair off.
      const int l = int(r.next() % uint64_t(m.levelCount()));
      const double sx = double(m.tileW) * std::ldexp(1.0, l), sy = double(m.tileH) * std::ldexp(1.0, l);
      const double nx = std::floor(W / sx), ny = std::floor(H / sy);
      const double off = r.pick<double>({0.0, 0.0, 1e-9, -1e-9, 0.5, 1e-4});
      col = std::clamp(sx * std::floor(r.in(0, nx + 1)) + off, 0.0, W);
      row = std::clamp(sy * std::floor(r.in(0, ny + 1)) - off, 0.0, H);
      pitch = r.pick<double>({-90.0, -45.0, r.in(-89, -1)});
      heading = r.pick<double>({45.0, 0.0, heading});
      clearance = r.logIn(kMinClearanceM, std::max(1.0, spanM));
    } else if (cat == "inside the box") {
      insideBox = true;
      pitch = r.in(-60, 60);
    } else if (cat == "field of view") {
      c.fovDeg = r.pick<double>({0.01, 1.0, 100.0, 170.0, 178.0});
      clearance = r.logIn(kMinClearanceM, 1e6);
    } else if (cat == "rolled") {
      roll = r.in(-180, 180);
      pitch = r.in(-90, 90);
      clearance = r.logIn(kMinClearanceM, 1e6);
    } else if (cat == "below ground") {
      belowGround = true;
    } else if (cat == "pole") {
      c.pose.latDeg = r.pick<double>({90.0, -90.0, 90 - 1e-7, -90 + 1e-7});
      c.pose.lonDeg = r.in(-180, 180);
      geoGiven = true;
      pitch = r.in(-90, 0);
    } else if (cat == "antimeridian") {
      // Heights do not wrap at the seam yet (issue 11 item 14): the reference and the GPU agree
      // on sky there, the truth does not.
      c.pose.lonDeg = r.pick<double>({180.0, -180.0, 180 - 1e-7, -180 + 1e-7, 179.9});
      c.pose.latDeg = r.in(-85, 85);
      geoGiven = true;
      pitch = r.pick<double>({-90.0, r.in(-89, -1)});
      heading = r.pick<double>({90.0, 270.0, heading});
    } else if (cat == "far above") {
      clearance = r.logIn(1e6, kMaxClearanceM);
      pitch = r.in(-90, -5);
    } else if (cat == "grid corner") {
      const double off = r.pick<double>({0.0, 1e-9, 1e-3});
      col = (r.u() < 0.5 ? 0.0 + off : W - off);
      row = (r.u() < 0.5 ? 0.0 + off : H - off);
      pitch = r.in(-90, -1);
    } else if (cat == "grid edge") {
      if (r.u() < 0.5) col = r.u() < 0.5 ? 0.0 : W;
      else row = r.u() < 0.5 ? 0.0 : H;
      pitch = r.in(-90, -1);
    } else if (cat == "outside the grid") {
      // Up to half the grid's span beyond one side, looking back at its centre.
      const int side = int(r.next() % 4);
      const double d = r.in(0.01, 0.5);
      col = side == 0 ? -d * W : side == 1 ? W * (1 + d) : r.in(0, W);
      row = side == 2 ? -d * H : side == 3 ? H * (1 + d) : r.in(0, H);
      clearance = r.logIn(1, std::max(10.0, spanM));
      const geo::LatLon a = g.gridToGeo({col, row}), b = g.gridToGeo({W / 2, H / 2});
      heading = std::atan2((b.lonDeg - a.lonDeg) * std::cos(a.latDeg * M_PI / 180), b.latDeg - a.latDeg) * 180 / M_PI;
      if (kind == StoreKind::Utm) heading = std::atan2(W / 2 - col, row - H / 2) * 180 / M_PI;  // grid bearing
      pitch = -std::atan2(clearance, 0.5 * spanM) * 180 / M_PI;
      // West of a geographic regional grid geoToGrid wraps the longitude by 360 (item 15).
    } else if (cat == "outside the UTM zone") {
      const geo::LatLon centre = g.gridToGeo({W / 2, H / 2});
      c.pose.latDeg = centre.latDeg;
      c.pose.lonDeg = centre.lonDeg + r.pick<double>({-1.0, 1.0}) * r.in(4, 40);
      geoGiven = true;
    }
    if (!geoGiven) {
      const geo::LatLon ll = g.gridToGeo({col, row});
      c.pose.latDeg = ll.latDeg;
      c.pose.lonDeg = ll.lonDeg;
      // Rows beyond a pole (a global grid's first and last half row) have no pose: the pose is
      // at the pole, and that is where the camera is meant to be.
      if (std::abs(ll.latDeg) >= 90) row = g.geoToGrid(ll).y;
    } else {
      try {
        const glm::dvec2 p = g.geoToGrid({c.pose.latDeg, c.pose.lonDeg});
        col = p.x, row = p.y;
      } catch (const std::exception&) {  // beyond the projection's range: the render will say so
        col = row = NAN;
      }
    }
    const bool inGrid = col >= 0 && col <= W && row >= 0 && row <= H;
    const double ground = std::isfinite(col + row) ? groundAt(pyr, col, row, inGrid ? m.hMinM : m.hMaxM) : m.hMaxM;
    if (insideBox) c.pose.altM = ground + kMinClearanceM + r.u() * std::max(0.0, m.hMaxM - ground);
    else if (belowGround) c.pose.altM = ground - r.logIn(kMinClearanceM, 1000);
    else c.pose.altM = ground + clearance;
    c.col = col, c.row = row;
    c.pose.headingDeg = heading;
    c.pose.pitchDeg = pitch;
    c.pose.rollDeg = roll;
    out.push_back(c);
  }
  return out;
}

namespace {

/// Compares one frame with the reference pixel by pixel.
void compare(const render::Frame& f, const reference::HeightPyramid& pyr, const reference::Pinhole& cam,
             const reference::CastOptions& co, CameraResult& res) {
  const clipmap::Manifest& m = pyr.manifest();
  const bool wraps = m.georef().wrapsLongitude();
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const size_t i = size_t(py) * size_t(cam.width) + size_t(px);
      const float* hit = &f.hit[4 * i];
      const float* info = &f.info[4 * i];
      const bool gh = info[2] > 0.5f;
      // A miss writes NaN into the hit image and the level by contract; everything else is a number.
      bool bad = !std::isfinite(info[1]) || !std::isfinite(info[2]) || !std::isfinite(info[3]) ||
                 (info[2] != 0.0f && info[2] != 1.0f);
      if (gh) bad = bad || !std::isfinite(info[0]) || !std::isfinite(hit[0]) || !std::isfinite(hit[1]) ||
                    !std::isfinite(hit[2]) || !std::isfinite(hit[3]);
      const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
      ++res.pixels;
      res.nanPixels += bad ? 1 : 0;
      res.maskAgree += gh == c.hit ? 1 : 0;
      if (gh != c.hit && std::getenv("TC_DEBUG"))
        std::printf("    mask differs: px %d py %d gpu %d (col %.6f row %.6f h %.6g t %.6g level %g steps %g) cpu %d "
                    "(col %.6f row %.6f h %.6g t %.6g level %d steps %d)\n",
                    px, py, int(gh), hit[0], hit[1], hit[2], hit[3], info[0], info[1], int(c.hit), c.col, c.row,
                    c.heightM, c.t, c.level, c.steps);
      res.gpuHits += gh ? 1 : 0;
      res.cpuHits += c.hit ? 1 : 0;
      if (!gh || !c.hit || bad) continue;
      ++res.bothHit;
      const double cell = std::ldexp(1.0, std::max(int(info[0]), c.level));
      double dc = double(hit[0]) - c.col;
      if (wraps) dc = std::remainder(dc, double(m.width));
      res.posWithinCell += std::abs(dc) <= cell && std::abs(double(hit[1]) - c.row) <= cell ? 1 : 0;
    }
}

}  // namespace

std::vector<CameraResult> runExtremeCameras(render::RayCaster& caster, const clipmap::Store& store,
                                            const reference::HeightPyramid& pyr,
                                            const std::vector<ExtremeCamera>& cameras, int width, int height) {
  const geo::Georef g = pyr.manifest().georef();
  std::vector<CameraResult> out;
  for (const ExtremeCamera& ec : cameras) {
    CameraResult res;
    res.camera = ec;
    try {
      geo::CameraPose pose = ec.pose;
      res.lifted = !render::liftAboveGround(store, pose, 1.0).empty();
      const geo::Camera cam = geo::makeCamera(g, pose, ec.fovDeg, width, height);
      // (Where the pose has no grid position, NaN: the renderer must have refused it.)
      double dc = cam.posGrid.x - ec.col;
      if (g.wrapsLongitude()) dc = std::remainder(dc, double(g.width()));
      res.misplaced = std::isnan(dc) || std::abs(dc) > 1e-6 * double(g.width()) + 1e-6 ||
                      std::abs(cam.posGrid.y - ec.row) > 1e-6 * double(g.height()) + 1e-6;
      const reference::Pinhole ref = reference::Pinhole::fromPose(g, pose, ec.fovDeg, width, height);
      render::RenderOptions ro;
      ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
      ro.lod = ec.lod;
      ro.refine = render::RefineMode::None;  // the traversal, as the reference casts it
      caster.setOptions(ro);
      const render::Frame f = caster.render(cam);
      reference::CastOptions co;
      co.lod = referenceRule(ec.lod);
      compare(f, pyr, ref, co, res);
    } catch (const std::exception& e) {
      res = CameraResult{};
      res.camera = ec;
      res.error = e.what();
      if (res.error.empty()) res.error = "exception without a message";
    }
    out.push_back(std::move(res));
  }
  return out;
}

bool refusedAsDesigned(const CameraResult& r) {
  return r.camera.category == "outside the UTM zone" && r.error.find("beyond what its frame reaches") != std::string::npos;
}

ExtremeSummary summarise(const std::vector<CameraResult>& results, const std::string& category) {
  ExtremeSummary s;
  for (size_t i = 0; i < results.size(); ++i) {
    const CameraResult& r = results[i];
    if (!category.empty() && r.camera.category != category) continue;
    ++s.cameras;
    s.misplaced += r.misplaced ? 1 : 0;
    if (!r.error.empty()) {
      ++s.refused;
      continue;
    }
    s.pixels += r.pixels;
    s.nanPixels += r.nanPixels;
    s.maskAgree += r.maskAgree;
    if (s.worst < 0 || r.agreement() < s.minAgreement) {
      s.minAgreement = r.agreement();
      s.worst = int(i);
    }
  }
  return s;
}

}  // namespace tc::bench
