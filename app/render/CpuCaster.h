#pragma once
// The CPU backend (issue 15, `--backend cpu`): the compute shader's flat and curved traversal
// (shaders/traversal.glsl, lod.glsl, refine.glsl, shade.glsl) as C++ on every core, in float as
// the shader is, from the same parameters (FrameParams.h), so that its images equal the GL
// backend's within the GPU-vs-CPU tolerances. Every level of the store is held in memory (no
// streaming). For machines without a GL 4.5 device (servers, CI without Mesa) and as a fast path
// where llvmpipe would be the GPU.
//
// What it casts: one store, the flat or curved frame and the globe (shaders/globe.glsl's wedge
// walk, in double as there), the max-pyramid walk with every LOD rule and test, refinement
// none, linear, bicubic (not on the globe, as on GL) or auto, the colour map and the level/steps
// views, the colour layers (textured, split, l_tex: colorlayer.glsl's stack, every level in
// memory). What it refuses with one line: --traversal march.
// The independent check of both backends stays app/reference (double, written separately).

#include <memory>
#include <string>
#include <vector>

#include "app/render/DisplayTransform.h"
#include "app/render/FrameParams.h"
#include "app/render/GlobeFrame.h"
#include "app/render/RayCaster.h"
#include "app/render/RenderOptions.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::render {

class CpuCaster {
 public:
  /// Reads every level of the store (tc::Error for a damaged tile, or for a store whose levels
  /// would take more than maxBytes of memory) and checks the options it can cast.
  CpuCaster(const clipmap::Store& store, const RenderOptions& options, int threads = 0,
            uint64_t maxBytes = uint64_t(8) << 30);
  ~CpuCaster();
  CpuCaster(const CpuCaster&) = delete;
  CpuCaster& operator=(const CpuCaster&) = delete;

  /// Casts every pixel of cam: the same Frame as RayCaster::render (gpuMs 0, wallMs the cast).
  Frame render(const geo::Camera& cam);
  /// The model a frame of cam is cast with (render::frameModel's, as RayCaster's).
  FrameModel frameModel(const geo::Camera& cam) const;
  int threads() const { return threads_; }
  /// "CPU backend, N threads", where a GL backend names its renderer.
  std::string describe() const;

 private:
  const clipmap::Store& store_;
  RenderOptions opt_;
  int threads_ = 1;
  std::vector<std::vector<float>> levels_;  ///< [level][row * width + col], metres, NaN = nodata
  std::vector<double> globe_;  ///< globeBuffer (the globe: a geographic store, earth globe)
  std::vector<float> globeRel_;  ///< globeRelTable's, the last frame (its memory reused)
  struct ColorLayer {
    std::unique_ptr<clipmap::Store> store;
    ColorAlignment align;
    std::vector<std::vector<uint32_t>> levels;  ///< [level][row * width + col], RGBA8 sRGB
  };
  std::vector<LayerChoice> layerChoices_;  ///< the stack drawn (a draping mode), bottom first
  std::vector<ColorLayer> colors_;
  std::unique_ptr<DisplayTransform> display_;
};

/// The options the CPU backend casts with: no streaming (every level is in memory).
RenderOptions cpuBackendOptions(RenderOptions ro);

/// --backend auto: whether a GL 4.5 context can be made here (EGL, any device, llvmpipe too).
bool glAvailable();

}  // namespace tc::render
