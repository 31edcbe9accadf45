#include "app/render/StoreStack.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>

#include "app/render/ShaderProgram.h"
#include "clipmap/ColorLayer.h"
#include "geo/Error.h"
#include "geo/Globe.h"
#include "geo/Proj.h"

namespace tc::render {

namespace {

constexpr double kDeg = M_PI / 180.0;

/// Whether two footprints' bounds overlap (longitudes modulo 360).
bool overlaps(const Footprint& a, const Footprint& b) {
  if (a.north < b.south || b.north < a.south) return false;
  if (a.east - a.west >= 360.0 - 1e-9 || b.east - b.west >= 360.0 - 1e-9) return true;
  for (int k = -1; k <= 1; ++k) {
    const double w = b.west + 360.0 * k, e = b.east + 360.0 * k;
    if (!(e < a.west || w > a.east)) return true;
  }
  return false;
}

}  // namespace

double curvedFrameErrorM(double rhoM, double radiusM) {
  const double r2 = radiusM * radiusM;
  return rhoM * rhoM * rhoM / (6.0 * r2) + rhoM * rhoM * rhoM * rhoM / (8.0 * r2 * radiusM);
}

StoreStack::StoreStack(const std::vector<const clipmap::Store*>& stores, const RenderOptions& options)
    : stores_(stores), opt_(options) {
  if (stores_.empty()) throw Error("no store to cast");
  for (const clipmap::Store* s : stores_) footprints_.push_back(footprintOf(*s));
  order_.resize(stores_.size());
  std::iota(order_.begin(), order_.end(), size_t(0));
  // Finest first; at equal cells the later named first (it lies on top).
  std::stable_sort(order_.begin(), order_.end(), [&](size_t a, size_t b) {
    const double ca = footprints_[a].cellMetres, cb = footprints_[b].cellMetres;
    if (std::abs(ca - cb) > 1e-9 * std::max(ca, cb)) return ca < cb;
    return a > b;
  });
  base_ = largestFootprint(footprints_);
  castOrder_ = {base_};  // the base store first: its sky is the frame's
  for (size_t i : order_)
    if (i != base_) castOrder_.push_back(i);
  // One vertical datum, the base store's: a store measured from the other surface is moved by
  // the EGM96 geoid's height N at its centre (ellipsoidal = geoid height + N), exact to N's
  // spread over it (sampled 9 x 9: a city's is centimetres, a 1-degree tile's a metre or two).
  shifts_.resize(stores_.size());
  const geo::HeightDatum common = stores_[base_]->manifest().datum;
  for (size_t i = 0; i < stores_.size(); ++i) {
    const geo::HeightDatum d = stores_[i]->manifest().datum;
    if (d == common) continue;
    const Footprint& f = footprints_[i];
    const double sign = d == geo::HeightDatum::Ellipsoid ? -1.0 : 1.0;  // ellipsoidal - N = geoid height
    VerticalShift& v = shifts_[i];
    v.applied = true;
    v.metres = sign * geo::proj::egm96UndulationM(0.5 * (f.south + f.north), 0.5 * (f.west + f.east));
    for (int a = 0; a <= 8; ++a)
      for (int b = 0; b <= 8; ++b) {
        const double lat = f.south + (f.north - f.south) * a / 8.0, lon = f.west + (f.east - f.west) * b / 8.0;
        v.spreadM = std::max(v.spreadM, std::abs(sign * geo::proj::egm96UndulationM(lat, lon) - v.metres));
      }
  }
  double lo = 1e300, hi = -1e300;
  for (size_t i = 0; i < stores_.size(); ++i) {
    lo = std::min(lo, stores_[i]->manifest().hMinM + shifts_[i].metres);
    hi = std::max(hi, stores_[i]->manifest().hMaxM + shifts_[i].metres);
  }
  // Stores meet where their frames agree: on the globe, or in one projected CRS. A flat
  // geographic frame has its own scale (the metres of a degree at its reference latitude), so
  // two stores cast flat would not meet.
  for (size_t i = 0; i < stores_.size(); ++i) {
    const geo::Georef g = stores_[i]->georef();
    if (g.crs().kind != geo::CrsKind::Geographic || earthFor(opt_, g) == EarthModel::Globe) continue;
    throw Error(stores_[i]->path() + ": several stores meet on the globe, and this geographic store would be cast flat (" +
                (opt_.refine == RefineMode::Bicubic
                     ? std::string("--refine bicubic: the globe refines linear; give --refine linear or auto")
                                                 : std::string("--earth flat; give --earth auto")) +
                ")");
  }
  {
    std::vector<std::string> paths;
    for (const clipmap::Store* st : stores_) {
      paths.push_back(st->path());
      layerNames_.push_back(clipmap::listColorLayers(st->path()));
    }
    validateForStores(opt_, paths);
  }
  casters_.resize(stores_.size());
  // Where each store that can make a hole (all but the coarsest) has data.
  for (size_t k = 0; k + 1 < order_.size(); ++k) footprints_[order_[k]].coverage = coverageOf(*stores_[order_[k]]);
  for (size_t k = 0; k < order_.size(); ++k) {
    const size_t i = order_[k];
    casters_[i] = std::make_unique<RayCaster>(*stores_[i], optionsForStore(opt_, layerNames_[i]));
    std::vector<Footprint> finer;
    for (size_t m = 0; m < k; ++m)
      if (overlaps(footprints_[order_[m]], footprints_[i])) finer.push_back(footprints_[order_[m]]);
    casters_[i]->setHoles(finer);
    casters_[i]->setSceneHeights(lo, hi);
  }
  sceneHeights_ = {lo, hi};
}

void StoreStack::setOptions(const RenderOptions& o) {
  for (size_t i = 0; i < casters_.size(); ++i) casters_[i]->setOptions(optionsForStore(o, layerNames_[i]));
  opt_ = o;
}

size_t StoreStack::finestAt(geo::LatLon p) const {
  const int i = finestFootprintAt(footprints_, p);
  return i < 0 ? base_ : size_t(i);
}

std::vector<StoreStack::View> StoreStack::views(const geo::CameraPose& pose) const {
  std::vector<View> out(stores_.size());
  const glm::dvec3 nadir = geo::ecefFromGeodetic(pose.latDeg, pose.lonDeg, 0.0);
  const double pixelAngle = opt_.fovDeg * kDeg / double(opt_.height);
  for (size_t i = 0; i < stores_.size(); ++i) {
    const geo::Georef georef = stores_[i]->georef();
    try {
      out[i].cam = geo::makeCamera(georef, storePose(i, pose), opt_.fovDeg, opt_.width, opt_.height);
    } catch (const std::exception& e) {
      out[i].skipped = std::string("the camera is beyond its CRS (") + e.what() + ")";
      continue;
    }
    if (georef.crs().kind == geo::CrsKind::Geographic) continue;
    if (casters_[i]->frameModel(*out[i].cam) != FrameModel::Curved) continue;
    double rho = 0;
    for (const geo::LatLon& c : footprints_[i].corner)
      rho = std::max(rho, glm::length(geo::ecefFromGeodetic(c.latDeg, c.lonDeg, 0.0) - nadir));
    const double radius = geo::primeVerticalRadiusM(pose.latDeg);
    const double px = curvedFrameErrorM(rho, radius) / (std::hypot(rho, std::max(pose.altM, 1.0)) * pixelAngle);
    if (px > 0.5) {
      char b[160];
      std::snprintf(b, sizeof b, "its curved frame would misplace its far corner, %.0f km away, by %.1f px", rho / 1000, px);
      out[i].cam.reset();
      out[i].skipped = b;
    }
  }
  return out;
}

Frame StoreStack::render(const geo::CameraPose& pose, std::vector<View>* used) {
  std::vector<View> v = views(pose);
  Frame out;
  bool first = true;
  for (size_t i : castOrder_) {
    if (!v[i].cam) continue;
    RayCaster& c = *casters_[i];
    if (c.options().streaming) c.settle(*v[i].cam);
    Frame f = c.render(*v[i].cam);
    const size_t n = size_t(f.width) * size_t(f.height);
    if (shifts_[i].applied)  // its heights on the common datum
      for (size_t p = 0; p < n; ++p) f.hit[4 * p + 2] = float(double(f.hit[4 * p + 2]) + shifts_[i].metres);
    if (first) {
      out = std::move(f);
      out.store.assign(n, uint8_t(255));
      for (size_t p = 0; p < n; ++p)
        if (out.info[4 * p + 2] > 0.5f) out.store[p] = uint8_t(i);
      first = false;
      continue;
    }
    for (size_t p = 0; p < n; ++p) {
      out.info[4 * p + 1] += f.info[4 * p + 1];  // every store's steps are this pixel's cost
      if (!(f.info[4 * p + 2] > 0.5f)) continue;
      const bool empty = out.store[p] == 255;
      if (!empty && !(f.hit[4 * p + 3] < out.hit[4 * p + 3])) continue;
      for (int k = 0; k < 4; ++k) out.hit[4 * p + k] = f.hit[4 * p + k];
      out.info[4 * p + 0] = f.info[4 * p + 0];
      out.info[4 * p + 2] = f.info[4 * p + 2];
      out.info[4 * p + 3] += f.info[4 * p + 3];
      for (int k = 0; k < 4; ++k) out.rgba[4 * p + k] = f.rgba[4 * p + k];
      out.store[p] = uint8_t(i);
    }
    out.gpuMs += f.gpuMs;
    out.wallMs += f.wallMs;
  }
  if (first) {  // nothing cast: every store skipped (cannot happen while the base is geographic)
    std::string why;
    for (size_t i = 0; i < v.size(); ++i) why += (i ? "; " : "") + stores_[i]->path() + ": " + v[i].skipped;
    throw Error("no store can be cast from this camera: " + why);
  }
  if (used) *used = std::move(v);
  return out;
}

FrameTiming StoreStack::step(const geo::CameraPose& pose) {
  const std::vector<View> v = views(pose);
  if (!composite_.get()) composite_ = buildComputeProgram("composite.comp");
  if (opt_.width != imgW_ || opt_.height != imgH_) {
    depth_ = createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(depth_.get(), 1, GL_RGBA32F, opt_.width, opt_.height);
    color_ = createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(color_.get(), 1, GL_RGBA8, opt_.width, opt_.height);
    imgW_ = opt_.width;
    imgH_ = opt_.height;
  }
  FrameTiming total;
  bool first = true;
  for (size_t i : castOrder_) {
    if (!v[i].cam) continue;
    const FrameTiming ft = casters_[i]->step(*v[i].cam);
    if (i == base_) {
      total = ft;
    } else {
      total.gpuMs += ft.gpuMs;
      total.wallMs += ft.wallMs;
      total.hostMs += ft.hostMs;
      total.residency.tilesLoaded += ft.residency.tilesLoaded;
      total.residency.tilesUploaded += ft.residency.tilesUploaded;
      total.residency.pending += ft.residency.pending;
    }
    glUseProgram(composite_.get());
    glUniform1i(0, GLint(i));
    glUniform1i(1, first ? 1 : 0);
    glBindImageTexture(0, casters_[i]->hitTexture(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA32F);
    glBindImageTexture(1, casters_[i]->colorTexture(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA8);
    glBindImageTexture(2, depth_.get(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
    glBindImageTexture(3, color_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    glDispatchCompute(GLuint((imgW_ + 7) / 8), GLuint((imgH_ + 7) / 8), 1);
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    first = false;
  }
  glFinish();
  return total;
}

bool StoreStack::probe(const geo::CameraPose& pose, int px, int py, size_t& storeIndex, glm::dvec3& out) const {
  if (!depth_.get() || px < 0 || py < 0 || px >= imgW_ || py >= imgH_) return false;
  float v[4];
  glGetTextureSubImage(depth_.get(), 0, px, py, 0, 1, 1, 1, GL_RGBA, GL_FLOAT, sizeof v, v);
  if (std::isnan(v[0]) || v[1] < 0 || size_t(v[1]) >= stores_.size()) return false;
  storeIndex = size_t(v[1]);
  const geo::Camera cam =
      geo::makeCamera(stores_[storeIndex]->georef(), storePose(storeIndex, pose), opt_.fovDeg, opt_.width, opt_.height);
  if (!casters_[storeIndex]->probe(cam, px, py, out)) return false;
  out.z += shifts_[storeIndex].metres;
  return true;
}

geo::CameraPose StoreStack::storePose(size_t i, const geo::CameraPose& pose) const {
  // Moving a store's heights up by d is casting it from a camera d lower (along the camera's
  // own vertical: off the store's by the angle between their normals, d / R of a pixel at most).
  geo::CameraPose p = pose;
  p.altM -= shifts_[i].metres;
  return p;
}

std::string StoreStack::earthText(const geo::CameraPose& pose) const {
  const std::vector<View> v = views(pose);
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string name = std::filesystem::path(stores_[i]->path()).filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tcs") == 0) name.resize(name.size() - 4);
    s += (i ? ", " : "") + name + " " + (v[i].cam ? toString(casters_[i]->frameModel(*v[i].cam)) : "not cast");
  }
  return s;
}

std::string StoreStack::describeShift(size_t i) const {
  const VerticalShift& v = shifts_[i];
  if (!v.applied) return {};
  char b[256];
  std::snprintf(b, sizeof b, "%s: heights above the %s, placed on the %s of %s: %+.2f m (EGM96 at its centre; %.2f m "
                "spread across it)",
                stores_[i]->path().c_str(), geo::toString(stores_[i]->manifest().datum),
                geo::toString(stores_[base_]->manifest().datum), stores_[base_]->path().c_str(), v.metres, v.spreadM);
  return b;
}

}  // namespace tc::render
