#include "app/measure/Ground.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geo/Error.h"
#include "geo/Globe.h"
#include "geo/Proj.h"

namespace tc::measure {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

GroundModel::GroundModel(const clipmap::Store& store, bool seaSurface, Load load)
    : georef_(store.georef()),
      geoid_(store.manifest().datum == geo::HeightDatum::Geoid),
      sea_(seaSurface),
      width_(store.manifest().width),
      height_(store.manifest().height),
      wrap_(georef_.wrapColumns()) {
  if (load == Load::Tiles) {
    store_ = &store;
    tileW_ = store.manifest().tileW;
    tileH_ = store.manifest().tileH;
    tilesX_ = (width_ + tileW_ - 1) / tileW_;
    return;
  }
  h_ = store.readLevel(0);
  if (sea_) raiseToSea(h_.data(), 0, 0, width_, height_, width_);
}

void GroundModel::raiseToSea(float* h, int64_t col0, int64_t row0, int64_t w, int64_t rows, int64_t stride) const {
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t c = 0; c < w; ++c) {
      float& v = h[size_t(r * stride + c)];
      if (std::isnan(v)) continue;
      double sea = 0;
      if (!geoid_) {
        const geo::LatLon p = georef_.gridToGeo(glm::dvec2(double(col0 + c) + 0.5, double(row0 + r) + 0.5));
        sea = geo::proj::egm96UndulationM(p.latDeg, p.lonDeg);
      }
      v = std::max(v, float(sea));
    }
}

double GroundModel::sample(int64_t col, int64_t row) const {
  if (wrap_ > 0) col = ((col % wrap_) + wrap_) % wrap_;
  col = std::clamp<int64_t>(col, 0, width_ - 1);
  row = std::clamp<int64_t>(row, 0, height_ - 1);
  if (store_) return tileSample(col, row);
  return double(h_[size_t(row * width_ + col)]);
}

double GroundModel::tileSample(int64_t col, int64_t row) const {
  const int64_t tx = col / tileW_, ty = row / tileH_, key = tx + ty * tilesX_;
  if (key != lastKey_) {
    auto it = tiles_.find(key);
    if (it == tiles_.end()) {
      constexpr size_t kMaxBytes = size_t(256) << 20;
      const size_t tileBytes = size_t(tileW_) * size_t(tileH_) * sizeof(float);
      if ((tiles_.size() + 1) * tileBytes > kMaxBytes) tiles_.clear();  // start afresh: samples move along a line
      std::vector<float> t(size_t(tileW_) * size_t(tileH_));
      const clipmap::TileStatus st = store_->readTile(0, int(tx), int(ty), t.data());
      if (st != clipmap::TileStatus::Ok)
        throw fileError(store_->path(), "tile 0/" + std::to_string(tx) + "/" + std::to_string(ty) + ": " +
                                            clipmap::toString(st) + " (rebuild the store with terracast build)");
      if (sea_)
        raiseToSea(t.data(), tx * tileW_, ty * tileH_, std::min<int64_t>(tileW_, width_ - tx * tileW_),
                   std::min<int64_t>(tileH_, height_ - ty * tileH_), tileW_);
      ++tilesRead_;
      it = tiles_.emplace(key, std::move(t)).first;
    }
    lastKey_ = key;
    last_ = it->second.data();
  }
  return double(last_[size_t(row - (row / tileH_) * tileH_) * size_t(tileW_) + size_t(col - tx * tileW_)]);
}

glm::dvec2 GroundModel::gridOf(const geo::LatLon& ll) const {
  try {
    return georef_.geoToGrid(ll);
  } catch (const std::exception&) {  // far outside a projected zone
    return glm::dvec2(-1e9);
  }
}

bool GroundModel::onGrid(glm::dvec2 g) const {
  return g.x >= 0 && g.y >= 0 && g.x <= double(width_) && g.y <= double(height_);
}

bool GroundModel::holds(const geo::LatLon& ll) const { return onGrid(gridOf(ll)); }

double GroundModel::heightAt(const geo::LatLon& ll) const { return heightAtGrid(gridOf(ll), ll); }

double GroundModel::heightAtGrid(glm::dvec2 g, const geo::LatLon& ll) const {
  const double h = storeHeightAtGrid(g);
  if (std::isnan(h) || !geoid_) return h;
  return h + geo::proj::egm96UndulationM(ll.latDeg, ll.lonDeg);
}

double GroundModel::storeHeightAt(const geo::LatLon& ll) const { return storeHeightAtGrid(gridOf(ll)); }

double GroundModel::storeHeightAtGrid(glm::dvec2 g) const {
  if (!onGrid(g)) return kNaN;
  // Cell centres at (i + 0.5, j + 0.5): the four around g and the weights between them.
  const double x = g.x - 0.5, y = g.y - 0.5;
  const int64_t i = int64_t(std::floor(x)), j = int64_t(std::floor(y));
  const double fx = x - double(i), fy = y - double(j);
  const double h00 = sample(i, j), h10 = sample(i + 1, j), h01 = sample(i, j + 1), h11 = sample(i + 1, j + 1);
  double h = (h00 * (1 - fx) + h10 * fx) * (1 - fy) + (h01 * (1 - fx) + h11 * fx) * fy;
  if (std::isnan(h)) h = sample(int64_t(std::floor(g.x)), int64_t(std::floor(g.y)));  // the cell holding g
  return h;
}

double GroundModel::cellMetresAt(const geo::LatLon& ll) const {
  const glm::dvec2 g = georef_.geoToGrid(ll);
  auto ecef = [&](glm::dvec2 p) {
    const geo::LatLon q = georef_.gridToGeo(p);
    return geo::ecefFromGeodetic(q.latDeg, q.lonDeg, 0);
  };
  const glm::dvec3 o = ecef(g);
  const double east = glm::length(ecef(g + glm::dvec2(1, 0)) - o), south = glm::length(ecef(g + glm::dvec2(0, 1)) - o);
  const double m = std::min(east > 0 ? east : south, south > 0 ? south : east);
  return m > 0 ? m : 1.0;  // a pole row's zero-width column: its height instead
}

}  // namespace tc::measure
