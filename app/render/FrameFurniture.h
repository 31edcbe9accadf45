#pragma once
// The map furniture (app/draw/Furniture.h) on a rendered frame: what `render --furniture`, flights
// and the viewer's screenshots draw into the image they write. The ground under each pixel comes
// from the frame's own hits (through the georef of the store each pixel hit), the legend from the
// colour map the frame was coloured with.

#include <optional>
#include <utility>
#include <vector>

#include "app/draw/Furniture.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::render {

/// The furniture's scene for a frame of `stores` (one, or a StoreStack's in its order, frame.store
/// saying whose hit each pixel is) seen from `pose` with `o`. `colormap` receives the legend's
/// map (the scene points at it: keep it alive while the scene is used). sceneHeights: several
/// stores' lowest and highest heights (the colour map is fitted to them), else the store's.
draw::FurnitureScene furnitureScene(const Frame& frame, const std::vector<const clipmap::Store*>& stores,
                                    const geo::CameraPose& pose, const RenderOptions& o,
                                    const std::optional<std::pair<double, double>>& sceneHeights,
                                    layers::Colormap& colormap);

/// Draws o.furniture (nothing for none) into frame.rgba.
void drawFurniture(Frame& frame, const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose,
                   const RenderOptions& o, const std::optional<std::pair<double, double>>& sceneHeights = {});

}  // namespace tc::render
