#pragma once
// The shader's parameters that follow from the store, the options and the camera alone (not from
// what a backend holds resident): shared by the GL backend (RayCaster) and the CPU backend
// (CpuCaster), so that both cast a frame from the same numbers.

#include <optional>
#include <string>
#include <utility>

#include "app/render/GlobeFrame.h"
#include "app/render/RenderOptions.h"
#include "app/render/ShaderParams.h"
#include "clipmap/Manifest.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "layers/Colormap.h"

namespace tc::render {

/// Every member of ShaderParams but the layers (heightLayer, color, colorCount) and the colour
/// map (cmap*), for a frame of `cam` cast with `model`. sceneHeights: several stores' lowest and
/// highest heights (m), else none. Throws tc::Error for an option the model cannot cast.
ShaderParams frameParams(const clipmap::Manifest& m, const RenderOptions& opt, const geo::Camera& cam,
                         FrameModel model, const std::optional<std::pair<double, double>>& sceneHeights, int stepCap);

/// Where a colour layer lies on the heights (same CRS, aligned by world coordinates): colour
/// texel u = ax * col + bx, v = ay * row + by of a height grid point.
struct ColorAlignment {
  double ax = 1, bx = 0, ay = 1, by = 0;
  bool wrapX = false;      ///< the layer spans 360 degrees of longitude
  double texelMetres = 1;  ///< its level-0 texel, metres
};
ColorAlignment colorAlignment(const clipmap::Manifest& heights, const clipmap::Manifest& color);

/// The colour layers a frame drapes (resolveLayers), for a mode that needs one; tc::Error where the
/// store has none. And one of them opened (tc::Error where the store lacks it).
std::vector<LayerChoice> drawnColorLayers(const RenderOptions& opt, const std::string& storePath);
clipmap::Store openColorLayerStore(const std::string& storePath, const std::string& name);

/// colorlayer.glsl's u_color[k] but its pyramid (the backend's residency): the mapping relative
/// to the camera's integer cell, the wrap, the texel size and the opacity of `choice`.
ColorLayerParams colorLayerParams(const ColorAlignment& a, const LayerChoice& choice, const geo::Camera& cam);
/// The angle of one pixel (radians; colorlayer.glsl's u_pixelAngle, the footprint that picks l_tex).
float pixelAngle(const geo::Camera& cam);

/// The colour table a frame is shaded with: --colormap fitted to --colormap-range or the heights.
layers::Colormap frameColormap(const clipmap::Manifest& m, const RenderOptions& opt,
                               const std::optional<std::pair<double, double>>& sceneHeights);

}  // namespace tc::render
