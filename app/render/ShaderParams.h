#pragma once
// The host mirror of shaders/params.glsl's std140 uniform block `Params`: every shader
// parameter in one struct, member for member, with its std140 offset pinned by a static_assert
// (vec3 aligns to 16 and takes 12 bytes, so a scalar fills its fourth word; a struct or an
// array element rounds up to 16; bool is a 4-byte word). Changing a member means changing both
// files; the asserts and test_shader_params (which asks the linked program) catch a mismatch.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <epoxy/gl.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace tc::render {

constexpr int kMaxLevels = 32;       ///< params.glsl's MAX_LEVELS
constexpr int kMaxColorLayers = 4;   ///< params.glsl's MAX_COLOR_LAYERS

/// One level of a tiled layer: its size and where its active area sits in the texture array.
struct LevelParams {
  glm::ivec2 size{0};    ///< texels of this level
  glm::ivec2 area{1};    ///< active area in tiles (the toroidal modulus)
  int32_t slotBase = 0;  ///< first array slot of the active area
  int32_t pad_[3]{};
};

/// A tiled layer's pyramid as resident now (GpuLayer::fillParams).
struct LayerParams {
  glm::ivec2 grid{0};       ///< level-0 texels
  glm::ivec2 tile{0};       ///< texels per tile
  int32_t levels = 0;       ///< L
  int32_t allResident = 0;  ///< bool
  int32_t pad_[2]{};
  LevelParams level[kMaxLevels];
};

/// A colour layer of the stack: its pyramid, where it lies on the heights, how it mixes.
struct ColorLayerParams {
  LayerParams pyramid;
  glm::vec4 affine{0};       ///< colour texel u = x * p.x + y, v = z * p.y + w (p relative to camBase)
  float texelMetres = 1;     ///< its level-0 texel, metres
  float opacity = 0;         ///< 0..1; 0 = off
  int32_t wrap = 0;          ///< bool: spans 360 degrees of longitude
  int32_t pad_ = 0;
};

/// params.glsl's `Params`, the one uniform block (binding 0). Members as named there.
struct ShaderParams {
  LayerParams heightLayer;
  ColorLayerParams color[kMaxColorLayers];  ///< bottom first; colorCount of them set
  float lodThreshold[kMaxLevels]{};  ///< T_l; the GLSL side reads it as vec4 u_lodThreshold4[8]
  glm::vec3 camFrac{0};
  float heightScale = 1;
  glm::vec3 right{0};
  float lodBias = 0;
  glm::vec3 up{0};
  float ambient = 0;
  glm::vec3 fwd{0};
  int32_t colorCount = 0;  ///< colour layers in `color`
  glm::vec3 camStepX{0};
  float pixelAngle = 0;
  glm::vec3 camStepY{0};
  int32_t stepCap = 0;
  glm::vec3 camStepZ{0};
  int32_t lodMode = 0;
  glm::vec3 sunDir{0};
  int32_t mode = 0;
  glm::vec3 cmapBelow{0};
  int32_t cmapCount = 0;
  glm::vec3 cmapAbove{0};
  int32_t cmapModel = 0;
  glm::ivec2 camBase{0};
  glm::vec2 tanHalf{0};
  glm::vec2 metresPerCell{0};
  glm::ivec2 imageSize{0};
  glm::vec2 boxZ{0};
  int32_t refine = 0;
  int32_t refineSteps = 1;
  int32_t shade = 0;      ///< bool
  int32_t wrapCols = 0;    ///< Georef::wrapColumns() of the heights (traversal.glsl)
  float maxErrorPx = 1;    ///< --max-error (refine auto, auto refine steps)
  float refineArea = 0;    ///< max-error^2 / (W H): refine auto's threshold on the projected face area
  glm::vec3 globeRight{0};  ///< the camera's axes in ECEF (globe.glsl)
  int32_t globe = 0;        ///< bool: the ellipsoidal traversal
  glm::vec3 globeUp{0};
  float curveE = 0;  ///< the curved flat frame (traversal.glsl): 1 / 2N, 0 = flat
  glm::vec3 globeFwd{0};
  float curveN = 0;  ///< 1 / 2M
  int32_t traversal = 0;  ///< TC_TRAVERSAL_*
  int32_t lodTest = 0;    ///< TC_LOD_TEST_*
  int32_t pad1_[2]{};
  float lodDepth[kMaxLevels]{};  ///< --lod-test depth: D_l (metres); GLSL vec4 u_lodDepth4[8]
};

// std140 offsets, as params.glsl lays them out.
static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::ivec2) == 8 && sizeof(glm::vec4) == 16);
static_assert(offsetof(LevelParams, size) == 0 && offsetof(LevelParams, area) == 8 &&
              offsetof(LevelParams, slotBase) == 16 && sizeof(LevelParams) == 32);
static_assert(offsetof(LayerParams, grid) == 0 && offsetof(LayerParams, tile) == 8 &&
              offsetof(LayerParams, levels) == 16 && offsetof(LayerParams, allResident) == 20 &&
              offsetof(LayerParams, level) == 32 && sizeof(LayerParams) == 32 + 32 * kMaxLevels);
static_assert(offsetof(ColorLayerParams, pyramid) == 0 && offsetof(ColorLayerParams, affine) == 1056 &&
              offsetof(ColorLayerParams, texelMetres) == 1072 && offsetof(ColorLayerParams, opacity) == 1076 &&
              offsetof(ColorLayerParams, wrap) == 1080 && sizeof(ColorLayerParams) == 1088);
static_assert(offsetof(ShaderParams, heightLayer) == 0 && offsetof(ShaderParams, color) == 1056);
static_assert(offsetof(ShaderParams, lodThreshold) == 5408);
static_assert(offsetof(ShaderParams, camFrac) == 5536 && offsetof(ShaderParams, heightScale) == 5548);
static_assert(offsetof(ShaderParams, right) == 5552 && offsetof(ShaderParams, lodBias) == 5564);
static_assert(offsetof(ShaderParams, up) == 5568 && offsetof(ShaderParams, ambient) == 5580);
static_assert(offsetof(ShaderParams, fwd) == 5584 && offsetof(ShaderParams, colorCount) == 5596);
static_assert(offsetof(ShaderParams, camStepX) == 5600 && offsetof(ShaderParams, pixelAngle) == 5612);
static_assert(offsetof(ShaderParams, camStepY) == 5616 && offsetof(ShaderParams, stepCap) == 5628);
static_assert(offsetof(ShaderParams, camStepZ) == 5632 && offsetof(ShaderParams, lodMode) == 5644);
static_assert(offsetof(ShaderParams, sunDir) == 5648 && offsetof(ShaderParams, mode) == 5660);
static_assert(offsetof(ShaderParams, cmapBelow) == 5664 && offsetof(ShaderParams, cmapCount) == 5676);
static_assert(offsetof(ShaderParams, cmapAbove) == 5680 && offsetof(ShaderParams, cmapModel) == 5692);
static_assert(offsetof(ShaderParams, camBase) == 5696 && offsetof(ShaderParams, tanHalf) == 5704);
static_assert(offsetof(ShaderParams, metresPerCell) == 5712 && offsetof(ShaderParams, imageSize) == 5720);
static_assert(offsetof(ShaderParams, boxZ) == 5728 && offsetof(ShaderParams, refine) == 5736 &&
              offsetof(ShaderParams, refineSteps) == 5740);
static_assert(offsetof(ShaderParams, shade) == 5744 && offsetof(ShaderParams, wrapCols) == 5748);
static_assert(offsetof(ShaderParams, maxErrorPx) == 5752 && offsetof(ShaderParams, refineArea) == 5756);
static_assert(offsetof(ShaderParams, globeRight) == 5760 && offsetof(ShaderParams, globe) == 5772 &&
              offsetof(ShaderParams, globeUp) == 5776 && offsetof(ShaderParams, globeFwd) == 5792);
static_assert(offsetof(ShaderParams, traversal) == 5808 && offsetof(ShaderParams, lodTest) == 5812 &&
              offsetof(ShaderParams, lodDepth) == 5824 && sizeof(ShaderParams) == 5952);
static_assert(std::is_trivially_copyable_v<ShaderParams>);  // memcmp and memcpy are its comparison and copy

/// The uniform buffer behind `Params`: holds the last bytes uploaded and uploads a new
/// ShaderParams only when it differs from them (a still camera costs no transfer). GL thread.
class ParamsBuffer {
 public:
  ParamsBuffer();
  ~ParamsBuffer();
  ParamsBuffer(const ParamsBuffer&) = delete;
  ParamsBuffer& operator=(const ParamsBuffer&) = delete;
  /// Uploads p if its bytes changed since the last upload; returns whether it uploaded.
  bool upload(const ShaderParams& p);
  /// Binds the buffer to uniform binding 0: one call with the textures at each dispatch, since
  /// several casters may share a context (a test's reference and the caster under test).
  void bind() const;
  int uploads() const { return uploads_; }  ///< uploads so far
  int skipped() const { return skipped_; }  ///< upload() calls that found nothing changed

 private:
  GLuint buffer_ = 0;
  ShaderParams last_{};
  bool haveLast_ = false;
  int uploads_ = 0, skipped_ = 0;
};

}  // namespace tc::render
