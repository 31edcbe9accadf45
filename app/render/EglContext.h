#pragma once
// Headless OpenGL 4.5 core context through EGL: EGL_PLATFORM_DEVICE_EXT (first device that
// gives a 4.5 core context), then the default display (NVIDIA), then Mesa's surfaceless
// platform. Render into textures only. GL is used from the creating thread only.

#include <string>

namespace tc::render {

class EglContext {
 public:
  /// Throws tc::Error if no platform gives a GL 4.5 core context.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  const std::string& platform() const { return platform_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_, version_, platform_;
};

}  // namespace tc::render
