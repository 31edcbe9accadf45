// terracast build SRC -o STORE: a source raster -> max-pyramid tile store, out of core.
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "clipmap/ColorLayer.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "clipmap/StoreDirectory.h"
#include "geo/Error.h"
#include "layers/ColorImage.h"
#include "layers/Colormap.h"
#include "layers/GdalSource.h"
#include "layers/VectorOverlay.h"

namespace tc::cli {

namespace {

using clipmap::sameCrs;
/// The most bands a raster may have (GDAL has no limit; a band number past this is a typo).
constexpr int kMaxBand = 65535;

/// --color IMG and its options -> the colour image, read and checked before anything is built.
/// West, south, east, north of a grid in its CRS units.
std::array<double, 4> nativeExtent(const geo::GeoTransform& t, int64_t w, int64_t h) {
  const double x1 = t.x0 + double(w) * t.dx, y1 = t.y0 + double(h) * t.dy;
  return {std::min(t.x0, x1), std::min(t.y0, y1), std::max(t.x0, x1), std::max(t.y0, y1)};
}

/// The part of the heights' extent the colour covers (0..1; longitudes modulo 360 where both
/// are geographic).
double overlapFraction(const std::array<double, 4>& c, const std::array<double, 4>& h, bool geographic) {
  double best = 0;
  for (int k = geographic ? -1 : 0; k <= (geographic ? 1 : 0); ++k) {
    const double sx = 360.0 * k;
    const double ox = std::min(c[2] + sx, h[2]) - std::max(c[0] + sx, h[0]),
                 oy = std::min(c[3], h[3]) - std::max(c[1], h[1]);
    if (ox > 0 && oy > 0) best = std::max(best, ox * oy / ((h[2] - h[0]) * (h[3] - h[1])));
  }
  return best;
}

std::unique_ptr<layers::ColorSource> readColorOption(const Args& a, const geo::Georef& heights) {
  const geo::Crs& heightCrs = heights.crs();
  const std::string img = *a.get("--color");
  layers::ColorReadOptions co;
  if (auto b = a.get("--color-bands")) {
    std::stringstream ss(*b);
    for (std::string item; std::getline(ss, item, ',');) {
      const std::optional<double> v = geo::parseFinite(item);
      if (!v || *v != std::floor(*v) || *v < 1 || *v > kMaxBand)
        throw Error("--color-bands: '" + *b + "' is not a list of band numbers (1.." + std::to_string(kMaxBand) + ")");
      co.bands.push_back(int(*v));
    }
    if (b->empty() || b->back() == ',') throw Error("--color-bands: '" + *b + "' is not a list of band numbers");
  }
  const std::string stretch = a.get("--color-stretch").value_or("none");
  if (stretch == "none") {
    co.stretch = layers::ColorReadOptions::Stretch::None;
  } else if (stretch == "auto") {
    co.stretch = layers::ColorReadOptions::Stretch::Auto;
  } else {
    const auto r = layers::parseRange(stretch, "--color-stretch (none, auto or LO/HI)");
    co.stretch = layers::ColorReadOptions::Stretch::Fixed;
    co.lo = r.first;
    co.hi = r.second;
  }
  if (auto e = a.get("--color-extent")) {
    std::array<double, 4> v{};
    std::stringstream ss(*e);
    int n = 0;
    for (std::string item; std::getline(ss, item, ',') && n < 5; ++n) {
      const std::optional<double> x = geo::parseFinite(item);
      if (n < 4 && x) v[size_t(n)] = *x;
      if (n >= 4 || !x) n = 5;
    }
    if (n != 4 || e->back() == ',') throw Error("--color-extent: '" + *e + "' is not WEST,SOUTH,EAST,NORTH");
    if (!(v[0] < v[2] && v[1] < v[3])) throw Error("--color-extent: '" + *e + "' needs WEST < EAST and SOUTH < NORTH");
    co.extent = v;
    co.extentCrs = heightCrs;
  }
  co.targetCrs = heightCrs;
  const std::array<double, 4> hx = nativeExtent(heights.transform(), heights.width(), heights.height());
  co.targetExtent = hx;
  // SYNTHETIC imagery (scale tests) over the heights' extent, or --color-extent's.
  std::unique_ptr<layers::ColorSource> src = layers::openSyntheticImagery(img, heightCrs, co.extent.value_or(hx));
  if (!src) src = layers::openColorRaster(img, co);
  const layers::ColorSource& ci = *src;
  if (!sameCrs(ci.crs, heightCrs))
    throw fileError(img, "is in " + ci.crs.describe() + ", the heights in " + heightCrs.describe() +
                             "; place it with --color-extent in the heights' CRS");
  // A layer that lies beside the heights would render nothing of itself: refused, both extents said.
  const std::array<double, 4> cx = nativeExtent(ci.transform, ci.width, ci.height);
  if (overlapFraction(cx, hx, heightCrs.kind == geo::CrsKind::Geographic) <= 0) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "covers %.6g..%.6g x %.6g..%.6g, the heights %.6g..%.6g x %.6g..%.6g (west..east x south..north, "
                  "%s): they do not overlap; give the image of this place, or its extent with --color-extent",
                  cx[0], cx[2], cx[1], cx[3], hx[0], hx[2], hx[1], hx[3], heightCrs.describe().c_str());
    throw fileError(a.get("--color-extent") ? std::string("--color-extent") : img, b);
  }
  return src;
}

/// A layer's name: --color-name (--vector-name), else the image's (vector file's) file name. It
/// becomes a directory name (STORE/color/NAME.tcs), so it is checked before anything is read or built.
std::string layerName(const Args& a, const std::string& fileOpt = "--color") {
  const std::string opt = fileOpt + "-name";
  const bool given = a.get(opt).has_value();
  const std::string name = a.get(opt).value_or(std::filesystem::path(*a.get(fileOpt)).stem().string());
  std::string shown;  // control bytes are never echoed to the terminal
  for (char c : name.substr(0, 80)) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", unsigned(static_cast<unsigned char>(c)));
    shown += std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : std::string(hex);
  }
  if (name.size() > 80) shown += "...";
  const std::string what =
      given ? opt + ": '" + shown + "'"
            : "the " + std::string(fileOpt == "--color" ? "colour" : "vector") + " layer name '" + shown + "' (from the " +
                  (fileOpt == "--color" ? "image's" : "vector file's") + " file name; set " + opt + ")";
  constexpr size_t kMaxName = 64;
  if (name.empty()) throw Error(given ? opt + ": empty; give a name (letters, digits, '-' and '_')" : what + " is empty");
  if (name.size() > kMaxName) throw Error(what + " is longer than 64 characters");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw Error(what + " may use letters, digits, '-' and '_' only");
  return name;
}

/// terracast build --vector FILE -o STORE: the vector file drawn into a colour layer of STORE on
/// the heights' grid, --vector-resolution times finer, cut to the features' extent.
int buildVectorLayer(const Args& a, const std::string& out, int tileSize, const std::atomic<bool>* cancel) {
  const std::string file = *a.get("--vector");
  const std::string name = layerName(a, "--vector");
  const layers::VectorStyle style = layers::parseVectorStyle(a.get("--vector-style").value_or(""));
  const clipmap::Store store = clipmap::Store::open(out);
  const geo::Georef g = store.georef();
  // Texels per height cell each way: --vector-resolution, else the most of 1..4 that keeps the
  // layer's level 0 within 8192 texels a side (a layer is RGBA8, 4 bytes a texel).
  const int finer = a.has("--vector-resolution")
                        ? a.integer("--vector-resolution", 4, 1, 64, "texels")
                        : int(std::clamp<int64_t>(8192 / std::max(g.width(), g.height()), 1, 4));
  const geo::GeoTransform& gt0 = g.transform();
  const std::array<double, 4> area{std::min(gt0.x0, gt0.x0 + double(g.width()) * gt0.dx),
                                   std::min(gt0.y0, gt0.y0 + double(g.height()) * gt0.dy),
                                   std::max(gt0.x0, gt0.x0 + double(g.width()) * gt0.dx),
                                   std::max(gt0.y0, gt0.y0 + double(g.height()) * gt0.dy)};
  const layers::VectorOverlay overlay(file, style, g.crs(), area);
  // The layer's grid: the heights' cells split `finer` times, over the features' extent (and a
  // line's width) within the heights' own (and, geographic, within the poles).
  const geo::GeoTransform& t = g.transform();
  const std::array<double, 4> e = overlay.extent();
  const double cellM = std::min(g.metresPerColumn(), g.metresPerRow());
  const double marginCells = (style.widthMetres ? style.width / cellM : style.width / finer) + 1;
  const double k = double(finer);
  auto texels = [&](double v, double lo, double hi) { return int64_t(std::clamp(v, lo, hi)); };
  const int64_t x0 = texels(std::floor(((e[0] - t.x0) / t.dx - marginCells) * k), 0, double(g.width()) * k);
  const int64_t x1 = texels(std::ceil(((e[2] - t.x0) / t.dx + marginCells) * k), 0, double(g.width()) * k);
  double yTop = 0, yBottom = double(g.height()) * k;
  if (g.crs().kind == geo::CrsKind::Geographic) {
    yTop = std::max(yTop, std::ceil((90 - t.y0) / t.dy * k));
    yBottom = std::min(yBottom, std::floor((-90 - t.y0) / t.dy * k));
  }
  const int64_t y0 = texels(std::floor(((e[3] - t.y0) / t.dy - marginCells) * k), yTop, yBottom);
  const int64_t y1 = texels(std::ceil(((e[1] - t.y0) / t.dy + marginCells) * k), yTop, yBottom);
  if (x1 <= x0 || y1 <= y0)
    throw Error(file + ": its features lie outside " + out + " (terracast info shows the store's extent)");
  struct Grid final : layers::ColorSource {
    void readRows(int64_t, int64_t, uint8_t*) override {}
  } grid;
  grid.source = file;
  grid.crs = g.crs();
  grid.transform = {t.x0 + double(x0) * t.dx / k, t.dx / k, t.y0 + double(y0) * t.dy / k, t.dy / k};
  grid.width = x1 - x0;
  grid.height = y1 - y0;
  const clipmap::DrawLevelRows draw = [&](int level, int64_t r, int64_t rows, uint8_t* rgba) {
    const double scale = std::ldexp(1.0, level);
    const geo::GeoTransform lt{grid.transform.x0, grid.transform.dx * scale, grid.transform.y0, grid.transform.dy * scale};
    const int64_t w = (grid.width + (int64_t(1) << level) - 1) >> level;
    overlay.draw(lt, cellM * scale / finer, w, r, rows, rgba);
  };
  const std::string dir = clipmap::colorLayerDir(out, name);
  const clipmap::BuildStats st = clipmap::buildDrawnLayer(grid, draw, dir, tileSize, a.has("--force"), cancel);
  if (!a.has("--quiet"))
    std::printf("%s: vector layer, %zu lines and %zu polygons drawn into %lld x %lld texels (%.3g m), %d levels, %lld "
                "tiles, %.1f MiB%s\n",
                dir.c_str(), overlay.lines(), overlay.polygons(), (long long)grid.width, (long long)grid.height,
                cellM / finer, st.levels, (long long)st.tiles, double(st.bytes) / 1048576.0,
                overlay.skipped() ? ("; " + std::to_string(overlay.skipped()) + " features beyond the CRS's domain skipped").c_str() : "");
  return 0;
}

/// Removes a directory tree when it goes out of scope (a colour layer's working directory).
struct RemoveOnExit {
  std::string dir;
  ~RemoveOnExit() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace

int runBuild(const Args& a) {
  if (a.get("--vector")) {
    if (!a.positional.empty() || a.get("--color"))
      throw Error("--vector adds a layer to an existing store: build the store first (terracast build SRC -o STORE), "
                  "then terracast build --vector FILE -o STORE");
    if (!a.get("-o")) throw Error("--vector FILE needs -o STORE, the store to add the layer to");
    return buildVectorLayer(a, *a.get("-o"), a.integer("--color-tile-size", 512, 16, 8192, "texels"),
                            catchBuildSignals());
  }
  const bool colorOnly = a.positional.empty() && a.get("--color");
  if ((a.positional.empty() && !colorOnly) || !a.get("-o"))
    throw Error(
        "usage: terracast build SRC... -o STORE [--band N] [--z-factor F] [--tile-size N] [--force] [--color IMG "
        "[--color-name NAME] [--color-extent W,S,E,N] [--color-bands R,G,B] [--color-stretch none|auto|LO/HI]]; "
        "without SRC, --color adds a layer to an existing STORE");
  const std::string out = *a.get("-o");
  const int colorTile = a.integer("--color-tile-size", 512, 16, 8192, "texels");
  const std::atomic<bool>* cancel = catchBuildSignals();
  if (colorOnly) {
    const std::string name = layerName(a);
    const clipmap::Store store = clipmap::Store::open(out);
    const std::unique_ptr<layers::ColorSource> ci = readColorOption(a, store.georef());
    const std::string dir = clipmap::colorLayerDir(out, name);
    const clipmap::BuildStats cs = clipmap::buildColorLayer(*ci, dir, colorTile, a.has("--force"), cancel);
    if (!a.has("--quiet"))
      std::printf("%s: colour layer %lld x %lld texels, %d levels, %lld tiles, %.1f MiB\n", dir.c_str(),
                  (long long)ci->width, (long long)ci->height, cs.levels, (long long)cs.tiles,
                  double(cs.bytes) / 1048576.0);
    return 0;
  }
  const std::string src = a.positional[0];
  layers::GdalSourceOptions so;
  so.band = a.integer("--band", 0, 1, kMaxBand);
  // Feet, centimetres, millimetres, kilometres and beyond: heights stay floats far from overflow.
  if (a.has("--z-factor")) so.zFactor = a.number("--z-factor", 1.0, {1e-6, 1e6});
  so.assignCrs = a.get("--assign-crs").value_or("");
  so.targetCrs = a.get("--crs").value_or("");
  const std::string colorDirName = a.get("--color") ? layerName(a) : "";
  std::unique_ptr<layers::RasterSource> source = a.positional.size() == 1 ? openSyntheticSpec(src) : nullptr;
  // One raster, or the tiles of a folder, a list or a glob as one mosaic.
  if (!source) source = layers::openGdalMosaic(a.positional, so);
  // The colour layer is read and checked before the heights are built, so bad colour input
  // leaves nothing behind.
  std::unique_ptr<layers::ColorSource> color;
  if (a.get("--color")) color = readColorOption(a, source->georef());
  // The colour layer first, in a sibling working directory (removed whatever happens: it never
  // opens as a store, clipmap::isPartialPath), then moved into the heights' working directory
  // before that is published: the store appears with its colour layer at once, or not at all.
  RemoveOnExit colorWork;
  std::string colorTmp;
  clipmap::BuildStats colorStats;
  if (color) {
    std::string base = out;
    while (base.size() > 1 && base.back() == '/') base.pop_back();
    colorWork.dir = base + ".color-partial-" + std::to_string(::getpid());
    colorTmp = colorWork.dir + "/" + colorDirName + ".tcs";
    colorStats = clipmap::buildColorLayer(*color, colorTmp, colorTile, true, cancel);
  }
  buildHeights(*source, a, [&](const std::string& tmp) {
    if (!color) return;
    const std::string dir = clipmap::colorLayerDir(tmp, colorDirName);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);  // a layer of that name kept from the old store
    std::filesystem::create_directories(std::filesystem::path(dir).parent_path(), ec);
    std::filesystem::rename(colorTmp, dir, ec);
    if (ec)
      throw fileError(clipmap::colorLayerDir(out, colorDirName),
                      "cannot move the colour layer into place: " + ec.message());
  });
  if (color && !a.has("--quiet"))
    std::printf("%s: colour layer %lld x %lld texels, %d levels, %lld tiles, %.1f MiB\n",
                clipmap::colorLayerDir(out, colorDirName).c_str(), (long long)color->width, (long long)color->height,
                colorStats.levels, (long long)colorStats.tiles, double(colorStats.bytes) / 1048576.0);
  return 0;
}

}  // namespace tc::cli
