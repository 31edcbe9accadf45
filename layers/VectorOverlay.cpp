#include "layers/VectorOverlay.h"

#include <gdal.h>
#include <gdal_alg.h>
#include <ogr_api.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "geo/Error.h"
#include "layers/OgrOpen.h"
#include "layers/X11Colours.h"

namespace tc::layers {

namespace {

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::array<uint8_t, 4> parseColour(const std::string& key, const std::string& v) {
  auto bad = [&] {
    return Error("--vector-style: " + key + "=" + v + " is not a colour (#RRGGBB, #RRGGBBAA or an X11 name)");
  };
  if (!v.empty() && v[0] == '#') {
    if (v.size() != 7 && v.size() != 9) throw bad();
    for (size_t i = 1; i < v.size(); ++i)
      if (!std::isxdigit(static_cast<unsigned char>(v[i]))) throw bad();
    std::array<uint8_t, 4> c{0, 0, 0, 255};
    for (size_t k = 0; k < (v.size() - 1) / 2; ++k)
      c[k] = uint8_t(std::strtol(v.substr(1 + 2 * k, 2).c_str(), nullptr, 16));
    return c;
  }
  const auto x = x11Colour(v);
  if (!x) throw bad();
  return {uint8_t((*x)[0]), uint8_t((*x)[1]), uint8_t((*x)[2]), 255};
}

double parseNumber(const std::string& key, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !(d >= lo && d <= hi)) {
    char b[64];
    std::snprintf(b, sizeof b, " (%g..%g)", lo, hi);
    throw Error("--vector-style: " + key + "=" + v + " is not a number" + b);
  }
  return d;
}

/// The lines to stroke of a line or polygon outline `g` in its source CRS, as a multi-line: in a
/// geographic CRS cut where an edge only closes a ring along the antimeridian or a pole, or jumps
/// across the map (more than 180 degrees of longitude): those are no border, and a stroke along
/// them would draw a line across the world.
std::unique_ptr<OGRMultiLineString> strokesOf(const OGRGeometry& g, bool geographic) {
  auto out = std::make_unique<OGRMultiLineString>();
  std::vector<const OGRLineString*> lines;
  std::unique_ptr<OGRGeometry> boundary;
  const OGRwkbGeometryType type = wkbFlatten(g.getGeometryType());
  const OGRGeometry* src = &g;
  if (type == wkbPolygon || type == wkbMultiPolygon) {
    boundary.reset(g.Boundary());
    if (!boundary) return out;
    src = boundary.get();
  }
  const OGRwkbGeometryType st = wkbFlatten(src->getGeometryType());
  if (st == wkbLineString || st == wkbLinearRing) {
    lines.push_back(src->toLineString());
  } else if (st == wkbMultiLineString) {
    for (const OGRLineString* l : *src->toMultiLineString()) lines.push_back(l);
  }
  for (const OGRLineString* l : lines) {
    OGRLineString piece;
    auto flush = [&] {
      if (piece.getNumPoints() >= 2) out->addGeometry(&piece);
      piece.empty();
    };
    for (int k = 0; k < l->getNumPoints(); ++k) {
      const double x = l->getX(k), y = l->getY(k);
      if (geographic && k > 0) {
        const double px = l->getX(k - 1), py = l->getY(k - 1);
        const bool seam = std::abs(px) > 179.9999 && std::abs(x) > 179.9999 && std::abs(px - x) < 1e-9;
        const bool pole = std::abs(py) > 89.9999 && std::abs(y) > 89.9999;
        if (seam || pole || std::abs(x - px) > 180) {
          flush();
        }
      }
      piece.addPoint(x, y);
    }
    flush();
  }
  return out;
}

}  // namespace

VectorStyle parseVectorStyle(const std::string& text) {
  VectorStyle s;
  size_t at = 0;
  while (at <= text.size()) {
    size_t comma = text.find(',', at);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = trim(text.substr(at, comma - at));
    at = comma + 1;
    if (item.empty()) {
      if (comma == text.size()) break;
      throw Error("--vector-style: '" + text +
                  "' has an empty item; give KEY=VALUE,... (stroke, width, fill, opacity)");
    }
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw Error("--vector-style: '" + item + "' is not KEY=VALUE (stroke, width, fill, opacity)");
    const std::string key = trim(item.substr(0, eq)), v = trim(item.substr(eq + 1));
    if (key == "stroke") {
      s.stroke = parseColour(key, v);
    } else if (key == "fill") {
      s.filled = v != "none";
      if (s.filled) s.fill = parseColour(key, v);
    } else if (key == "width") {
      std::string n = v;
      s.widthMetres = false;
      if (n.size() > 2 && n.compare(n.size() - 2, 2, "px") == 0) {
        n.resize(n.size() - 2);
      } else if (n.size() > 1 && n.back() == 'm') {
        n.pop_back();
        s.widthMetres = true;
      }
      s.width = parseNumber(key, n, s.widthMetres ? 0.01 : 1, s.widthMetres ? 1e6 : 64);
    } else if (key == "opacity") {
      s.opacity = parseNumber(key, v, 0, 1);
    } else {
      throw Error("--vector-style: unknown key '" + key + "' (stroke, width, fill, opacity)");
    }
  }
  return s;
}

struct VectorOverlay::Impl {
  VectorStyle style;
  std::vector<std::unique_ptr<OGRGeometry>> lines, polygons;  ///< in the grid's CRS
  std::vector<OGREnvelope> lineBox, polygonBox;
  OGREnvelope all;
  size_t skipped = 0;
};

VectorOverlay::VectorOverlay(const std::string& path, const VectorStyle& style, const geo::Crs& crs,
                             const std::array<double, 4>& area)
    : impl_(std::make_unique<Impl>()) {
  impl_->style = style;
  const std::unique_ptr<GDALDataset> ds = openVectorSource(path);
  OGRSpatialReference target;
  if (target.SetFromUserInput(crs.gdalDefinition().c_str()) != OGRERR_NONE)
    throw Error(path + ": the store's CRS (" + crs.describe() + ") is not one OGR knows");
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference wgs84 = wgs84Lonlat();
  for (OGRLayer* layer : ds->GetLayers()) {
    const OGRSpatialReference* srcSrs = layer->GetSpatialRef();
    OGRSpatialReference src = srcSrs ? *srcSrs : wgs84;
    src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&src, &target));
    if (!ct)
      throw Error(path + ": layer " + layer->GetName() + ": its CRS cannot be transformed into the store's (" +
                  crs.describe() + ")");
    // The area in the layer's CRS: the store's extent, its edges sampled, grown by a tenth (a
    // line just outside still reaches in with its width); features beyond it are not read, those
    // across it are cut to it (GEOS), so a world file drapes onto a UTM zone.
    std::unique_ptr<OGRCoordinateTransformation> back(OGRCreateCoordinateTransformation(&target, &src));
    OGREnvelope box;
    if (back) {
      for (int k = 0; k <= 16; ++k) {
        const double f = k / 16.0;
        const double xs[4] = {area[0] + f * (area[2] - area[0]), area[0] + f * (area[2] - area[0]), area[0], area[2]};
        const double ys[4] = {area[1], area[3], area[1] + f * (area[3] - area[1]), area[1] + f * (area[3] - area[1])};
        for (int q = 0; q < 4; ++q) {
          double x = xs[q], y = ys[q];
          if (back->Transform(1, &x, &y) && std::isfinite(x) && std::isfinite(y)) {
            OGREnvelope e;
            e.MinX = e.MaxX = x;
            e.MinY = e.MaxY = y;
            box.Merge(e);
          }
        }
      }
    }
    std::unique_ptr<OGRPolygon> clip;
    if (box.IsInit()) {
      const double gx = 0.1 * (box.MaxX - box.MinX) + 1e-9, gy = 0.1 * (box.MaxY - box.MinY) + 1e-9;
      box.MinX -= gx;
      box.MaxX += gx;
      box.MinY -= gy;
      box.MaxY += gy;
      layer->SetSpatialFilterRect(box.MinX, box.MinY, box.MaxX, box.MaxY);
      if (OGRGeometryFactory::haveGEOS()) {
        OGRLinearRing ring;
        ring.addPoint(box.MinX, box.MinY);
        ring.addPoint(box.MaxX, box.MinY);
        ring.addPoint(box.MaxX, box.MaxY);
        ring.addPoint(box.MinX, box.MaxY);
        ring.closeRings();
        clip = std::make_unique<OGRPolygon>();
        clip->addRing(&ring);
      }
    }
    layer->ResetReading();
    const bool geographic = src.IsGeographic();
    CPLPushErrorHandler(CPLQuietErrorHandler);  // PROJ's "outside of projection domain": counted instead
    struct PopHandler {
      ~PopHandler() { CPLPopErrorHandler(); }
    } pop;
    for (auto& f : *layer) {
      const OGRGeometry* g = f->GetGeometryRef();
      if (!g) continue;
      std::vector<std::pair<std::vector<std::unique_ptr<OGRGeometry>>*, std::unique_ptr<OGRGeometry>>> got;
      // Lines and polygon outlines are stroked; polygons are filled.
      std::vector<const OGRGeometry*> parts{g};
      if (wkbFlatten(g->getGeometryType()) == wkbGeometryCollection) {
        parts.clear();
        for (const OGRGeometry* p : *g->toGeometryCollection()) parts.push_back(p);
      }
      auto cut = [&](std::unique_ptr<OGRGeometry> geom) -> std::unique_ptr<OGRGeometry> {
        if (!clip || geom->IsEmpty()) return geom;
        OGREnvelope e;
        geom->getEnvelope(&e);
        if (box.Contains(e)) return geom;
        std::unique_ptr<OGRGeometry> in(geom->Intersection(clip.get()));
        return in ? std::move(in) : std::move(geom);
      };
      bool ok = true;
      for (const OGRGeometry* p : parts) {
        const OGRwkbGeometryType type = wkbFlatten(p->getGeometryType());
        const bool line = type == wkbLineString || type == wkbMultiLineString;
        const bool areal = type == wkbPolygon || type == wkbMultiPolygon;
        if (!line && !areal) continue;  // points: placemarks, not drawn here
        std::unique_ptr<OGRGeometry> strokes = cut(strokesOf(*p, geographic));
        if (strokes && !strokes->IsEmpty()) got.emplace_back(&impl_->lines, std::move(strokes));
        if (areal) {
          std::unique_ptr<OGRGeometry> a = cut(std::unique_ptr<OGRGeometry>(p->clone()));
          if (a && !a->IsEmpty()) got.emplace_back(&impl_->polygons, std::move(a));
        }
      }
      for (auto& [to, geom] : got) ok = ok && geom->transform(ct.get()) == OGRERR_NONE;
      if (!ok) {
        ++impl_->skipped;
        continue;
      }
      for (auto& [to, geom] : got) {
        OGREnvelope e;
        geom->getEnvelope(&e);
        (to == &impl_->lines ? impl_->lineBox : impl_->polygonBox).push_back(e);
        impl_->all.Merge(e);
        to->push_back(std::move(geom));
      }
    }
  }
  if (impl_->lines.empty() && impl_->polygons.empty())
    throw Error(path + ": no line or polygon of it meets the store" +
                (impl_->skipped ? " (" + std::to_string(impl_->skipped) + " features could not be transformed into " +
                                      crs.describe() + ")"
                                : std::string()) +
                "; give one with lines or polygons over the store's extent (terracast info shows it)");
}

VectorOverlay::~VectorOverlay() = default;

size_t VectorOverlay::lines() const { return impl_->lines.size(); }
size_t VectorOverlay::skipped() const { return impl_->skipped; }
size_t VectorOverlay::polygons() const { return impl_->polygons.size(); }
std::array<double, 4> VectorOverlay::extent() const {
  return {impl_->all.MinX, impl_->all.MinY, impl_->all.MaxX, impl_->all.MaxY};
}

namespace {

/// Burns `geoms` (those whose box meets the window) into `mask` (w x h bytes, transform gt) as 1.
void burn(const std::vector<std::unique_ptr<OGRGeometry>>& geoms, const std::vector<OGREnvelope>& boxes,
          const double gt[6], int64_t w, int64_t h, bool allTouched, std::vector<uint8_t>& mask) {
  OGREnvelope win;
  win.MinX = gt[0];
  win.MaxX = gt[0] + double(w) * gt[1];
  win.MaxY = gt[3];
  win.MinY = gt[3] + double(h) * gt[5];
  std::vector<OGRGeometryH> pick;
  for (size_t k = 0; k < geoms.size(); ++k)
    if (boxes[k].Intersects(win)) pick.push_back(OGRGeometry::ToHandle(geoms[k].get()));
  if (pick.empty()) return;
  GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", int(w), int(h), 1, GDT_Byte, nullptr);
  if (!mem) throw Error(std::string("vector layer: GDAL cannot make a raster (") + CPLGetLastErrorMsg() + ")");
  GDALSetGeoTransform(mem, const_cast<double*>(gt));
  int band = 1;
  std::vector<double> one(pick.size(), 1.0);
  const char* opts[] = {allTouched ? "ALL_TOUCHED=TRUE" : nullptr, nullptr};
  CPLErr e = GDALRasterizeGeometries(mem, 1, &band, int(pick.size()), pick.data(), nullptr, nullptr, one.data(),
                                     const_cast<char**>(opts), nullptr, nullptr);
  if (e == CE_None)
    e = GDALRasterIO(GDALGetRasterBand(mem, 1), GF_Read, 0, 0, int(w), int(h), mask.data(), int(w), int(h), GDT_Byte, 0,
                     0);
  GDALClose(mem);
  if (e != CE_None) throw Error(std::string("vector layer: GDAL cannot rasterize (") + CPLGetLastErrorMsg() + ")");
}

}  // namespace

void VectorOverlay::draw(const geo::GeoTransform& t, double texelMetres, int64_t width, int64_t row0, int64_t rows,
                         uint8_t* rgba) const {
  const VectorStyle& s = impl_->style;
  const double widthTexels = s.widthMetres ? s.width / std::max(texelMetres, 1e-9) : s.width;
  // A line `width` texels wide: the texels it touches and those within (width - 1) / 2 of them.
  const double radius = std::max(0.0, (widthTexels - 1) / 2);
  const int64_t pad = int64_t(std::ceil(radius));
  const int64_t h = rows + 2 * pad;
  const double gt[6] = {t.x0, t.dx, 0, t.y0 + double(row0 - pad) * t.dy, 0, t.dy};
  auto alpha = [&](uint8_t a) { return uint8_t(std::lround(double(a) * s.opacity)); };
  if (s.filled && !impl_->polygons.empty()) {
    std::vector<uint8_t> fill(size_t(width * h), 0);
    burn(impl_->polygons, impl_->polygonBox, gt, width, h, false, fill);
    const std::array<uint8_t, 4> c{s.fill[0], s.fill[1], s.fill[2], alpha(s.fill[3])};
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t x = 0; x < width; ++x)
        if (fill[size_t((r + pad) * width + x)]) std::memcpy(rgba + 4 * (r * width + x), c.data(), 4);
  }
  if (impl_->lines.empty()) return;
  std::vector<uint8_t> line(size_t(width * h), 0);
  burn(impl_->lines, impl_->lineBox, gt, width, h, true, line);
  const std::array<uint8_t, 4> c{s.stroke[0], s.stroke[1], s.stroke[2], alpha(s.stroke[3])};
  std::vector<std::pair<int64_t, int64_t>> disc;
  for (int64_t dy = -pad; dy <= pad; ++dy)
    for (int64_t dx = -pad; dx <= pad; ++dx)
      if (double(dx * dx + dy * dy) <= radius * radius + 1e-9) disc.push_back({dx, dy});
  for (int64_t r = 0; r < h; ++r)
    for (int64_t x = 0; x < width; ++x) {
      if (!line[size_t(r * width + x)]) continue;
      for (const auto& [dx, dy] : disc) {
        const int64_t ox = x + dx, oy = r + dy - pad;
        if (ox < 0 || ox >= width || oy < 0 || oy >= rows) continue;
        std::memcpy(rgba + 4 * (oy * width + ox), c.data(), 4);
      }
    }
}

}  // namespace tc::layers
