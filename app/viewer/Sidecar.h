#pragma once
// The JSON sidecar of a viewer screenshot: camera, image size and the render options, from which
// `terracast render --from-json` reproduces the same image.

#include <string>

#include "app/render/RayCaster.h"
#include "geo/Camera.h"

namespace tc::viewer {

struct Sidecar {
  std::string store;
  geo::CameraPose pose;
  double fov = 50;
  int width = 0, height = 0;
  render::RenderOptions options;
};

/// Written atomically (temporary name, then rename); tc::Error naming the file on failure.
void writeSidecar(const std::string& path, const std::string& store, const geo::CameraPose& pose, double fov, int width,
                  int height, const render::RenderOptions& options);
/// tc::Error "PATH: problem" for a missing file or a missing / malformed field.
Sidecar readSidecar(const std::string& path);

}  // namespace tc::viewer
