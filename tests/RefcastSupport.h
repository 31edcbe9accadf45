#pragma once
// Shared by the CPU reference tests (test_cpu_reference, test_cpu_lod): small stores built in
// temporary directories from in-memory grids, hand-placed cameras and cast options.

#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/reference/CpuRayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "layers/RasterSource.h"
#include "tests/TestSupport.h"

namespace tc::test {

using tc::geo::Camera;
using tc::reference::CastHit;
using tc::reference::CastOptions;
using tc::reference::castPixel;
using tc::reference::HeightPyramid;
using tc::reference::lodOptimal;
using tc::reference::LodRule;

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr int kNoCap = 1 << 30;

/// A built store in its own temporary directory (removed afterwards) and its pyramid. The
/// Store lives on the heap because the pyramid keeps a pointer to its manifest.
struct TestStore {
  std::string dir, path;
  std::unique_ptr<tc::clipmap::Store> store;
  std::unique_ptr<HeightPyramid> pyramid;
  int64_t width = 0, height = 0;
  std::vector<float> data;

  const tc::clipmap::Manifest& manifest() const { return store->manifest(); }
  float sample(int64_t c, int64_t r) const { return data[size_t(r * width + c)]; }
  ~TestStore() {
    pyramid.reset();
    store.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

inline std::string makeTempDir() {
  std::string tmpl = testing::TempDir();
  if (tmpl.empty() || tmpl.back() != '/') tmpl += '/';
  tmpl += "tc_refcast_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = ::mkdtemp(buf.data());
  if (!d) throw std::runtime_error("mkdtemp failed for " + tmpl);
  return d;
}

inline std::unique_ptr<TestStore> makeStore(int64_t w, int64_t h, std::vector<float> data, int tileSize,
                                            double pixelM = 1, bool loadPyramid = true) {
  auto ts = std::make_unique<TestStore>();
  ts->dir = makeTempDir();
  ts->path = ts->dir + "/store";
  ts->width = w;
  ts->height = h;
  ts->data = data;
  MemorySource src(w, h, std::move(data), pixelM);
  tc::clipmap::BuildOptions bo;
  bo.tileSize = tileSize;
  tc::clipmap::buildStore(src, ts->path, bo);
  ts->store = std::make_unique<tc::clipmap::Store>(tc::clipmap::Store::open(ts->path));
  if (loadPyramid) ts->pyramid = std::make_unique<HeightPyramid>(*ts->store);
  return ts;
}

inline std::vector<float> filled(int64_t w, int64_t h, const std::function<float(int64_t, int64_t)>& f) {
  std::vector<float> v(size_t(w * h));
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) v[size_t(r * w + c)] = f(c, r);
  return v;
}

/// Camera at posGrid looking along forwardLocal (local frame: x east, y north, z up).
inline Camera lookCam(glm::dvec3 posGrid, glm::dvec3 forwardLocal, int w, int h, double fovYDeg = 45, double rx = 1,
                      double ry = 1) {
  Camera c;
  c.posGrid = posGrid;
  c.forward = glm::normalize(forwardLocal);
  glm::dvec3 right = glm::cross(c.forward, glm::dvec3(0, 0, 1));
  right = glm::length(right) < 1e-12 ? glm::dvec3(1, 0, 0) : glm::normalize(right);
  c.right = right;
  c.up = glm::cross(right, c.forward);
  c.fovYDeg = fovYDeg;
  c.width = w;
  c.height = h;
  c.metresPerColumn = rx;
  c.metresPerRow = ry;
  return c;
}

/// Camera at posGrid looking at a grid-space target.
inline Camera lookAt(glm::dvec3 posGrid, glm::dvec3 targetGrid, int w, int h, double fovYDeg = 45) {
  const glm::dvec3 g = targetGrid - posGrid;
  return lookCam(posGrid, {g.x, -g.y, g.z}, w, h, fovYDeg);
}

inline CastOptions opts(LodRule rule, int cap = 0, double heightScale = 1, double bias = 0) {
  CastOptions o;
  o.lod = rule;
  o.stepCap = cap;
  o.heightScale = heightScale;
  o.lodBias = bias;
  return o;
}

/// Smooth hills with a little texture, 256 x 256 samples of 1 m in 16-texel tiles: 5 levels.
inline std::unique_ptr<TestStore> hillsStore() {
  return makeStore(256, 256,
                   filled(256, 256,
                          [](int64_t c, int64_t r) {
                            return float(6 + 4 * std::sin(double(c) / 9.0) * std::cos(double(r) / 13.0) +
                                         double((c * 7 + r * 13) % 5) * 0.3);
                          }),
                   16);
}

}  // namespace tc::test
