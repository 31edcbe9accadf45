#include "app/bench/RefineQuality.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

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

/// Where a ray's crossing search runs: marching o + t_k d, t_k = t0 + k dt, k = 0, 1, ... while
/// t_k <= tEnd and k < kMaxSamples, inside the data's box [0, W] x [0, H] x [H_min, H_max] (slabs).
struct March {
  double t0 = 0, tEnd = -1, dt = 0;
  bool empty() const { return !(t0 <= tEnd); }
  double at(int64_t k) const { return t0 + double(k) * dt; }
};
constexpr int64_t kMaxSamples = 4000000;

March marchFor(const clipmap::Manifest& m, double S, glm::dvec3 o, glm::dvec3 d) {
  const double hxy = std::hypot(d.x, d.y), zRange = (m.hMaxM - m.hMinM) * S + 1;
  March r;
  r.dt = hxy > 0 ? 0.0625 / hxy : 1e300;
  if (d.z != 0) r.dt = std::min(r.dt, 0.002 * zRange / std::abs(d.z));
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
  r.t0 = t;
  r.tEnd = tEnd;
  return r;
}

/// Sample k of the march is below the surface: 50 bisections between samples k - 1 and k.
double bisect(const Level0Surface& s, const March& mr, glm::dvec3 o, glm::dvec3 d, int64_t k) {
  double lo = k > 0 ? mr.at(k - 1) : mr.t0, hi = mr.at(k);
  for (int b = 0; b < 50; ++b) {
    const double mid = 0.5 * (lo + hi);
    const glm::dvec3 q = o + mid * d;
    (q.z <= s.at(q.x, q.y, nullptr) ? hi : lo) = mid;
  }
  return hi;
}

/// Checks samples k = from, from + 1, ... up to the last with t_k <= tTo (and <= tEnd); the
/// crossing's t, or -1 with `from` moved past the samples checked.
double marchSamples(const Level0Surface& s, const March& mr, glm::dvec3 o, glm::dvec3 d, int64_t& from, double tTo) {
  tTo = std::min(tTo, mr.tEnd);
  for (int64_t k = from; k < kMaxSamples; ++k) {
    const double t = mr.at(k);
    if (t > tTo) {
      from = k;
      return -1;
    }
    const glm::dvec3 p = o + t * d;
    if (p.z <= s.at(p.x, p.y, nullptr)) return bisect(s, mr, o, d, k);
  }
  from = kMaxSamples;
  return -1;
}

}  // namespace

double DenseBounds::crossingMarched(glm::dvec3 o, glm::dvec3 d) const {
  const Level0Surface s(pyramid_, S_);
  const March mr = marchFor(pyramid_.manifest(), S_, o, d);
  if (mr.empty()) return -1;
  int64_t k = 0;
  return marchSamples(s, mr, o, d, k, mr.tEnd);
}

DenseBounds::DenseBounds(const reference::HeightPyramid& pyramid, double heightScale)
    : pyramid_(pyramid), S_(heightScale) {
  if (!(heightScale > 0)) throw std::invalid_argument("DenseBounds: the height scale must be positive");
  const clipmap::Manifest& m = pyramid.manifest();
  // Nodata reads as H_min: its float bound rounded up, so that the bound is never below it.
  float nodata = float(m.hMinM);
  if (double(nodata) < m.hMinM) nodata = std::nextafter(nodata, std::numeric_limits<float>::infinity());
  auto raw = [&](int64_t c, int64_t r) {
    const float x = pyramid.at(0, std::clamp<int64_t>(c, 0, m.width - 1), std::clamp<int64_t>(r, 0, m.height - 1));
    return std::isnan(x) ? nodata : x;
  };
  std::vector<Level> levels;
  // Level 1: a cell's 2 x 2 samples and the ring of samples around them (the bilinear interpolant
  // inside the cell reads them); level l + 1: the max of 2 x 2 cells of level l.
  for (int64_t w = (m.width + 1) / 2, h = (m.height + 1) / 2;; w = (w + 1) / 2, h = (h + 1) / 2) {
    Level lv;
    lv.width = w;
    lv.height = h;
    lv.max.resize(size_t(w) * size_t(h));
    for (int64_t r = 0; r < h; ++r)
      for (int64_t c = 0; c < w; ++c) {
        float v = -std::numeric_limits<float>::infinity();
        if (levels.empty()) {
          for (int64_t j = 2 * r - 1; j <= 2 * r + 2; ++j)
            for (int64_t i = 2 * c - 1; i <= 2 * c + 2; ++i) v = std::max(v, raw(i, j));
        } else {
          const Level& f = levels.back();
          for (int64_t j = 2 * r; j <= std::min(2 * r + 1, f.height - 1); ++j)
            for (int64_t i = 2 * c; i <= std::min(2 * c + 1, f.width - 1); ++i)
              v = std::max(v, f.max[size_t(j * f.width + i)]);
        }
        lv.max[size_t(r * w + c)] = v;
      }
    levels.push_back(std::move(lv));
    if (w == 1 && h == 1) break;
  }
  levels_ = std::make_shared<const std::vector<Level>>(std::move(levels));
}

DenseBounds DenseBounds::withScale(double heightScale) const {
  if (!(heightScale > 0)) throw std::invalid_argument("DenseBounds: the height scale must be positive");
  DenseBounds b(*this);
  b.S_ = heightScale;
  return b;
}

double DenseBounds::crossing(glm::dvec3 o, glm::dvec3 d) const {
  const Level0Surface s(pyramid_, S_);
  const March mr = marchFor(pyramid_.manifest(), S_, o, d);
  if (mr.empty()) return -1;
  const int top = int(levels_->size());  // (*levels_)[i] is level i + 1
  int level = top;
  int64_t k = 0;  // the next sample of the march not yet checked
  double t = mr.t0;
  // Which cell a point on a cell's border is in: the one the ray goes on into (a nudge of 1e-7
  // cells; the bounds include one sample around each cell, so the nudge is safe).
  const double nx = d.x > 0 ? 1e-7 : d.x < 0 ? -1e-7 : 0, ny = d.y > 0 ? 1e-7 : d.y < 0 ? -1e-7 : 0;
  while (k < kMaxSamples) {
    const Level& lv = (*levels_)[size_t(level - 1)];
    const double size = std::ldexp(1.0, level);
    const glm::dvec3 p = o + t * d;
    const int64_t cx = std::clamp<int64_t>(int64_t(std::floor((p.x + nx) / size)), 0, lv.width - 1);
    const int64_t cy = std::clamp<int64_t>(int64_t(std::floor((p.y + ny) / size)), 0, lv.height - 1);
    double tx = mr.tEnd;
    if (d.x != 0) tx = std::min(tx, (double(d.x > 0 ? cx + 1 : cx) * size - o.x) / d.x);
    if (d.y != 0) tx = std::min(tx, (double(d.y > 0 ? cy + 1 : cy) * size - o.y) / d.y);
    bool mustMarch = false;
    if (!(tx > t)) {  // no progress (a point on the box's edge, rounding): march one step
      tx = std::min(mr.tEnd, t + mr.dt);
      mustMarch = true;
    }
    const double zMin = std::min(p.z, o.z + tx * d.z);
    const bool above = !mustMarch && zMin > double(lv.max[size_t(cy * lv.width + cx)]) * S_;
    if (above) {  // the samples up to tx lie above the surface: none needs checking
      const double kx = std::floor((tx - mr.t0) / mr.dt);
      k = std::max(k, kx >= double(kMaxSamples) ? kMaxSamples : int64_t(std::max(kx, 0.0)));
    }
    if (!above && level > 1 && !mustMarch) {
      --level;
      continue;
    }
    if (!above) {
      const double hit = marchSamples(s, mr, o, d, k, tx);
      if (hit >= 0) return hit;
    }
    if (tx >= mr.tEnd) break;
    t = tx;
    if (level < top) ++level;
  }
  return -1;
}

DenseReference denseReference(const reference::HeightPyramid& pyramid, const geo::Camera& cam, double heightScale) {
  return denseReference(pyramid, cam, heightScale, 1);
}

DenseReference denseReference(const reference::HeightPyramid& pyramid, const geo::Camera& cam, double heightScale,
                              int threads) {
  return denseReference(DenseBounds(pyramid, heightScale), cam, threads);
}

DenseReference denseReference(const DenseBounds& bounds, const geo::Camera& cam, int threads) {
  const reference::HeightPyramid& pyramid = bounds.pyramid();
  const clipmap::Manifest& m = pyramid.manifest();
  const double S = bounds.heightScale();
  const Level0Surface surface(pyramid, S);
  const layers::Colormap cmap = layers::resolveColormap("default", m.hMaxM);
  const double az = 315 * 3.14159265358979 / 180, el = 40 * 3.14159265358979 / 180;
  const glm::dvec3 sun{std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
  DenseReference ref;
  ref.t.assign(size_t(cam.width) * size_t(cam.height), -1);
  ref.rgb.resize(ref.t.size());
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<int> nextRow{0};
  auto work = [&] {
    for (int py; (py = nextRow.fetch_add(1)) < cam.height;)
    for (int px = 0; px < cam.width; ++px) {
      const glm::dvec3 o = cam.posGrid, d = cam.localToGridDir(cam.rayLocal(px + 0.5, py + 0.5));
      const double t = bounds.crossing(o, d);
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
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return ref;
}

namespace {

/// Felzenszwalb & Huttenlocher's 1D squared distance transform of f into d (the lower envelope
/// of the parabolas (q - p)^2 + f(p) over the finite samples p; all infinite: d infinite).
void distance1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int n = int(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[size_t(q)] == kInf) continue;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[size_t(k)];
      s = ((f[size_t(q)] + double(q) * q) - (f[size_t(p)] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[size_t(k)]) break;
      --k;
    }
    if (k < 0) s = -kInf;
    ++k;
    v[size_t(k)] = q;
    z[size_t(k)] = s;
    z[size_t(k) + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d.begin(), d.end(), kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[size_t(k) + 1] < q) ++k;
    const int p = v[size_t(k)];
    d[size_t(q)] = (q - p) * double(q - p) + f[size_t(p)];
  }
}

/// Squared Euclidean distance (px^2) from every pixel to the nearest set pixel of `seed`.
std::vector<double> distanceTransform(const std::vector<uint8_t>& seed, int w, int h) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(seed.size());
  for (size_t i = 0; i < seed.size(); ++i) g[i] = seed[i] ? 0 : kInf;
  const size_t n = size_t(std::max(w, h));
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < w; ++x) {
    f.resize(size_t(h));
    d.resize(size_t(h));
    for (int y = 0; y < h; ++y) f[size_t(y)] = g[size_t(y) * size_t(w) + size_t(x)];
    distance1d(f, d, v, z);
    for (int y = 0; y < h; ++y) g[size_t(y) * size_t(w) + size_t(x)] = d[size_t(y)];
  }
  for (int y = 0; y < h; ++y) {
    f.assign(g.begin() + ptrdiff_t(size_t(y) * size_t(w)), g.begin() + ptrdiff_t(size_t(y + 1) * size_t(w)));
    d.resize(size_t(w));
    distance1d(f, d, v, z);
    std::copy(d.begin(), d.end(), g.begin() + ptrdiff_t(size_t(y) * size_t(w)));
  }
  return g;
}

std::vector<uint8_t> silhouetteOf(const std::vector<uint8_t>& mask, int w, int h) {
  std::vector<uint8_t> s(mask.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      if (!mask[i]) continue;
      const bool edge = (x > 0 && !mask[i - 1]) || (x + 1 < w && !mask[i + 1]) || (y > 0 && !mask[i - size_t(w)]) ||
                        (y + 1 < h && !mask[i + size_t(w)]);
      s[i] = edge;
    }
  return s;
}

}  // namespace

SilhouetteError silhouetteError(const std::vector<uint8_t>& refMask, const std::vector<uint8_t>& testMask, int width,
                                int height) {
  const std::vector<uint8_t> a = silhouetteOf(refMask, width, height), b = silhouetteOf(testMask, width, height);
  const bool anyA = std::find(a.begin(), a.end(), 1) != a.end(), anyB = std::find(b.begin(), b.end(), 1) != b.end();
  SilhouetteError e;
  if (!anyA && !anyB) return e;
  const double diagonal = std::hypot(double(width), double(height));
  std::vector<double> dist;
  if (anyA != anyB) {
    const std::vector<uint8_t>& s = anyA ? a : b;
    e.pixels = int(std::count(s.begin(), s.end(), 1));
    e.meanPx = e.p95Px = e.maxPx = diagonal;
    return e;
  }
  const std::vector<double> toA = distanceTransform(a, width, height), toB = distanceTransform(b, width, height);
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i]) dist.push_back(std::sqrt(toB[i]));
    if (b[i]) dist.push_back(std::sqrt(toA[i]));
  }
  std::sort(dist.begin(), dist.end());
  double sum = 0;
  for (double x : dist) sum += x;
  e.pixels = int(dist.size());
  e.meanPx = sum / double(dist.size());
  e.p95Px = dist[dist.size() * 95 / 100];
  e.maxPx = dist.back();
  return e;
}

RefineError compareWithReference(const render::Frame& f, const DenseReference& ref, const geo::Camera& cam) {
  std::vector<double> err;
  double imgErr = 0, sq = 0;
  int mismatch = 0, both = 0;
  const size_t w = size_t(cam.width);
  std::vector<uint8_t> refMask(ref.t.size()), testMask(ref.t.size());
  for (size_t i = 0; i < ref.t.size(); ++i) {
    const bool gh = !std::isnan(f.hit[4 * i]), rh = ref.t[i] >= 0;
    refMask[i] = rh;
    testMask[i] = gh;
    mismatch += gh != rh;
    if (!gh || !rh) continue;
    ++both;
    const glm::dvec3 d = cam.localToGridDir(cam.rayLocal(double(i % w) + 0.5, double(i / w) + 0.5));
    err.push_back(std::abs(double(f.hit[4 * i + 3]) - ref.t[i]) * std::hypot(d.x, d.y));
    for (int c = 0; c < 3; ++c) {
      const int dc = int(f.rgba[4 * i + size_t(c)]) - ref.rgb[i][size_t(c)];
      imgErr += std::abs(dc);
      sq += double(dc) * dc;
    }
  }
  std::sort(err.begin(), err.end());
  RefineError e;
  e.hitMaskPct = 100.0 * mismatch / double(ref.t.size());
  e.depthP50 = err.empty() ? 0.0 : err[err.size() / 2];
  e.depthP95 = err.empty() ? 0.0 : err[err.size() * 95 / 100];
  e.imageMeanAbs = both ? imgErr / (3.0 * both) : 0.0;
  e.silhouette = silhouetteError(refMask, testMask, cam.width, cam.height);
  const double mse = both ? sq / (3.0 * both) : 0.0;
  e.psnrDb = mse > 0 ? std::min(99.0, 10.0 * std::log10(255.0 * 255.0 / mse)) : 99.0;
  return e;
}

}  // namespace tc::bench
