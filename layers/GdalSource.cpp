#include "layers/GdalSource.h"

#include <algorithm>
#include <array>
#include <optional>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <glob.h>
#include <unistd.h>
#include <cctype>
#include <cmath>
#include <limits>
#include <mutex>
#include <sys/stat.h>
#include <vector>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include "geo/Error.h"
#include "geo/InputFile.h"
#include "geo/Proj.h"
#include "layers/ColorImage.h"

namespace tc::layers {

namespace {

void initGdalOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);  // messages are read back with CPLGetLastErrorMsg
    // Bound GDAL's block cache: the builder reads bands of rows once, caching buys nothing and
    // the default (5% of RAM) would make peak RSS depend on the machine. 32 MiB holds a band of
    // 512 rows of the usual blocks (256 or 512 square) up to ~16,000 columns of float32.
    if (!CPLGetConfigOption("GDAL_CACHEMAX", nullptr)) CPLSetConfigOption("GDAL_CACHEMAX", "32");
  });
}

std::string lastGdalMessage() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? std::string(m) : std::string("unknown GDAL error");
}

/// The argv (null-terminated) that GDAL's utility option parsers take, over `args`.
std::vector<char*> gdalArgv(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

bool isWgs84LikeEllipsoid(const OGRSpatialReference& srs) {
  OGRErr e1 = OGRERR_NONE, e2 = OGRERR_NONE;
  const double a = srs.GetSemiMajor(&e1), invf = srs.GetInvFlattening(&e2);
  // WGS84 (298.257223563) and GRS80 (298.257222101) differ by 0.1 mm in the semi-minor axis:
  // SIRGAS 2000 and ETRS89 are rendered as WGS84.
  return e1 == OGRERR_NONE && e2 == OGRERR_NONE && std::abs(a - 6378137.0) < 0.5 &&
         std::abs(invf - 298.257223563) < 1e-5;
}

/// The raster's CRS: --assign-crs's when given (tc::Error naming the option when GDAL cannot
/// read it), else the file's own (null where it has none). `holder` keeps an assigned one alive.
const OGRSpatialReference* rasterSrs(GDALDatasetH ds, const std::string& assign, OGRSpatialReference& holder) {
  if (assign.empty()) return static_cast<const OGRSpatialReference*>(GDALGetSpatialRef(ds));
  holder.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (holder.SetFromUserInput(assign.c_str()) != OGRERR_NONE)
    throw Error("--assign-crs: '" + assign + "' is not a CRS GDAL knows (give EPSG:CODE, e.g. EPSG:4326)");
  return &holder;
}

/// GDALOpen with one-line errors naming the file; never null.
GDALDatasetH openRaster(const std::string& path) {
  initGdalOnce();
  // Before GDAL opens it: a FIFO would block GDALOpen, a device would be read without end.
  checkInputPath(path, "raster");
  CPLErrorReset();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) {
    struct stat st {};
    const bool subdataset = path.find(':') != std::string::npos;
    if (!subdataset && ::stat(path.c_str(), &st) != 0) throw fileError(path, "no such file");
    if (!subdataset && S_ISDIR(st.st_mode)) throw fileError(path, "is a directory, not a raster");
    if (!subdataset && st.st_size == 0) throw fileError(path, "is empty (0 bytes)");
    throw fileError(path, "not a raster GDAL can read (" + lastGdalMessage() + ")");
  }
  return ds;
}

const char* const kSameIgnoringAxisMapping[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT", nullptr};

geo::Crs identifyCrs(const std::string& path, const OGRSpatialReference* srsIn) {
  if (!srsIn)
    throw fileError(path, "has no coordinate reference system; say which it is with --assign-crs EPSG:CODE "
                          "(EPSG:4326 for longitude/latitude in degrees)");
  OGRSpatialReference srs(*srsIn);
  geo::Crs crs;
  crs.name = srs.GetName() ? srs.GetName() : "unnamed";
  srs.AutoIdentifyEPSG();
  const char* code = srs.GetAuthorityCode(nullptr);
  const char* auth = srs.GetAuthorityName(nullptr);
  crs.epsg = (code && auth && std::string(auth) == "EPSG") ? std::atoi(code) : 0;
  const std::string label = "'" + crs.name + "'" + (crs.epsg ? " (EPSG:" + std::to_string(crs.epsg) + ")" : "");
  const std::string reproject = "; reproject it (gdalwarp -t_srs EPSG:4326, or a projected CRS in metres or feet)";
  if (srs.IsGeographic() && !srs.IsProjected()) {
    if (!isWgs84LikeEllipsoid(srs))
      throw fileError(path, "unsupported CRS " + label + ": longitude/latitude on an ellipsoid other than WGS84/GRS80" + reproject);
    if (std::abs(srs.GetAngularUnits() - 0.017453292519943295) > 1e-12)
      throw fileError(path, "unsupported CRS " + label + ": angular unit is not the degree" + reproject);
    crs.kind = geo::CrsKind::Geographic;
    return crs;
  }
  if (!srs.IsProjected())
    throw fileError(path, "unsupported CRS " + label + ": neither longitude/latitude nor projected" + reproject);
  // The horizontal part of a compound CRS (NAD83 / New York Long Island ftUS + NAVD88 height):
  // heights are converted to metres by the band's or the vertical CRS's unit (heightUnitMetres).
  OGRSpatialReference horizontal(srs);
  if (horizontal.IsCompound()) horizontal.StripVertical();
  if (isWgs84LikeEllipsoid(horizontal) && std::abs(horizontal.GetLinearUnits() - 1.0) < 1e-12) {
    int north = 0;
    const int zone = horizontal.GetUTMZone(&north);
    if (zone > 0) {
      crs.kind = geo::CrsKind::Utm;
      crs.zone = zone;
      crs.north = north != 0;
      return crs;
    }
    if (crs.epsg == 32661 || crs.epsg == 5041 || crs.epsg == 32761 || crs.epsg == 5042) {
      crs.kind = geo::CrsKind::Ups;
      crs.north = crs.epsg == 32661 || crs.epsg == 5041;
      return crs;
    }
  }
  // Any other projected CRS, through PROJ: by its EPSG code where it has one (and the file's
  // definition is EPSG's), else by its WKT2 on one line.
  std::string def;
  {
    const char* hc = horizontal.GetAuthorityCode(nullptr);
    const char* ha = horizontal.GetAuthorityName(nullptr);
    OGRSpatialReference epsgSrs;
    if (hc && ha && std::string(ha) == "EPSG" && epsgSrs.importFromEPSG(std::atoi(hc)) == OGRERR_NONE &&
        horizontal.IsSame(&epsgSrs, kSameIgnoringAxisMapping)) {
      def = "EPSG:" + std::string(hc);
      crs.epsg = std::atoi(hc);
    } else {
      char* wkt = nullptr;
      const char* wopts[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
      if (horizontal.exportToWkt(&wkt, wopts) == OGRERR_NONE && wkt) def = wkt;
      CPLFree(wkt);
    }
  }
  if (def.empty() || def.size() > 4096 || printable(def) != def || def.find('\n') != std::string::npos)
    throw fileError(path, "unsupported CRS " + label + ": its definition is not one line of at most 4096 bytes" + reproject);
  if (horizontal.GetName()) crs.name = horizontal.GetName();
  try {
    return geo::Crs::projected(def, crs.name, crs.epsg);
  } catch (const Error& e) {
    throw fileError(path, "unsupported CRS " + label + ": " + e.what() + reproject);
  }
}

/// Metres per unit of the heights: the vertical CRS's of a compound CRS (NAVD88 height (ftUS)),
/// else the band's unit type where it names one, else 1. `unit` gets the unit's name (empty for metres). A unit
/// terracast does not know is a tc::Error that says to give --z-factor.
double heightUnitMetres(const std::string& path, GDALRasterBandH band, const OGRSpatialReference* srs, std::string& unit) {
  std::string u = GDALGetRasterUnitType(band) ? GDALGetRasterUnitType(band) : "";
  std::string l;
  for (char c : u) l += char(std::tolower(static_cast<unsigned char>(c)));
  while (!l.empty() && l.back() == ' ') l.pop_back();
  struct Unit {
    const char* name;
    double metres;
  };
  static const Unit kUnits[] = {{"m", 1},        {"metre", 1},        {"meter", 1},        {"metres", 1},
                                {"meters", 1},   {"cm", 0.01},        {"centimetre", 0.01}, {"centimeter", 0.01},
                                {"mm", 0.001},   {"millimetre", 0.001}, {"millimeter", 0.001}, {"dm", 0.1},
                                {"km", 1000},    {"kilometre", 1000}, {"kilometer", 1000}, {"ft", 0.3048},
                                {"foot", 0.3048}, {"feet", 0.3048},   {"international foot", 0.3048},
                                {"us-ft", 1200.0 / 3937}, {"ftus", 1200.0 / 3937}, {"us survey foot", 1200.0 / 3937},
                                {"us survey feet", 1200.0 / 3937}, {"foot_us", 1200.0 / 3937}, {"us_survey_foot", 1200.0 / 3937},
                                {"survey foot", 1200.0 / 3937}};
  if (srs && srs->IsCompound()) {
    char* wkt = nullptr;
    const char* wopts[] = {"FORMAT=WKT2_2019", nullptr};
    std::string def;
    if (srs->exportToWkt(&wkt, wopts) == OGRERR_NONE && wkt) def = wkt;
    CPLFree(wkt);
    std::string name;
    const double m = def.empty() ? 0 : geo::proj::verticalUnitMetres(def, name);
    if (m > 0 && std::abs(m - 1) > 1e-12) {
      unit = name.empty() ? "the vertical CRS's unit" : printable(name);
      return m;
    }
  }
  if (!l.empty()) {
    for (const Unit& k : kUnits)
      if (l == k.name) {
        unit = k.metres == 1 ? "" : u;
        return k.metres;
      }
    throw fileError(path, "heights in '" + printable(u) + "', a unit terracast does not know; give --z-factor F (metres per unit)");
  }
  unit.clear();
  return 1;
}

class GdalSource final : public RasterSource {
 public:
  /// `name`: what messages call it (the path unless given); `ownedVsimem`: a /vsimem/ file of
  /// ours (a mosaic's VRT), unlinked with the source.
  GdalSource(const std::string& path, const GdalSourceOptions& opt, std::string name = "", bool ownedVsimem = false)
      : path_(name.empty() ? path : std::move(name)), opt_(opt), vsimem_(ownedVsimem ? path : "") {
    ds_ = openRaster(path);
    const int bands = GDALGetRasterCount(ds_);
    if (bands == 0) throw fileError(path, "has no raster bands");
    if (opt.band == 0 && bands > 1)
      throw fileError(path, "has " + std::to_string(bands) + " bands; choose one with --band N");
    const int bandIndex = opt.band == 0 ? 1 : opt.band;
    if (bandIndex < 1 || bandIndex > bands)
      throw fileError(path, "has no band " + std::to_string(bandIndex) + " (it has " + std::to_string(bands) + ")");
    band_ = GDALGetRasterBand(ds_, bandIndex);
    if (GDALGetRasterXSize(ds_) <= 0 || GDALGetRasterYSize(ds_) <= 0) throw fileError(path, "is empty (0 samples)");
    double gt[6];
    if (GDALGetGeoTransform(ds_, gt) != CE_None) throw fileError(path, "has no geotransform (not georeferenced)");
    if (gt[2] != 0.0 || gt[4] != 0.0)
      throw fileError(path, "has a rotated or sheared geotransform, which is not supported");
    if (gt[1] <= 0.0 || gt[5] == 0.0) throw fileError(path, "has a degenerate pixel size");
    OGRSpatialReference assigned;
    const OGRSpatialReference* srs = rasterSrs(ds_, opt.assignCrs, assigned);
    heightToMetres_ = opt.zFactor ? *opt.zFactor : heightUnitMetres(path_, band_, srs, heightUnit_);
    scale_ = GDALGetRasterScale(band_, nullptr);
    offset_ = GDALGetRasterOffset(band_, nullptr);
    if (!std::isfinite(scale_) || scale_ == 0) scale_ = 1;
    if (!std::isfinite(offset_)) offset_ = 0;
    // A 3D CRS (WGS 84 with ellipsoidal height, EPSG:4979): heights above the ellipsoid. A
    // compound CRS's vertical part is a gravity-related height (the geoid), as is a 2D CRS's.
    if (srs && !srs->IsCompound() && srs->GetAxesCount() == 3) datum_ = geo::HeightDatum::Ellipsoid;
    if (!opt.targetCrs.empty()) {
      warpToCrs(path, srs, opt, bandIndex);
      if (GDALGetGeoTransform(ds_, gt) != CE_None) throw fileError(path, "the warped grid has no geotransform");
      srs = static_cast<const OGRSpatialReference*>(GDALGetSpatialRef(ds_));
    }
    const int64_t w = GDALGetRasterXSize(ds_), h = GDALGetRasterYSize(ds_);
    const geo::Crs crs = identifyCrs(path_, srs);
    flipped_ = gt[5] > 0;  // south-up rows (e.g. some NetCDF): served north row first
    geo::GeoTransform t{gt[0], gt[1], gt[3], gt[5]};
    if (flipped_) t = {gt[0], gt[1], gt[3] + gt[5] * double(h), -gt[5]};
    int has = 0;
    const double nd = GDALGetRasterNoDataValue(band_, &has);
    hasNodata_ = has != 0;
    nodata_ = float(nd);
    nodataIsNan_ = hasNodata_ && std::isnan(nd);
    try {
      georef_ = geo::Georef(crs, t, w, h);
    } catch (const std::exception& e) {
      throw fileError(path, e.what());
    }
  }
  ~GdalSource() override {
    if (ds_) GDALClose(ds_);
    if (src_) GDALClose(src_);
    if (orig_) GDALClose(orig_);
    if (!vsimem_.empty()) VSIUnlink(vsimem_.c_str());
  }

  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return path_; }

  void readRows(int64_t row0, int64_t count, float* dst) override {
    const int64_t w = width(), h = height();
    const int64_t srcRow = flipped_ ? h - row0 - count : row0;
    CPLErrorReset();
    if (GDALRasterIO(band_, GF_Read, 0, int(srcRow), int(w), int(count), dst, int(w), int(count), GDT_Float32, 0, 0) !=
        CE_None)
      throw fileError(path_, "read failed at rows " + std::to_string(row0) + ".." + std::to_string(row0 + count - 1) +
                                 ": " + lastGdalMessage());
    if (flipped_) {
      std::vector<float> tmp(static_cast<size_t>(w));
      for (int64_t a = 0, b = count - 1; a < b; ++a, --b) {
        std::copy_n(dst + a * w, w, tmp.data());
        std::copy_n(dst + b * w, w, dst + a * w);
        std::copy_n(tmp.data(), w, dst + b * w);
      }
    }
    const size_t n = size_t(w * count);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (size_t i = 0; i < n; ++i) {
      float v = dst[i];
      if (!std::isfinite(v) || (hasNodata_ && !nodataIsNan_ && v == nodata_))
        dst[i] = nan;
      else
        dst[i] = float((double(v) * scale_ + offset_) * heightToMetres_);
    }
  }

  geo::HeightDatum heightDatum() const override { return datum_; }

  std::string heightNote() const override {
    if (heightToMetres_ == 1 && scale_ == 1 && offset_ == 0) return {};
    char b[160];
    std::string s;
    if (scale_ != 1 || offset_ != 0) {
      std::snprintf(b, sizeof b, "the band's scale %.9g and offset %.9g applied", scale_, offset_);
      s = b;
    }
    if (heightToMetres_ != 1) {
      if (opt_.zFactor)
        std::snprintf(b, sizeof b, "heights x %.9g (--z-factor)", heightToMetres_);
      else
        std::snprintf(b, sizeof b, "heights in %s, x %.9g to metres", heightUnit_.c_str(), heightToMetres_);
      s += (s.empty() ? "" : "; ") + std::string(b);
    }
    return s;
  }

 private:
  std::string path_;
  GdalSourceOptions opt_;
  std::string vsimem_;
  GDALDatasetH ds_ = nullptr;
  GDALRasterBandH band_ = nullptr;
  geo::Georef georef_;
  bool flipped_ = false, hasNodata_ = false, nodataIsNan_ = false;
  geo::HeightDatum datum_ = geo::HeightDatum::Geoid;
  float nodata_ = 0;
  double heightToMetres_ = 1, scale_ = 1, offset_ = 0;
  std::string heightUnit_;
  GDALDatasetH src_ = nullptr;   ///< with --crs: the chosen band's VRT, which the warped VRT (ds_) reads
  GDALDatasetH orig_ = nullptr;  ///< with --crs: the raster itself, which src_ reads

  /// --crs: ds_ becomes a warped VRT of the chosen band in the target CRS (bilinear, Float32,
  /// NaN where no source lies); the source stays open under it. Its scale and offset were read
  /// above from the source band and are applied after the warp (which keeps raw values).
  void warpToCrs(const std::string& path, const OGRSpatialReference* srs, const GdalSourceOptions& opt, int bandIndex) {
    if (!srs)
      throw fileError(path, "has no coordinate reference system to reproject from; say which it is with --assign-crs EPSG:CODE");
    OGRSpatialReference target;
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (target.SetFromUserInput(opt.targetCrs.c_str()) != OGRERR_NONE)
      throw Error("--crs: '" + printable(opt.targetCrs) + "' is not a CRS GDAL knows (give EPSG:CODE, e.g. EPSG:3857)");
    char* srcWkt = nullptr;
    char* dstWkt = nullptr;
    srs->exportToWkt(&srcWkt);
    target.exportToWkt(&dstWkt);
    std::vector<std::string> args = {"-of", "VRT", "-s_srs", srcWkt ? srcWkt : "", "-t_srs", dstWkt ? dstWkt : "",
                                     "-r",  "bilinear", "-ot", "Float32", "-dstnodata", "nan", "-wo", "INIT_DEST=NO_DATA",
                                     // exact transforms (PROJ for every sample), not the warper's
                                     // interpolation of them within an eighth of a pixel
                                     "-et", "0"};
    CPLFree(srcWkt);
    CPLFree(dstWkt);
    // The chosen band only: a VRT of it, then the warp of that.
    int hasNd = 0;
    const double nd = GDALGetRasterNoDataValue(band_, &hasNd);
    if (hasNd) {
      char b[48];
      std::snprintf(b, sizeof b, "%.17g", nd);
      args.insert(args.end(), {"-srcnodata", b});
    }
    std::vector<char*> argv = gdalArgv(args);
    const std::string bandArg = std::to_string(bandIndex);
    std::vector<std::string> targs = {"-of", "VRT", "-b", bandArg};
    GDALTranslateOptions* to = GDALTranslateOptionsNew(gdalArgv(targs).data(), nullptr);
    int usage = 0;
    CPLErrorReset();
    GDALDatasetH one = GDALTranslate("", ds_, to, &usage);
    GDALTranslateOptionsFree(to);
    if (!one) throw fileError(path, "cannot take band " + bandArg + " for --crs (" + lastGdalMessage() + ")");
    GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(argv.data(), nullptr);
    CPLErrorReset();
    GDALDatasetH warped = GDALWarp("", nullptr, 1, &one, wo, &usage);
    GDALWarpAppOptionsFree(wo);
    if (!warped) {
      GDALClose(one);
      throw fileError(path, "cannot be reprojected to " + printable(opt.targetCrs) + " (" + lastGdalMessage() + ")");
    }
    orig_ = ds_;  // the band's VRT reads it: kept open under it
    src_ = one;
    ds_ = warped;
    band_ = GDALGetRasterBand(ds_, 1);
  }
};

}  // namespace

std::unique_ptr<RasterSource> openGdalSource(const std::string& path, const GdalSourceOptions& options) {
  return std::make_unique<GdalSource>(path, options);
}

std::vector<std::string> expandRasterInputs(const std::vector<std::string>& inputs) {
  initGdalOnce();
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const fs::file_status st = fs::status(in, ec);
    if (!ec && fs::is_directory(st)) {
      // A folder of tiles: every regular file in it that GDAL recognises as a raster (an
      // .aux.xml, a README, a checksum file are skipped), by name.
      std::vector<std::string> found;
      for (const fs::directory_entry& e : fs::directory_iterator(in, ec)) {
        std::error_code fe;
        if (!e.is_regular_file(fe)) continue;
        const std::string p = e.path().string();
        if (p.size() > 8 && p.compare(p.size() - 8, 8, ".aux.xml") == 0) continue;
        CPLErrorReset();
        if (GDALIdentifyDriver(p.c_str(), nullptr)) found.push_back(p);
      }
      if (ec) throw fileError(in, "cannot list the folder: " + ec.message());
      if (found.empty()) throw fileError(in, "is a folder with no raster in it (give the tiles' folder or the files)");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
      continue;
    }
    if (in.find_first_of("*?[") != std::string::npos && ec) {
      // A glob the shell did not expand (quoted): its matches, by name.
      glob_t g{};
      const int rc = ::glob(in.c_str(), 0, nullptr, &g);
      std::vector<std::string> found;
      if (rc == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i) found.emplace_back(g.gl_pathv[i]);
      globfree(&g);
      if (found.empty()) throw fileError(in, "matches no file");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
      continue;
    }
    out.push_back(in);
  }
  for (size_t i = 0; i < out.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      std::error_code ec;
      if (out[i] == out[j] || fs::equivalent(out[i], out[j], ec)) throw fileError(out[i], "is given twice");
    }
  return out;
}

std::unique_ptr<RasterSource> openGdalMosaic(const std::vector<std::string>& inputs, const GdalSourceOptions& options) {
  const std::vector<std::string> files = expandRasterInputs(inputs);
  if (files.size() == 1) return openGdalSource(files[0], options);
  // Every tile on one grid: one CRS, one pixel size, origins a whole number of pixels apart, one
  // band layout. Checked here, with the file named, before GDAL's VRT would resample or guess.
  struct Tile {
    double gt[6];
    geo::Crs crs;
    int bands = 0;
    GDALDataType type = GDT_Unknown;
    bool hasNodata = false;
    double nodata = 0;
  };
  std::vector<Tile> tiles(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    GDALDatasetH ds = openRaster(files[i]);
    Tile& t = tiles[i];
    t.bands = GDALGetRasterCount(ds);
    const bool georef = GDALGetGeoTransform(ds, t.gt) == CE_None;
    try {
      if (!georef) throw fileError(files[i], "has no geotransform (not georeferenced): a mosaic's tiles must be");
      if (t.bands == 0) throw fileError(files[i], "has no raster bands");
      OGRSpatialReference assigned;
      t.crs = identifyCrs(files[i], rasterSrs(ds, options.assignCrs, assigned));
      GDALRasterBandH b = GDALGetRasterBand(ds, options.band == 0 ? 1 : std::min(options.band, t.bands));
      t.type = GDALGetRasterDataType(b);
      int has = 0;
      t.nodata = GDALGetRasterNoDataValue(b, &has);
      t.hasNodata = has != 0;
    } catch (...) {
      GDALClose(ds);
      throw;
    }
    GDALClose(ds);
    const Tile& f = tiles[0];
    const std::string first = " (" + files[0] + ")";
    if (t.bands != f.bands)
      throw fileError(files[i], "has " + std::to_string(t.bands) + " bands, the first tile " + std::to_string(f.bands) + first);
    if (!t.crs.sameAs(f.crs))
      throw fileError(files[i], "is in " + t.crs.describe() + ", the first tile in " + f.crs.describe() + first +
                                    "; reproject the tiles to one CRS (gdalwarp -t_srs)");
    if (t.gt[2] != 0.0 || t.gt[4] != 0.0) throw fileError(files[i], "has a rotated or sheared geotransform, which is not supported");
    const double rx = std::abs(t.gt[1] / f.gt[1] - 1), ry = std::abs(t.gt[5] / f.gt[5] - 1);
    if (rx > 1e-9 || ry > 1e-9) {
      char b[160];
      std::snprintf(b, sizeof b, "has pixels of %.9g x %.9g, the first tile %.9g x %.9g", t.gt[1], -t.gt[5], f.gt[1], -f.gt[5]);
      throw fileError(files[i], std::string(b) + first + "; give tiles of one resolution (or resample them: gdalwarp -tr)");
    }
    const double ox = (t.gt[0] - f.gt[0]) / f.gt[1], oy = (t.gt[3] - f.gt[3]) / f.gt[5];
    if (std::abs(ox - std::round(ox)) > 1e-6 || std::abs(oy - std::round(oy)) > 1e-6)
      throw fileError(files[i], "is not on the first tile's grid (its origin is " + std::to_string(ox) + ", " +
                                    std::to_string(oy) + " pixels from it" + first + "); give tiles of one grid");
    if (t.type != f.type) throw fileError(files[i], std::string("holds ") + GDALGetDataTypeName(t.type) + ", the first tile " +
                                                        GDALGetDataTypeName(f.type) + first);
  }
  // Between the tiles nothing is measured: where no tile lies the VRT gives nodata (the tiles'
  // own, or one outside every value the type holds: NaN for floats, the type's minimum else).
  std::vector<std::string> args = {"-r", "nearest"};
  if (options.band != 0) args.insert(args.end(), {"-b", std::to_string(options.band)});
  if (!tiles[0].hasNodata) {
    const GDALDataType ty = tiles[0].type;
    const std::string v = ty == GDT_Float32 || ty == GDT_Float64 ? "nan"
                          : ty == GDT_Int16                      ? "-32768"
                          : ty == GDT_Int32                      ? "-2147483648"
                          : ty == GDT_UInt16                     ? "65535"
                                                                 : "0";
    args.insert(args.end(), {"-vrtnodata", v});
  }
  GDALBuildVRTOptions* vo = GDALBuildVRTOptionsNew(gdalArgv(args).data(), nullptr);
  std::vector<const char*> names;
  for (const std::string& f : files) names.push_back(f.c_str());
  static std::atomic<int> serial{0};
  const std::string vrt = "/vsimem/terracast-mosaic-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".vrt";
  int usage = 0;
  CPLErrorReset();
  GDALDatasetH ds = GDALBuildVRT(vrt.c_str(), int(names.size()), nullptr, names.data(), vo, &usage);
  GDALBuildVRTOptionsFree(vo);
  if (!ds) throw fileError(files[0], "cannot make a mosaic of the " + std::to_string(files.size()) + " tiles: " + lastGdalMessage());
  GDALClose(ds);  // written to /vsimem
  GdalSourceOptions o = options;
  o.band = options.band == 0 ? 0 : 1;  // the VRT holds the chosen band only
  std::string name = inputs.size() == 1 ? inputs[0] : files[0];
  name += " (a mosaic of " + std::to_string(files.size()) + " rasters)";
  return std::make_unique<GdalSource>(vrt, o, name, true);
}

namespace {

/// gdalwarp -of VRT -t_srs TARGET -r bilinear -dstalpha: the raster in the heights' CRS, warped
/// as its rows are read (never whole in memory).
GDALDatasetH warpTo(const std::string& path, GDALDatasetH src, const geo::Crs& target,
                    const std::optional<std::array<double, 4>>& extent) {
  std::vector<std::string> args = {"-of", "VRT", "-t_srs", target.gdalDefinition(), "-r", "bilinear", "-dstalpha"};
  if (extent) {
    // The warper's own output extent (all of the source in the target CRS, at its resolution)
    // cut to the heights' extent and a margin of 2 %: a world image warped into a UTM store
    // keeps that store's part. Where they do not meet nothing is cut (the caller says so).
    const std::string dst = "DST_SRS=" + target.gdalDefinition();
    char* topts[] = {const_cast<char*>(dst.c_str()), nullptr};
    void* tr = GDALCreateGenImgProjTransformer2(src, nullptr, topts);
    double gt[6];
    int px = 0, ln = 0;
    double ext[4] = {0, 0, 0, 0};
    const bool ok = tr && GDALSuggestedWarpOutput2(src, GDALGenImgProjTransform, tr, gt, &px, &ln, ext, 0) == CE_None;
    if (tr) GDALDestroyGenImgProjTransformer(tr);
    const auto [w, so, e, n] = *extent;
    const double mx = 0.02 * (e - w), my = 0.02 * (n - so);
    const double te[4] = {std::max(ext[0], w - mx), std::max(ext[1], so - my), std::min(ext[2], e + mx), std::min(ext[3], n + my)};
    if (ok && te[2] > te[0] && te[3] > te[1]) {
      for (double v : te) {
        char b[40];
        std::snprintf(b, sizeof b, "%.12g", v);
        args.emplace_back(b);
      }
      args.insert(args.end() - 4, "-te");
      // The warper's own resolution (its suggestion for all of the source), kept for the cut.
      char rx[40], ry[40];
      std::snprintf(rx, sizeof rx, "%.12g", gt[1]);
      std::snprintf(ry, sizeof ry, "%.12g", std::abs(gt[5]));
      args.insert(args.end(), {"-tr", rx, ry});
    }
  }
  GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(gdalArgv(args).data(), nullptr);
  int usageError = 0;
  CPLErrorReset();
  GDALDatasetH in[1] = {src};
  GDALDatasetH out = GDALWarp("", nullptr, 1, in, wo, &usageError);
  GDALWarpAppOptionsFree(wo);
  if (!out) throw fileError(path, "cannot be reprojected to " + target.describe() + " (" + lastGdalMessage() + ")");
  return out;
}


/// A GDAL raster as a colour source: each band mapped to 0..255 by its stretch, alpha from
/// nodata and (reprojected) the warper's coverage band.
class GdalColorSource final : public ColorSource {
 public:
  GdalColorSource(const std::string& path, const ColorReadOptions& opt) : path_(path) {
    ds_ = openRaster(path);
    if (opt.targetCrs && !opt.extent && GDALGetSpatialRef(ds_)) {
      const geo::Crs own = identifyCrs(path, static_cast<const OGRSpatialReference*>(GDALGetSpatialRef(ds_)));
      if (!own.sameAs(*opt.targetCrs)) {
        const int bands = GDALGetRasterCount(ds_);
        orig_ = ds_;
        ds_ = nullptr;
        ds_ = warpTo(path, orig_, *opt.targetCrs, opt.targetExtent);
        alphaBand_ = bands + 1;
      }
    }
    const int bandCount = GDALGetRasterCount(ds_) - (alphaBand_ ? 1 : 0);
    if (bandCount == 0) throw fileError(path, "has no raster bands");
    bands_ = opt.bands;
    if (bands_.empty()) bands_ = bandCount >= 3 ? std::vector<int>{1, 2, 3} : std::vector<int>{1};
    if (bands_.size() != 1 && bands_.size() != 3) throw fileError(path, "--color-bands takes one band or three (R,G,B)");
    for (int b : bands_)
      if (b < 1 || b > bandCount)
        throw fileError(path, "has no band " + std::to_string(b) + " (it has " + std::to_string(bandCount) + ")");
    source = path;
    width = GDALGetRasterXSize(ds_);
    height = GDALGetRasterYSize(ds_);
    if (width <= 0 || height <= 0) throw fileError(path, "is empty (0 samples)");
    if (opt.extent) {
      const auto [w, s, e, n] = *opt.extent;
      if (!(e > w && n > s)) throw fileError(path, "--color-extent needs WEST < EAST and SOUTH < NORTH");
      crs = opt.extentCrs;
      transform = {w, (e - w) / double(width), n, -(n - s) / double(height)};
    } else {
      double gt[6];
      if (GDALGetGeoTransform(ds_, gt) != CE_None || !GDALGetSpatialRef(ds_))
        throw fileError(path, "is not georeferenced; place it with --color-extent WEST,SOUTH,EAST,NORTH");
      if (gt[2] != 0.0 || gt[4] != 0.0)
        throw fileError(path, "has a rotated or sheared geotransform, which is not supported");
      crs = identifyCrs(path, static_cast<const OGRSpatialReference*>(GDALGetSpatialRef(ds_)));
      flipped_ = gt[5] > 0;
      transform = flipped_ ? geo::GeoTransform{gt[0], gt[1], gt[3] + gt[5] * double(height), -gt[5]}
                           : geo::GeoTransform{gt[0], gt[1], gt[3], gt[5]};
    }
    try {  // an impossible extent (latitude 95, 400 degrees of longitude) is refused here, not at open
      (void)geo::Georef(crs, transform, width, height);
    } catch (const std::exception& e) {
      throw fileError(opt.extent ? std::string("--color-extent") : path, e.what());
    }
    for (size_t c = 0; c < 3; ++c) {
      Map& m = maps_[c];
      m.band = GDALGetRasterBand(ds_, bands_[bands_.size() == 1 ? 0 : c]);
      int has = 0;
      m.nd = GDALGetRasterNoDataValue(m.band, &has);
      m.hasNd = has != 0;
      m.lo = opt.lo;
      m.hi = opt.hi;
      if (opt.stretch == ColorReadOptions::Stretch::None) {
        m.lo = 0;
        m.hi = 255;
      } else if (opt.stretch == ColorReadOptions::Stretch::Auto) {
        if (c > 0 && bands_.size() == 1) {
          m = maps_[0];
        } else {
          autoStretch(m, bands_[bands_.size() == 1 ? 0 : c]);
        }
      }
    }
  }
  ~GdalColorSource() override {
    if (ds_) GDALClose(ds_);
    if (orig_) GDALClose(orig_);
  }

  void readRows(int64_t row0, int64_t count, uint8_t* dst) override {
    const int64_t w = width;
    const size_t n = size_t(w) * size_t(count);
    const int64_t src0 = flipped_ ? height - row0 - count : row0;
    std::fill(dst, dst + 4 * n, uint8_t(255));
    buf_.resize(n);
    auto index = [&](size_t i) {  // source sample i of the band -> destination texel
      return flipped_ ? (size_t(count) - 1 - i / size_t(w)) * size_t(w) + i % size_t(w) : i;
    };
    for (size_t c = 0; c < 3; ++c) {
      const Map& m = maps_[c];
      read(m.band, src0, count);
      for (size_t i = 0; i < n; ++i) {
        const size_t d = index(i);
        if (!m.valid(buf_[i])) {
          dst[4 * d + 3] = 0;
          dst[4 * d + c] = 0;
          continue;
        }
        const double t = std::clamp((double(buf_[i]) - m.lo) / (m.hi - m.lo), 0.0, 1.0);
        dst[4 * d + c] = uint8_t(std::lround(t * 255.0));
      }
    }
    if (alphaBand_) {  // the warper's coverage
      read(GDALGetRasterBand(ds_, alphaBand_), src0, count);
      for (size_t i = 0; i < n; ++i) {
        const size_t d = index(i);
        dst[4 * d + 3] = std::min(dst[4 * d + 3], uint8_t(std::clamp(buf_[i], 0.f, 255.f)));
      }
    }
    for (size_t i = 0; i < n; ++i)  // a texel is covered only where all three bands are
      if (dst[4 * i + 3] == 0) dst[4 * i] = dst[4 * i + 1] = dst[4 * i + 2] = 0;
  }

 private:
  struct Map {
    GDALRasterBandH band = nullptr;
    double lo = 0, hi = 255, nd = 0;
    bool hasNd = false;
    bool valid(float x) const {
      return std::isfinite(x) && !(hasNd && (x == float(nd) || (std::isnan(nd) && std::isnan(x))));
    }
  };

  void read(GDALRasterBandH band, int64_t row0, int64_t count) {
    CPLErrorReset();
    if (GDALRasterIO(band, GF_Read, 0, int(row0), int(width), int(count), buf_.data(), int(width), int(count),
                     GDT_Float32, 0, 0) != CE_None)
      throw fileError(path_, "read failed at rows " + std::to_string(row0) + ".." + std::to_string(row0 + count - 1) +
                                 " (" + lastGdalMessage() + ")");
  }

  /// --color-stretch auto: the band's 2nd and 98th percentiles (QGIS's cumulative cut). Exact
  /// (every sample, in bands of rows) up to 2^26 samples; beyond, from GDAL's histogram of 65536
  /// buckets between the band's exact minimum and maximum, interpolated within the bucket.
  void autoStretch(Map& m, int bandIndex) {
    const std::string what = "band " + std::to_string(bandIndex);
    if (uint64_t(width) * uint64_t(height) <= (uint64_t(1) << 26)) {
      std::vector<float> s;
      const int64_t rows = std::max<int64_t>(1, (int64_t(1) << 22) / width);
      std::vector<float> keep;
      keep.swap(buf_);
      for (int64_t r = 0; r < height; r += rows) {
        const int64_t k = std::min(rows, height - r);
        buf_.resize(size_t(width) * size_t(k));
        read(m.band, r, k);
        for (float x : buf_)
          if (m.valid(x)) s.push_back(x);
      }
      if (s.empty()) throw fileError(path_, what + " has no valid samples");
      const size_t i2 = size_t(0.02 * double(s.size() - 1)), i98 = size_t(0.98 * double(s.size() - 1));
      std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(i2), s.end());
      m.lo = s[i2];
      std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(i98), s.end());
      m.hi = s[i98];
    } else {
      double mm[2] = {0, 0};
      CPLErrorReset();
      if (GDALComputeRasterMinMax(m.band, FALSE, mm) != CE_None || !(std::isfinite(mm[0]) && std::isfinite(mm[1])))
        throw fileError(path_, what + " has no valid samples (" + lastGdalMessage() + ")");
      constexpr int kBuckets = 65536;
      std::vector<GUIntBig> hist(kBuckets);
      const double lo = mm[0], hi = mm[1] > mm[0] ? mm[1] : mm[0] + 1;
      if (GDALGetRasterHistogramEx(m.band, lo, hi, kBuckets, hist.data(), TRUE, FALSE, nullptr, nullptr) != CE_None)
        throw fileError(path_, what + ": no histogram (" + lastGdalMessage() + ")");
      uint64_t total = 0;
      for (GUIntBig h : hist) total += h;
      if (total == 0) throw fileError(path_, what + " has no valid samples");
      auto at = [&](double q) {
        const double want = q * double(total - 1);
        uint64_t sum = 0;
        for (int i = 0; i < kBuckets; ++i) {
          if (double(sum + hist[size_t(i)]) > want)
            return lo + (hi - lo) * (double(i) + (want - double(sum)) / double(hist[size_t(i)])) / kBuckets;
          sum += hist[size_t(i)];
        }
        return hi;
      };
      m.lo = at(0.02);
      m.hi = at(0.98);
    }
    if (!(m.hi > m.lo)) m.hi = m.lo + 1;
  }

  std::string path_;
  GDALDatasetH ds_ = nullptr, orig_ = nullptr;
  int alphaBand_ = 0;  ///< a band of coverage made by the warper (0 = none)
  bool flipped_ = false;
  std::vector<int> bands_;
  std::array<Map, 3> maps_{};
  std::vector<float> buf_;
};

}  // namespace

std::unique_ptr<ColorSource> openColorRaster(const std::string& path, const ColorReadOptions& opt) {
  return std::make_unique<GdalColorSource>(path, opt);
}

ColorImage readColorRaster(const std::string& path, const ColorReadOptions& opt) {
  const std::unique_ptr<ColorSource> src = openColorRaster(path, opt);
  if (uint64_t(src->width) * uint64_t(src->height) * 4 > (uint64_t(2) << 30))
    throw fileError(path, "is larger than 2 GiB as RGBA8 (openColorRaster streams it)");
  ColorImage img;
  img.source = src->source;
  img.width = src->width;
  img.height = src->height;
  img.crs = src->crs;
  img.transform = src->transform;
  img.rgba.resize(size_t(img.width) * size_t(img.height) * 4);
  src->readRows(0, img.height, img.rgba.data());
  return img;
}

}  // namespace tc::layers
