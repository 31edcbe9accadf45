#include "app/render/CentreHit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

namespace tc::render {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Cells of one level through the tiles they live in, each tile read once.
class LevelCells {
 public:
  LevelCells(const clipmap::Store& store, int level) : store_(store), m_(store.manifest()), level_(level) {}
  /// Max height (metres) of cell (cx, cy); NaN for nodata. False if its tile cannot be read.
  bool at(int64_t cx, int64_t cy, float& h) {
    const int tx = int(cx / m_.tileW), ty = int(cy / m_.tileH);
    auto it = tiles_.find({tx, ty});
    if (it == tiles_.end()) {
      std::vector<float> t(size_t(m_.tileW) * size_t(m_.tileH));
      if (store_.readTile(level_, tx, ty, t.data()) != clipmap::TileStatus::Ok) return false;
      it = tiles_.emplace(std::make_pair(tx, ty), std::move(t)).first;
    }
    h = it->second[size_t(cy % m_.tileH) * size_t(m_.tileW) + size_t(cx % m_.tileW)];
    return true;
  }

 private:
  const clipmap::Store& store_;
  const clipmap::Manifest& m_;
  int level_;
  std::map<std::pair<int, int>, std::vector<float>> tiles_;
};

/// The first box of level l the ray touches at t >= tFrom (before tOut): 1 hit, 0 none, -1 the
/// walk could not finish (step budget, unreadable tile).
int firstBoxHit(const clipmap::Store& store, int l, const glm::dvec3& o, const glm::dvec3& d, double S, double tFrom,
                double tOut, int maxSteps, double& tHit) {
  const clipmap::Manifest& m = store.manifest();
  const clipmap::LevelInfo& li = m.levels[size_t(l)];
  const double s = std::ldexp(1.0, l);
  LevelCells cells(store, l);
  const glm::dvec3 p = o + tFrom * d;
  // The cell the ray is in or entering at tFrom (on a border: the one ahead).
  auto cellOf = [&](double x, double dx, int64_t n) {
    const double u = x / s;
    const double c = dx < 0 ? std::ceil(u) - 1 : std::floor(u);
    return std::clamp<int64_t>(int64_t(c), 0, n - 1);
  };
  int64_t cx = cellOf(p.x, d.x, li.width), cy = cellOf(p.y, d.y, li.height);
  double t = tFrom;
  for (int step = 0; step < maxSteps; ++step) {
    const double tx = d.x > 0 ? ((double(cx) + 1) * s - o.x) / d.x : d.x < 0 ? (double(cx) * s - o.x) / d.x : kInf;
    const double ty = d.y > 0 ? ((double(cy) + 1) * s - o.y) / d.y : d.y < 0 ? (double(cy) * s - o.y) / d.y : kInf;
    const double te = std::max(std::min({tx, ty, tOut}), t);
    float hv = 0;
    if (!cells.at(cx, cy, hv)) return -1;
    if (!std::isnan(hv)) {
      const double h = double(hv) * S, zen = o.z + t * d.z, zex = o.z + te * d.z;
      if (std::min(zen, zex) <= h) {
        tHit = zen > h ? t + (h - zen) / d.z : t;  // through the top face, or the side
        return 1;
      }
    }
    t = te;
    if (t >= tOut) return 0;
    if (tx <= ty) cx += d.x > 0 ? 1 : -1;
    if (ty <= tx) cy += d.y > 0 ? 1 : -1;
    if (cx < 0 || cy < 0 || cx >= li.width || cy >= li.height) return 0;
  }
  return -1;
}

}  // namespace

bool centreRayHit(const clipmap::Store& store, const glm::dvec3& o, const glm::dvec3& d, double S, glm::dvec3& hit,
                  int maxStepsPerLevel) {
  const clipmap::Manifest& m = store.manifest();
  const double lo[3] = {0, 0, m.hMinM * S}, hi[3] = {double(m.width), double(m.height), m.hMaxM * S};
  double tIn = 0, tOut = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    tIn = std::max(tIn, std::min(a, b));
    tOut = std::min(tOut, std::max(a, b));
  }
  if (!(tIn <= tOut)) return false;
  double t = tIn;
  bool any = false;
  for (int l = m.levelCount() - 1; l >= 0; --l) {
    double tl = 0;
    const int r = firstBoxHit(store, l, o, d, S, t, tOut, maxStepsPerLevel, tl);
    if (r == 0) return false;  // no box of this level: none of level 0 either
    if (r < 0) break;          // the coarser level's hit stands
    t = tl;
    any = true;
  }
  if (!any) return false;
  hit = o + t * d;
  return true;
}

}  // namespace tc::render
