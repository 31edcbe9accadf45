// The CPU backend: shaders/traversal.glsl, lod.glsl, refine.glsl, globe.glsl, shade.glsl and
// colormap.glsl, line for line in C++ with GLM's GLSL types, reading the same ShaderParams. The
// kernel lives in app/render/cpu/ (KernelBase.h -> FlatWalk.h -> GlobeWalk.h -> Shading.h), one
// stage per header, included here only so it stays one -O3 translation unit. Keep the two in step:
// a change to one of those shaders is a change here (test_cpu_backend compares the images pixel by
// pixel).
#include "app/render/CpuCaster.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <cmath>
#include <thread>

#include "app/render/EglContext.h"
#include "app/render/FrameParams.h"
#include "app/render/cpu/Shading.h"
#include "geo/Error.h"
#include "shaders/ShaderEnums.h"

namespace tc::render {

using cpu::Kernel;
using glm::vec3;

CpuCaster::CpuCaster(const clipmap::Store& store, const RenderOptions& options, int threads, uint64_t maxBytes)
    : store_(store), opt_(options) {
  const clipmap::Manifest& m = store.manifest();
  opt_.earth = earthFor(opt_, m.georef());  // auto: the globe for a geographic store, as RayCaster
  const auto refuse = [&](const std::string& what) {
    throw Error("--backend cpu: " + what + " (give --backend gl where a GL 4.5 device is)");
  };
  if (opt_.traversal == Traversal::March) refuse("no --traversal march (bench sweep's baseline)");
  // The colour layers a draping mode reads, opened before anything is read (the memory check counts them).
  if (needsColorLayer(opt_.mode)) {
    layerChoices_ = drawnColorLayers(opt_, store.path());
    for (const LayerChoice& c : layerChoices_) {
      ColorLayer layer{std::make_unique<clipmap::Store>(openColorLayerStore(store.path(), c.name)), {}, {}};
      layer.align = colorAlignment(m, layer.store->manifest());
      colors_.push_back(std::move(layer));
    }
  }
  uint64_t bytes = 0;
  for (const clipmap::LevelInfo& li : m.levels) bytes += uint64_t(li.width) * uint64_t(li.height) * sizeof(float);
  for (const ColorLayer& c : colors_)
    for (const clipmap::LevelInfo& li : c.store->manifest().levels)
      bytes += uint64_t(li.width) * uint64_t(li.height) * sizeof(uint32_t);
  if (bytes > maxBytes) {
    char b[160];
    std::snprintf(b, sizeof b, "%s: every level in memory takes %.1f GiB, more than the CPU backend's %.1f GiB",
                  store.path().c_str(), double(bytes) / double(1u << 30), double(maxBytes) / double(1u << 30));
    throw Error(std::string(b) + " (give --backend gl, which streams)");
  }
  threads_ = threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
  levels_.resize(m.levels.size());
  for (size_t l = 0; l < m.levels.size(); ++l) levels_[l] = store.readLevel(int(l));
  for (ColorLayer& c : colors_)
    for (int l = 0; l < c.store->manifest().levelCount(); ++l) c.levels.push_back(c.store->readLevelRgba8(l));
  if (opt_.earth == EarthModel::Globe && m.georef().crs().kind == geo::CrsKind::Geographic)
    globe_ = globeBuffer(m.georef());
  display_ = std::make_unique<DisplayTransform>(opt_.display, DisplayTransform::Use::Cpu);
}

CpuCaster::~CpuCaster() = default;

FrameModel CpuCaster::frameModel(const geo::Camera& cam) const {
  const clipmap::Manifest& m = store_.manifest();
  const FrameModel f = render::frameModel(opt_.earth, m.georef(), m.hMinM * opt_.heightScale,
                                          m.hMaxM * opt_.heightScale, cam, opt_.maxErrorPx);
  return f;
}

std::string CpuCaster::describe() const {
  return "CPU backend, " + std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
}

Frame CpuCaster::render(const geo::Camera& cam) {
  const auto t0 = std::chrono::steady_clock::now();
  const clipmap::Manifest& m = store_.manifest();
  const int stepCap = opt_.stepCap > 0 ? opt_.stepCap : 2 * std::max(m.tileW, m.tileH);
  ShaderParams p = frameParams(m, opt_, cam, frameModel(cam), std::nullopt, stepCap);
  p.heightLayer.grid = {int(m.width), int(m.height)};
  p.heightLayer.tile = {m.tileW, m.tileH};
  p.heightLayer.levels = m.levelCount();
  p.heightLayer.allResident = 1;
  const layers::Colormap cm = frameColormap(m, opt_, std::nullopt);
  p.cmapCount = int(cm.slices.size());
  p.cmapModel = int(cm.model);
  p.cmapBelow = {cm.below[0], cm.below[1], cm.below[2]};
  p.cmapAbove = {cm.above[0], cm.above[1], cm.above[2]};
  p.colorCount = int(colors_.size());
  p.pixelAngle = pixelAngle(cam);
  for (size_t i = 0; i < colors_.size(); ++i) {
    p.color[i] = colorLayerParams(colors_[i].align, layerChoices_[i], cam);
    const clipmap::Manifest& lm = colors_[i].store->manifest();
    LayerParams& lp = p.color[i].pyramid;
    lp.grid = {int(lm.width), int(lm.height)};
    lp.tile = {lm.tileW, lm.tileH};
    lp.levels = lm.levelCount();
    lp.allResident = 1;
    for (int l = 0; l < lm.levelCount(); ++l)
      lp.level[l].size = {int(lm.levels[size_t(l)].width), int(lm.levels[size_t(l)].height)};
  }
  Kernel k(p, levels_);
  static const std::array<float, 256> kSrgb = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = double(i) / 255.0;
      t[size_t(i)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  k.srgbLut = kSrgb.data();
  for (const ColorLayer& c : colors_) {
    Kernel::ColorLevels cl;
    cl.texels = &c.levels;
    for (const clipmap::LevelInfo& li : c.store->manifest().levels) cl.size.push_back({int(li.width), int(li.height)});
    k.colors.push_back(std::move(cl));
  }
  for (const clipmap::LevelInfo& li : m.levels) k.size.push_back({int(li.width), int(li.height)});
  if (p.globe != 0) {
    // globe.glsl's buffer: a, b, e^2 in its second header dvec4, the edges after; the camera per frame.
    k.gEdge = reinterpret_cast<const glm::dvec4*>(globe_.data() + 8);
    k.gAxes = {globe_[4], globe_[5], globe_[6]};
    k.gCam = globeFrame(m.georef(), cam).posEcef;
    k.gCamShellH = shellHeightOf(k.gCam);
    globeRelTable(globe_, m.width, m.height, k.gCam, globeRel_);
    k.gRel = reinterpret_cast<const glm::vec4*>(globeRel_.data());
  }
  for (const layers::ColorSlice& s : cm.slices)
    k.slices.push_back({float(s.z0), float(s.z1), {s.c0[0], s.c0[1], s.c0[2]}, {s.c1[0], s.c1[1], s.c1[2]}});

  Frame f;
  f.width = cam.width;
  f.height = cam.height;
  const size_t n = size_t(cam.width) * size_t(cam.height);
  f.hit.resize(n * 4);
  f.info.resize(n * 4);
  f.rgba.resize(n * 4);
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  // Rows handed out one at a time (a row's cost varies from sky to grazing terrain).
  std::atomic<int> nextRow{0};
  auto work = [&] {
    std::vector<float> rgb(size_t(cam.width) * 3);
    for (int y; (y = nextRow.fetch_add(1)) < cam.height;) {
      for (int x = 0; x < cam.width; ++x) {
        const size_t i = size_t(y) * size_t(cam.width) + size_t(x);
        vec3 c;
        k.castPixel({x, y}, &f.hit[4 * i], &f.info[4 * i], c);
        if (p.mode == TC_MODE_SPLIT && std::abs(x - cam.width / 2) < 1) c = vec3(1.0f);
        rgb[3 * size_t(x)] = c.x;
        rgb[3 * size_t(x) + 1] = c.y;
        rgb[3 * size_t(x) + 2] = c.z;
      }
      display_->applyCpu(rgb.data(), cam.width);
      for (int x = 0; x < cam.width; ++x) {
        const size_t i = size_t(y) * size_t(cam.width) + size_t(x);
        for (int ch = 0; ch < 3; ++ch)
          f.rgba[4 * i + size_t(ch)] =
              uint8_t(std::lround(std::clamp(rgb[3 * size_t(x) + size_t(ch)], 0.0f, 1.0f) * 255.0f));
        f.rgba[4 * i + 3] = 255;
        // Positions relative to the camera's integer cell, as the shader writes them: add it back in double.
        if (!std::isnan(f.hit[4 * i])) {
          f.hit[4 * i + 0] = float(double(f.hit[4 * i + 0]) + bx);
          f.hit[4 * i + 1] = float(double(f.hit[4 * i + 1]) + by);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  f.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

RenderOptions cpuBackendOptions(RenderOptions ro) {
  ro.streaming = false;
  return ro;
}

bool glAvailable() {
  try {
    EglContext ctx;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace tc::render
