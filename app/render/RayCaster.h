#pragma once
// GPU single-pass ray caster (compute shader) over a store's tiles. Owns the layers on the GPU
// (GpuLayer: the heights, and a colour layer where the mode drapes one), the shader parameters
// (one uniform block, ShaderParams) and the output images. Needs a current GL 4.5 context;
// every method runs on the GL thread.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/render/DisplayTransform.h"
#include "app/render/Footprint.h"
#include "app/render/FrameParams.h"
#include "app/render/GlObjects.h"
#include "app/render/GlobeFrame.h"
#include "app/render/GpuLayer.h"
#include "app/render/RenderOptions.h"
#include "app/render/ShaderParams.h"
#include "clipmap/ClipmapCache.h"
#include "clipmap/Residency.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::render {

/// What one streamed frame cost and moved.
struct FrameTiming {
  double gpuMs = 0, wallMs = 0;  ///< dispatch (timer query), whole frame incl. residency update
  double hostMs = 0;             ///< residency update and uploads (CPU side, before the dispatch)
  clipmap::FrameStats residency;
  int lowAtCentre = 0;                               ///< l_low at the clip centre after the update
  double centreCol = 0, centreRow = 0, centreZ = 0;  ///< clip centre (grid, scaled metres)
  bool centreFromHit = false;                        ///< the centre came from the previous frame's hit
};

/// One rendered frame read back to the host. Row 0 is the top of the image.
struct Frame {
  int width = 0, height = 0;
  std::vector<float> hit;     ///< 4 per pixel: col, row (level-0 grid), height m, distance m; NaN = miss
  std::vector<float> info;    ///< 4 per pixel: level (NaN = miss), steps, 1 = hit, texel reads beyond one a step (tile map, refinement)
  std::vector<uint8_t> rgba;  ///< sRGB 8-bit
  double gpuMs = 0;           ///< GL_TIME_ELAPSED of the dispatch (0 where the driver gives none)
  double wallMs = 0;          ///< wall clock around dispatch + glFinish
  std::vector<uint8_t> store;  ///< several stores (StoreStack): whose hit each pixel is, 255 = miss; else empty
};

class RayCaster {
 public:
  RayCaster(const clipmap::Store& store, const RenderOptions& options);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Makes the tiles this camera needs resident (synchronously, for now), casts and reads back.
  Frame render(const geo::Camera& cam);
  /// Casts `repeats` times without reading back; returns per-dispatch times (gpu ms, wall ms).
  std::vector<std::pair<double, double>> timeDispatches(const geo::Camera& cam, int repeats);
  /// One frame of a flight: residency update, cast, no read-back but the centre pixel
  /// (asynchronously, for the next frame's clip centre). Ends with glFinish.
  FrameTiming step(const geo::Camera& cam);
  /// Streaming: steps this camera until a frame (the fourth at the earliest, so that the clip
  /// centre comes from a centre hit) has nothing pending, loaded or uploaded in any layer, at
  /// most maxFrames; returns the frames stepped. What a still or a screenshot waits for.
  int settle(const geo::Camera& cam, int maxFrames = 100000);
  /// One cast of what is resident now, no residency update: the driver's first-use costs
  /// (shader upload, image allocation) land here rather than in a measured frame.
  void warmUp(const geo::Camera& cam);
  /// Streamed frames whose clip centre was the previous frame's centre hit (else a coarse cast).
  int centreFromHit() const { return centreFromHit_; }
  /// The residency cache when streaming (else null).
  const clipmap::ClipmapCache* cache() const { return heights_->cache(); }

  void setOptions(const RenderOptions& o);
  /// The options as given, but earth as earthFor resolved it (auto only on a projected store).
  const RenderOptions& options() const { return opt_; }
  /// The model a frame of `cam` is cast with (render::frameModel: on a projected store with
  /// --earth auto, curved where the flat frame would be half a pixel off).
  FrameModel frameModel(const geo::Camera& cam) const;
  const clipmap::ResidencyPlan& plan() const { return heights_->plan(); }
  /// Tiles that failed to load (unreadable or checksum mismatch); rendered from a coarser level.
  const std::set<clipmap::TileKey>& failedTiles() const { return heights_->failedTiles(); }
  /// Tile bytes uploaded so far, every layer.
  uint64_t bytesUploaded() const;
  /// The shader parameter block's uploads so far, and the frames that found it unchanged.
  const ParamsBuffer& params() const { return params_; }
  /// Streamed frames whose clip centre came from the coarse cast because the camera jumped.
  int jumps() const { return jumps_; }
  int stepCap() const;
  const DisplayTransform& display() const { return *display_; }
  /// The last frame's sRGB RGBA8 image (row 0 = top), for a viewer to show.
  GLuint colorTexture() const { return colorImg_.get(); }
  /// The last frame's hits (RGBA32F: col, row relative to the camera's integer cell, height, t;
  /// NaN on a miss), for a StoreStack to composite.
  GLuint hitTexture() const { return hitImg_.get(); }
  /// The last frame's hit at pixel (px, py): level-0 (col, row) and height in metres; false for
  /// a miss or outside the image. Reads one texel back (synchronous: for the cursor, not per ray).
  bool probe(const geo::Camera& cam, int px, int py, glm::dvec3& colRowHeight) const;
  /// The colour layers open, bottom first (none when the mode needs none): their names,
  /// opacities and on/off as drawn now (resolveLayers, then setOptions).
  const std::vector<LayerChoice>& colorLayers() const { return layerChoices_; }
  /// Colour layer k's residency cache when streaming (else null), and its store.
  const clipmap::ClipmapCache* colorCache(size_t k = 0) const {
    return k < colors_.size() ? colors_[k].gpu->cache() : nullptr;
  }
  const clipmap::Store* colorStore(size_t k = 0) const { return k < colors_.size() ? colors_[k].store.get() : nullptr; }
  /// GPU memory of colour layer k's texture array and tile map, bytes.
  uint64_t colorGpuBytes(size_t k) const { return k < colors_.size() ? colors_[k].gpu->gpuBytes() : 0; }
  uint64_t heightGpuBytes() const { return heights_->gpuBytes(); }
  /// Several stores cast together (StoreStack): the footprints of the finer stores over this
  /// one. A hit inside one does not count (shaders/holes.glsl); the walk goes on behind it, or
  /// stops at the hole's wall where the ray leaves it under this store's surface.
  void setHoles(const std::vector<Footprint>& finer);
  /// Several stores: the colour map spans the heights of all of them (lo, hi metres), so that
  /// one height has one colour in every store.
  void setSceneHeights(double loM, double hiM) {
    sceneHeights_ = std::make_pair(loM, hiM);
    uploadColormap();
  }
  /// The holes set (their number in each of the two forms: on the globe, in the grid).
  size_t holes(bool globe) const { return (globe ? globeHoles_ : gridHoles_).size() / 4; }
  const clipmap::Store& store() const { return store_; }

 private:
  /// Where a colour layer lies on the heights (same CRS, aligned by world coordinates):
  /// colour texel = a * height cell + b, per axis.
  /// One colour layer of the stack: its own store, drawn through a GpuLayer like the heights.
  struct ColorLayerGpu {
    std::unique_ptr<clipmap::Store> store;
    std::unique_ptr<GpuLayer> gpu;
    ColorAlignment align;
  };

  void makeResident(const geo::Camera& cam);
  /// Streaming: the clip centre from the previous frame's centre hit, else a coarse cast of the
  /// centre ray d (cc, cr hold the mid-height estimate, midZ that height).
  void clipCentre(const geo::Camera& cam, const glm::dvec3& d, double midZ, double& cc, double& cr);
  void openColorLayers();
  void openColorLayer(const std::string& name);
  /// --earth globe: the level-0 edges buffer of globe.glsl (once; throws tc::Error for a
  /// projected store).
  void ensureGlobe(EarthModel earth);
  void updateColor(double centreCol, double centreRow);
  void ensureImages(int w, int h);
  // The shader's inputs (RayCasterParams.cpp): the colour map's slices, every parameter.
  void uploadColormap();
  ShaderParams shaderParams(const geo::Camera& cam) const;
  void colorParams(const geo::Camera& cam, ShaderParams& p) const;
  void dispatch(const geo::Camera& cam, double& gpuMs, double& wallMs);
  void requestCentre(const geo::Camera& cam);
  void pollCentre();

  const clipmap::Store& store_;
  RenderOptions opt_;
  GlProgram program_;
  GlTexture hitImg_, infoImg_, colorImg_;
  GlQuery timer_;
  std::unique_ptr<DisplayTransform> display_;
  ParamsBuffer params_;
  GLuint cmapBuffer_ = 0;
  GLuint globeBuffer_ = 0;  ///< globe.glsl's Globe buffer (--earth globe)
  GLuint globeRelBuffer_ = 0;       ///< globe.glsl's GlobeRel buffer, per frame
  std::vector<double> globeEdges_;  ///< the Globe buffer's contents (globeRelTable reads its edges)
  std::vector<float> globeRel_;     ///< the GlobeRel table of the last frame (its memory reused)
  GLuint holesBuffer_ = 0;  ///< holes.glsl's Holes buffer (rewritten by each dispatch)
  GLuint masksBuffer_ = 0;  ///< holes.glsl's HoleMasks: the finer stores' Coverage bits
  std::vector<glm::dvec4> globeHoles_, gridHoles_, globeCover_, gridCover_;
  std::optional<std::pair<double, double>> sceneHeights_;  ///< setSceneHeights  ///< holes.glsl's constraints, 4 a hole
  int cmapCount_ = 0, cmapModel_ = 0;
  std::array<float, 3> cmapBelow_{}, cmapAbove_{};
  std::unique_ptr<GpuLayer> heights_;
  // Colour layers (issues 4, 13), bottom first, and how each is drawn.
  std::vector<ColorLayerGpu> colors_;
  std::vector<LayerChoice> layerChoices_;
  int imgW_ = 0, imgH_ = 0;
  // Streaming.
  clipmap::FrameStats lastStats_;  ///< the last frame's, every layer
  GLuint centrePbo_ = 0;
  GLsync centreFence_ = nullptr;
  double centreBaseCol_ = 0, centreBaseRow_ = 0;
  bool haveCentre_ = false;
  double centreCol_ = 0, centreRow_ = 0, centreZ_ = 0;
  glm::dvec3 lastCamPos_{0}, lastForward_{0};
  bool haveLastCam_ = false;
  int jumps_ = 0, centreFromHit_ = 0;
  bool lastFromHit_ = false;
};

}  // namespace tc::render
