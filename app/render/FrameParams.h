#pragma once
// The shader's parameters that follow from the store, the options and the camera alone (not from
// what a backend holds resident): shared by the GL backend (RayCaster) and the CPU backend
// (CpuCaster), so that both cast a frame from the same numbers.

#include <optional>
#include <utility>

#include "app/render/GlobeFrame.h"
#include "app/render/RenderOptions.h"
#include "app/render/ShaderParams.h"
#include "clipmap/Manifest.h"
#include "geo/Camera.h"
#include "layers/Colormap.h"

namespace tc::render {

/// Every member of ShaderParams but the layers (heightLayer, color, colorCount) and the colour
/// map (cmap*), for a frame of `cam` cast with `model`. sceneHeights: several stores' lowest and
/// highest heights (m), else none. Throws tc::Error for an option the model cannot cast.
ShaderParams frameParams(const clipmap::Manifest& m, const RenderOptions& opt, const geo::Camera& cam,
                         FrameModel model, const std::optional<std::pair<double, double>>& sceneHeights, int stepCap);

/// The colour table a frame is shaded with: --colormap fitted to --colormap-range or the heights.
layers::Colormap frameColormap(const clipmap::Manifest& m, const RenderOptions& opt,
                               const std::optional<std::pair<double, double>>& sceneHeights);

}  // namespace tc::render
