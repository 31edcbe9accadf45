#include "app/render/FrameFurniture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include "app/render/FrameParams.h"
#include "app/render/GlobeFrame.h"
#include "geo/Error.h"
#include "geo/Globe.h"
#include "layers/PointPlaces.h"

namespace tc::render {

namespace {

/// The finest store whose grid holds `ll` (the ground under the camera), or null.
const clipmap::Store* finestHolding(const std::vector<const clipmap::Store*>& stores, const geo::LatLon& ll) {
  const clipmap::Store* best = nullptr;
  double bestCell = std::numeric_limits<double>::infinity();
  for (const clipmap::Store* s : stores) {
    const clipmap::Manifest& m = s->manifest();
    const geo::Georef g = m.georef();
    glm::dvec2 cr;
    try {
      cr = g.geoToGrid(ll);
    } catch (const std::exception&) {  // beyond a UTM store's frame: not on this store
      continue;
    }
    if (!(cr.x >= 0 && cr.y >= 0 && cr.x <= double(m.width) && cr.y <= double(m.height))) continue;
    const glm::dvec2 a = g.gridToLocal({0, 0}), b = g.gridToLocal({1, 1});
    const double cell = std::abs(b.x - a.x) * std::abs(b.y - a.y);
    if (cell < bestCell) bestCell = cell, best = s;
  }
  return best;
}

}  // namespace

std::pair<double, double> legendRange(const clipmap::Manifest& m, const RenderOptions& o,
                                      const std::optional<std::pair<double, double>>& sceneHeights) {
  if (o.colormapRange) return *o.colormapRange;
  return sceneHeights ? *sceneHeights : std::make_pair(m.hMinM, m.hMaxM);
}

std::vector<draw::Placemark> placemarksOf(const RenderOptions& o) {
  std::vector<draw::Placemark> all = o.placemarks;
  if (o.placemarksFile.empty()) return all;
  static std::mutex m;
  static std::map<std::string, std::pair<std::filesystem::file_time_type, std::vector<draw::Placemark>>> cache;
  std::error_code ec;
  const auto when = std::filesystem::last_write_time(o.placemarksFile, ec);
  const std::lock_guard<std::mutex> lock(m);
  auto it = cache.find(o.placemarksFile);
  if (it == cache.end() || ec || it->second.first != when) {
    std::vector<draw::Placemark> read;
    try {
      for (const layers::PointPlace& p : layers::readPointPlaces(o.placemarksFile))
        read.push_back({p.latDeg, p.lonDeg, p.name});
    } catch (const std::exception& e) {
      throw Error(std::string("--placemarks: ") + e.what());
    }
    it = cache.insert_or_assign(o.placemarksFile, std::make_pair(when, std::move(read))).first;
  }
  all.insert(all.end(), it->second.second.begin(), it->second.second.end());
  return all;
}

ImageProjector imageProjector(const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose,
                              const RenderOptions& o, int w, int h) {
  if (stores.empty()) return {};
  const geo::Georef g0 = stores.front()->georef();
  const double scale = o.heightScale;
  // The height given, else the ground of the finest store holding the place (none: not drawn).
  const auto heightOf = [stores](double lat, double lon, double heightM) -> std::optional<double> {
    const clipmap::Store* s = finestHolding(stores, {lat, lon});
    if (!s) return std::nullopt;  // off every grid (beyond a UTM frame too)
    return std::isnan(heightM) ? s->groundHeight({lat, lon}) : heightM;
  };
  if (castOnGlobe(o, g0)) {
    const geo::GlobeCamera cam = geo::makeGlobeCamera(pose, o.fovDeg, w, h);
    return [cam, heightOf, scale, w, h](double lat, double lon,
                                        double heightM) -> std::optional<std::pair<double, double>> {
      const std::optional<double> z = heightOf(lat, lon, heightM);
      glm::dvec2 sc;
      if (!z || !cam.project(geo::ecefFromGeodetic(lat, lon, *z * scale), sc)) return std::nullopt;
      return std::make_pair(sc.x * w, (1 - sc.y) * h);
    };
  }
  const geo::Camera cam = geo::makeCamera(g0, pose, o.fovDeg, w, h);
  return [cam, heightOf, g0, scale, w, h](double lat, double lon,
                                          double heightM) -> std::optional<std::pair<double, double>> {
    const std::optional<double> z = heightOf(lat, lon, heightM);
    if (!z) return std::nullopt;
    glm::dvec2 cr;
    try {
      cr = g0.geoToGrid({lat, lon});
    } catch (const std::exception&) {
      return std::nullopt;
    }
    glm::dvec2 sc;
    if (!cam.projectGrid({cr.x, cr.y, *z * scale}, sc)) return std::nullopt;
    return std::make_pair(sc.x * w, (1 - sc.y) * h);
  };
}

std::function<std::optional<std::pair<double, double>>(const draw::Placemark&)> placemarkProjector(
    const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose, const RenderOptions& o, int w,
    int h) {
  ImageProjector p = imageProjector(stores, pose, o, w, h);
  if (!p) return {};
  return [p](const draw::Placemark& m) { return p(m.latDeg, m.lonDeg, std::nan("")); };
}

draw::FurnitureScene furnitureScene(const Frame& f, const std::vector<const clipmap::Store*>& stores,
                                    const geo::CameraPose& pose, const RenderOptions& o,
                                    const std::optional<std::pair<double, double>>& sceneHeights,
                                    layers::Colormap& colormap) {
  draw::FurnitureScene s;
  s.width = f.width;
  s.height = f.height;
  std::vector<geo::Georef> georefs;
  for (const clipmap::Store* st : stores) georefs.push_back(st->georef());
  s.ground = [&f, georefs](int px, int py) -> std::optional<draw::GroundPoint> {
    if (px < 0 || py < 0 || px >= f.width || py >= f.height) return std::nullopt;
    const size_t i = size_t(py) * size_t(f.width) + size_t(px);
    const float col = f.hit[4 * i], row = f.hit[4 * i + 1], h = f.hit[4 * i + 2];
    if (!std::isfinite(col) || !std::isfinite(row) || !std::isfinite(h)) return std::nullopt;
    const size_t k = f.store.empty() ? 0 : size_t(f.store[i]);
    if (k >= georefs.size()) return std::nullopt;
    const geo::LatLon ll = georefs[k].gridToGeo({double(col), double(row)});
    return draw::GroundPoint{ll.latDeg, ll.lonDeg, double(h)};
  };
  s.placemarks = placemarksOf(o);
  if (!s.placemarks.empty()) s.project = placemarkProjector(stores, pose, o, f.width, f.height);
  s.headingDeg = pose.headingDeg;
  if (const clipmap::Store* g = finestHolding(stores, {pose.latDeg, pose.lonDeg}))
    s.cameraAboveGroundM = pose.altM - g->groundHeight({pose.latDeg, pose.lonDeg}) * o.heightScale;
  if ((o.mode == ViewMode::Colormap || o.mode == ViewMode::Split) && !stores.empty()) {
    const clipmap::Manifest& m = stores.front()->manifest();
    colormap = frameColormap(m, o, sceneHeights);
    const std::pair<double, double> r = legendRange(m, o, sceneHeights);
    s.colormap = &colormap;
    s.legendLoM = r.first;
    s.legendHiM = r.second;
  }
  return s;
}

void drawFurniture(Frame& f, const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose,
                   const RenderOptions& o, const std::optional<std::pair<double, double>>& sceneHeights) {
  if ((o.furniture == 0 && o.placemarks.empty() && o.placemarksFile.empty()) || f.width <= 0 || f.height <= 0) return;
  layers::Colormap cm;
  const draw::FurnitureScene s = furnitureScene(f, stores, pose, o, sceneHeights, cm);
  const draw::FurnitureLayout l = draw::layoutFurniture(s, o.furniture, o.coords);
  draw::Canvas cv(f.width, f.height, std::move(f.rgba));
  draw::paintFurniture(l, cv);
  f.rgba = cv.take();
}

}  // namespace tc::render
