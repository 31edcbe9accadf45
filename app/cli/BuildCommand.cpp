// terracast build SRC -o STORE: a source raster -> max-pyramid tile store, out of core.
#include <unistd.h>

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
#include "geo/Error.h"
#include "layers/ColorImage.h"
#include "layers/Colormap.h"
#include "layers/GdalSource.h"

namespace tc::cli {

namespace {

/// The most bands a raster may have (GDAL has no limit; a band number past this is a typo).
constexpr int kMaxBand = 65535;

bool sameCrs(const geo::Crs& a, const geo::Crs& b) {
  return a.kind == b.kind && (a.kind == geo::CrsKind::Geographic || (a.zone == b.zone && a.north == b.north));
}

/// --color IMG and its options -> the colour image, read and checked before anything is built.
layers::ColorImage readColorOption(const Args& a, const geo::Crs& heightCrs) {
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
    if (!(v[0] < v[2] && v[1] < v[3]))
      throw Error("--color-extent: '" + *e + "' needs WEST < EAST and SOUTH < NORTH");
    co.extent = v;
    co.extentCrs = heightCrs;
  }
  co.targetCrs = heightCrs;
  layers::ColorImage ci = layers::readColorRaster(img, co);
  if (!sameCrs(ci.crs, heightCrs))
    throw fileError(img, "is in " + ci.crs.describe() + ", the heights in " + heightCrs.describe() +
                             "; place it with --color-extent in the heights' CRS");
  return ci;
}

std::string colorName(const Args& a) {
  std::string name = a.get("--color-name").value_or(std::filesystem::path(*a.get("--color")).stem().string());
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw Error("--color-name: '" + name + "' may use letters, digits, '-' and '_' only");
  return name;
}

}  // namespace

int runBuild(const Args& a) {
  const bool colorOnly = a.positional.empty() && a.get("--color");
  if ((a.positional.size() != 1 && !colorOnly) || !a.get("-o"))
    throw Error(
        "usage: terracast build SRC -o STORE [--band N] [--z-factor F] [--tile-size N] [--force] [--color IMG "
        "[--color-name NAME] [--color-extent W,S,E,N] [--color-bands R,G,B] [--color-stretch none|auto|LO/HI]]; "
        "without SRC, --color adds a layer to an existing STORE");
  const std::string out = *a.get("-o");
  const int colorTile = a.integer("--color-tile-size", 512, 16, 8192, "texels");
  if (colorOnly) {
    const clipmap::Store store = clipmap::Store::open(out);
    const layers::ColorImage ci = readColorOption(a, store.manifest().crs);
    const std::string dir = clipmap::colorLayerDir(out, colorName(a));
    const clipmap::BuildStats cs = clipmap::buildColorLayer(ci, dir, colorTile, a.has("--force"));
    if (!a.has("--quiet"))
      std::printf("%s: colour layer %lld x %lld texels, %d levels, %lld tiles, %.1f MiB\n", dir.c_str(),
                  (long long)ci.width, (long long)ci.height, cs.levels, (long long)cs.tiles,
                  double(cs.bytes) / 1048576.0);
    return 0;
  }
  const std::string src = a.positional[0];
  layers::GdalSourceOptions so;
  so.band = a.integer("--band", 0, 1, kMaxBand);
  // Feet, centimetres, millimetres, kilometres and beyond: heights stay floats far from overflow.
  so.zFactor = a.number("--z-factor", 1.0, {1e-6, 1e6});
  std::unique_ptr<layers::RasterSource> source = openSyntheticSpec(src);
  if (!source) source = layers::openGdalSource(src, so);
  // The colour layer is read and checked before the heights are built, so bad colour input
  // leaves nothing behind.
  std::optional<layers::ColorImage> color;
  std::string colorDirName;
  if (a.get("--color")) {
    color = readColorOption(a, source->georef().crs());
    colorDirName = colorName(a);
  }
  // The colour layer first, in a sibling directory: if it fails, the destination is untouched.
  std::string colorTmp;
  clipmap::BuildStats colorStats;
  if (color) {
    std::string base = out;
    while (base.size() > 1 && base.back() == '/') base.pop_back();
    colorTmp = base + ".color-partial-" + std::to_string(::getpid()) + "/" + colorDirName + ".tcs";
    colorStats = clipmap::buildColorLayer(*color, colorTmp, colorTile, true);
  }
  try {
    buildHeights(*source, a);
  } catch (...) {
    if (color) {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::path(colorTmp).parent_path(), ec);
    }
    throw;
  }
  if (color) {
    // Built beside the heights' destination first, moved in once the heights are in place.
    const std::string dir = clipmap::colorLayerDir(out, colorDirName);
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(dir).parent_path(), ec);
    std::filesystem::rename(colorTmp, dir, ec);
    std::filesystem::remove_all(std::filesystem::path(colorTmp).parent_path());
    if (ec) throw fileError(dir, "cannot move the colour layer into place: " + ec.message());
    if (!a.has("--quiet"))
      std::printf("%s: colour layer %lld x %lld texels, %d levels, %lld tiles, %.1f MiB\n", dir.c_str(),
                  (long long)color->width, (long long)color->height, colorStats.levels, (long long)colorStats.tiles,
                  double(colorStats.bytes) / 1048576.0);
  }
  return 0;
}

}  // namespace tc::cli
