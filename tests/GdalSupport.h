#pragma once
// GDAL's command-line tools through their C API, for tests that make rasters from the real data
// (gdalwarp, gdal_translate). Header-only; link PkgConfig::GDAL.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <gdal.h>
#include <gdal_utils.h>

namespace tc::test {

/// gdalwarp SRC DST ARGS...; false (with a gtest failure) when GDAL fails.
inline bool gdalwarp(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  GDALAllRegister();
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* o = GDALWarpAppOptionsNew(argv.data(), nullptr);
  GDALDatasetH in = GDALOpen(src.c_str(), GA_ReadOnly);
  EXPECT_NE(in, nullptr) << src;
  int err = 0;
  GDALDatasetH out = in ? GDALWarp(dst.c_str(), nullptr, 1, &in, o, &err) : nullptr;
  GDALWarpAppOptionsFree(o);
  EXPECT_NE(out, nullptr) << dst;
  if (out) GDALClose(out);
  if (in) GDALClose(in);
  return out != nullptr;
}

/// gdal_translate SRC DST ARGS...; false (with a gtest failure) when GDAL fails.
inline bool gdalTranslate(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  GDALAllRegister();
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  GDALTranslateOptions* o = GDALTranslateOptionsNew(argv.data(), nullptr);
  GDALDatasetH in = GDALOpen(src.c_str(), GA_ReadOnly);
  EXPECT_NE(in, nullptr) << src;
  int err = 0;
  GDALDatasetH out = in ? GDALTranslate(dst.c_str(), in, o, &err) : nullptr;
  GDALTranslateOptionsFree(o);
  EXPECT_NE(out, nullptr) << dst;
  if (out) GDALClose(out);
  if (in) GDALClose(in);
  return out != nullptr;
}

/// The real ETOPO5 warped bilinearly into `crs` over the extent (native units) at W x H samples.
inline bool warpEtopo5(const std::string& dataDir, const std::string& crs, double xmin, double ymin, double xmax,
                       double ymax, int w, int h, const std::string& dst) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return std::string(b);
  };
  return gdalwarp(dataDir + "/etopo5.tif", dst,
                  {"-q", "-overwrite", "-t_srs", crs, "-te", num(xmin), num(ymin), num(xmax), num(ymax), "-ts",
                   std::to_string(w), std::to_string(h), "-r", "bilinear"});
}

}  // namespace tc::test
