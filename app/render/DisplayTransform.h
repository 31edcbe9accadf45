#pragma once
// Colour management (issue 4): everything is shaded in scene-linear light (linear sRGB/Rec.709
// primaries); the display transform at the end comes from OpenColorIO and runs in the compute
// shader through OCIO's GPU shader API (its GLSL, its LUT textures). With no configuration
// (--ocio-config unset and no $OCIO) a built-in one is used: display "sRGB", view "Standard",
// the IEC 61966-2-1 curve.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "app/render/GlObjects.h"

namespace tc::render {

struct DisplayOptions {
  std::string config;         ///< an OCIO config file; empty = $OCIO, else the built-in config
  std::string display, view;  ///< empty = the config's defaults
  std::string input;          ///< the renderer's colour space in the config; empty = role scene_linear
};

class DisplayTransform {
 public:
  /// Gpu: the shader and its LUT textures too (needs a current GL context); Cpu: applyCpu only.
  enum class Use { Gpu, Cpu };
  /// Throws tc::Error naming the config and the problem (unreadable, no such display or view).
  explicit DisplayTransform(const DisplayOptions& options, Use use = Use::Gpu);
  ~DisplayTransform();
  DisplayTransform(const DisplayTransform&) = delete;
  DisplayTransform& operator=(const DisplayTransform&) = delete;

  /// GLSL defining `vec4 OCIODisplay(vec4)` and the LUT samplers it reads.
  const std::string& glsl() const { return glsl_; }
  /// Binds the LUT textures (from texture unit `firstUnit` on) and sets the shader's uniforms.
  void bind(GLuint program, int firstUnit) const;
  /// The same transform on the CPU (tests, and the CPU reference's colours).
  std::array<float, 3> applyCpu(const std::array<float, 3>& linear) const;
  /// In place over n packed RGB pixels (the CPU backend's rows).
  void applyCpu(float* rgb, long n) const;
  /// "built-in sRGB / Standard" or "CONFIG: DISPLAY / VIEW (from INPUT)".
  const std::string& describe() const { return description_; }

 private:
  struct Lut {
    GLuint texture = 0;
    GLenum target = 0;
    std::string sampler;
  };
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string glsl_, description_;
  std::vector<Lut> luts_;
};

}  // namespace tc::render
