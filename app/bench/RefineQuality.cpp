#include "app/bench/RefineQuality.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "layers/Colormap.h"

namespace tc::bench {

namespace {

/// The bilinear interpolant of the level-0 samples (cell centres at +0.5), nodata at H_min,
/// heights times S; clamped at the grid's edges.
class Level0Surface {
 public:
  Level0Surface(const reference::HeightPyramid& p, double S) : p_(p), m_(p.manifest()), S_(S) {}

  double at(double x, double y, glm::dvec2* grad) const {
    const double u = x - 0.5, w2 = y - 0.5, fu = std::floor(u), fv = std::floor(w2);
    const int64_t i = int64_t(fu), j = int64_t(fv);
    const double ax = u - fu, ay = w2 - fv;
    const double h00 = sample(i, j), h10 = sample(i + 1, j), h01 = sample(i, j + 1), h11 = sample(i + 1, j + 1);
    if (grad) *grad = {(1 - ay) * (h10 - h00) + ay * (h11 - h01), (1 - ax) * (h01 - h00) + ax * (h11 - h10)};
    return (1 - ay) * ((1 - ax) * h00 + ax * h10) + ay * ((1 - ax) * h01 + ax * h11);
  }

 private:
  double sample(int64_t c, int64_t r) const {
    const float x = p_.at(0, std::clamp<int64_t>(c, 0, m_.width - 1), std::clamp<int64_t>(r, 0, m_.height - 1));
    return std::isnan(x) ? double(m_.hMinM) * S_ : double(x) * S_;
  }
  const reference::HeightPyramid& p_;
  const clipmap::Manifest& m_;
  double S_;
};

/// The ray o + t d's first crossing of the surface inside the data's box, or -1: marching in
/// 1/16-cell steps (finer where the ray is steep) from where it enters the box, then 50
/// bisections of the step that crossed.
double crossing(const Level0Surface& s, const clipmap::Manifest& m, double S, glm::dvec3 o, glm::dvec3 d) {
  const double hxy = std::hypot(d.x, d.y), zRange = (m.hMaxM - m.hMinM) * S + 1;
  double dt = hxy > 0 ? 0.0625 / hxy : 1e300;
  if (d.z != 0) dt = std::min(dt, 0.002 * zRange / std::abs(d.z));
  // Within the data's box [0, W] x [0, H] x [H_min, H_max] (slabs).
  double t = 0, tEnd = 1e300;
  const double lo3[3] = {0, 0, m.hMinM * S - 1}, hi3[3] = {double(m.width), double(m.height), m.hMaxM * S};
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < lo3[k] || o[k] > hi3[k]) tEnd = -1;
      continue;
    }
    const double ta = (lo3[k] - o[k]) / d[k], tb = (hi3[k] - o[k]) / d[k];
    t = std::max(t, std::min(ta, tb));
    tEnd = std::min(tEnd, std::max(ta, tb));
  }
  double tPrev = t;
  for (int k = 0; k < 4000000 && t <= tEnd; ++k, t += dt) {
    const glm::dvec3 p = o + t * d;
    if (p.z <= s.at(p.x, p.y, nullptr)) {
      double lo = tPrev, hi = t;
      for (int b = 0; b < 50; ++b) {
        const double mid = 0.5 * (lo + hi);
        const glm::dvec3 q = o + mid * d;
        (q.z <= s.at(q.x, q.y, nullptr) ? hi : lo) = mid;
      }
      return hi;
    }
    tPrev = t;
  }
  return -1;
}

}  // namespace

DenseReference denseReference(const reference::HeightPyramid& pyramid, const geo::Camera& cam, double heightScale) {
  const clipmap::Manifest& m = pyramid.manifest();
  const double S = heightScale;
  const Level0Surface surface(pyramid, S);
  const layers::Colormap cmap = layers::resolveColormap("default", m.hMaxM);
  const double az = 315 * 3.14159265358979 / 180, el = 40 * 3.14159265358979 / 180;
  const glm::dvec3 sun{std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
  DenseReference ref;
  ref.t.assign(size_t(cam.width) * size_t(cam.height), -1);
  ref.rgb.resize(ref.t.size());
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const glm::dvec3 o = cam.posGrid, d = cam.localToGridDir(cam.rayLocal(px + 0.5, py + 0.5));
      const double t = crossing(surface, m, S, o, d);
      if (t < 0) continue;
      const size_t i = size_t(py * cam.width + px);
      ref.t[i] = t;
      const glm::dvec3 p = o + t * d;
      glm::dvec2 gr;
      const double hz = surface.at(p.x, p.y, &gr);
      const glm::dvec3 n = glm::normalize(glm::dvec3(-gr.x / cam.metresPerColumn, gr.y / cam.metresPerRow, 1.0));
      const layers::Rgb alb = cmap.linearAt(hz / S);
      const double lam = std::max(glm::dot(n, sun), 0.0), shade = 0.3 + 0.7 * lam;
      for (int c = 0; c < 3; ++c)
        ref.rgb[i][size_t(c)] = int(std::lround(layers::linearToSrgb(float(alb[size_t(c)] * shade)) * 255));
    }
  return ref;
}

RefineError compareWithReference(const render::Frame& f, const DenseReference& ref, const geo::Camera& cam) {
  std::vector<double> err;
  double imgErr = 0;
  int mismatch = 0, both = 0;
  const size_t w = size_t(cam.width);
  for (size_t i = 0; i < ref.t.size(); ++i) {
    const bool gh = !std::isnan(f.hit[4 * i]), rh = ref.t[i] >= 0;
    mismatch += gh != rh;
    if (!gh || !rh) continue;
    ++both;
    const glm::dvec3 d = cam.localToGridDir(cam.rayLocal(double(i % w) + 0.5, double(i / w) + 0.5));
    err.push_back(std::abs(double(f.hit[4 * i + 3]) - ref.t[i]) * std::hypot(d.x, d.y));
    for (int c = 0; c < 3; ++c) imgErr += std::abs(int(f.rgba[4 * i + size_t(c)]) - ref.rgb[i][size_t(c)]);
  }
  std::sort(err.begin(), err.end());
  return {100.0 * mismatch / double(ref.t.size()), err.empty() ? 0.0 : err[err.size() / 2],
          err.empty() ? 0.0 : err[err.size() * 95 / 100], both ? imgErr / (3.0 * both) : 0.0};
}

}  // namespace tc::bench
