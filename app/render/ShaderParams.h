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

constexpr int kMaxLevels = 32;  ///< params.glsl's MAX_LEVELS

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

/// params.glsl's `Params`, the one uniform block (binding 0). Members as named there.
struct ShaderParams {
  LayerParams heightLayer;
  LayerParams colorLayer;
  float lodThreshold[kMaxLevels]{};  ///< T_l; the GLSL side reads it as vec4 u_lodThreshold4[8]
  glm::vec3 camFrac{0};
  float heightScale = 1;
  glm::vec3 right{0};
  float lodBias = 0;
  glm::vec3 up{0};
  float ambient = 0;
  glm::vec3 fwd{0};
  float colorTexelMetres = 1;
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
  glm::vec4 colorAffine{0};
  glm::ivec2 camBase{0};
  glm::vec2 tanHalf{0};
  glm::vec2 metresPerCell{0};
  glm::ivec2 imageSize{0};
  glm::vec2 boxZ{0};
  int32_t refine = 0;
  int32_t refineSteps = 1;
  int32_t shade = 0;      ///< bool
  int32_t hasColor = 0;   ///< bool
  int32_t colorWrap = 0;   ///< bool
  int32_t wrapCols = 0;    ///< Georef::wrapColumns() of the heights (traversal.glsl)
  glm::vec3 globeRight{0};  ///< the camera's axes in ECEF (globe.glsl)
  int32_t globe = 0;        ///< bool: the ellipsoidal traversal
  glm::vec3 globeUp{0};
  float curveE = 0;  ///< the curved flat frame (traversal.glsl): 1 / 2N, 0 = flat
  glm::vec3 globeFwd{0};
  float curveN = 0;  ///< 1 / 2M
};

// std140 offsets, as params.glsl lays them out.
static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::ivec2) == 8 && sizeof(glm::vec4) == 16);
static_assert(offsetof(LevelParams, size) == 0 && offsetof(LevelParams, area) == 8 &&
              offsetof(LevelParams, slotBase) == 16 && sizeof(LevelParams) == 32);
static_assert(offsetof(LayerParams, grid) == 0 && offsetof(LayerParams, tile) == 8 &&
              offsetof(LayerParams, levels) == 16 && offsetof(LayerParams, allResident) == 20 &&
              offsetof(LayerParams, level) == 32 && sizeof(LayerParams) == 32 + 32 * kMaxLevels);
static_assert(offsetof(ShaderParams, heightLayer) == 0);
static_assert(offsetof(ShaderParams, colorLayer) == 1056);
static_assert(offsetof(ShaderParams, lodThreshold) == 2112);
static_assert(offsetof(ShaderParams, camFrac) == 2240 && offsetof(ShaderParams, heightScale) == 2252);
static_assert(offsetof(ShaderParams, right) == 2256 && offsetof(ShaderParams, lodBias) == 2268);
static_assert(offsetof(ShaderParams, up) == 2272 && offsetof(ShaderParams, ambient) == 2284);
static_assert(offsetof(ShaderParams, fwd) == 2288 && offsetof(ShaderParams, colorTexelMetres) == 2300);
static_assert(offsetof(ShaderParams, camStepX) == 2304 && offsetof(ShaderParams, pixelAngle) == 2316);
static_assert(offsetof(ShaderParams, camStepY) == 2320 && offsetof(ShaderParams, stepCap) == 2332);
static_assert(offsetof(ShaderParams, camStepZ) == 2336 && offsetof(ShaderParams, lodMode) == 2348);
static_assert(offsetof(ShaderParams, sunDir) == 2352 && offsetof(ShaderParams, mode) == 2364);
static_assert(offsetof(ShaderParams, cmapBelow) == 2368 && offsetof(ShaderParams, cmapCount) == 2380);
static_assert(offsetof(ShaderParams, cmapAbove) == 2384 && offsetof(ShaderParams, cmapModel) == 2396);
static_assert(offsetof(ShaderParams, colorAffine) == 2400);
static_assert(offsetof(ShaderParams, camBase) == 2416 && offsetof(ShaderParams, tanHalf) == 2424);
static_assert(offsetof(ShaderParams, metresPerCell) == 2432 && offsetof(ShaderParams, imageSize) == 2440);
static_assert(offsetof(ShaderParams, boxZ) == 2448 && offsetof(ShaderParams, refine) == 2456 &&
              offsetof(ShaderParams, refineSteps) == 2460);
static_assert(offsetof(ShaderParams, shade) == 2464 && offsetof(ShaderParams, hasColor) == 2468 &&
              offsetof(ShaderParams, colorWrap) == 2472 && offsetof(ShaderParams, wrapCols) == 2476);
static_assert(offsetof(ShaderParams, globeRight) == 2480 && offsetof(ShaderParams, globe) == 2492 &&
              offsetof(ShaderParams, globeUp) == 2496 && offsetof(ShaderParams, globeFwd) == 2512);
static_assert(sizeof(ShaderParams) == 2528);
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
