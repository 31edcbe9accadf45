#pragma once
// The map furniture (app/draw/Furniture.h) on a rendered frame: what `render --furniture`, flights
// and the viewer's screenshots draw into the image they write. The ground under each pixel comes
// from the frame's own hits (through the georef of the store each pixel hit), the legend from the
// colour map the frame was coloured with.

#include <functional>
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

/// The heights the legend spans: --colormap-range, else the scene's (several stores) or the
/// store's data range, as the casters fit the colour map (frameColormap).
std::pair<double, double> legendRange(const clipmap::Manifest& m, const RenderOptions& o,
                                      const std::optional<std::pair<double, double>>& sceneHeights);

/// Every placemark the options ask for: o.placemarks, then the points of o.placemarksFile (read
/// once per file and modification time, kept for the process). Throws tc::Error
/// "--placemarks: FILE: ..." where the file cannot be read as points. Any thread.
std::vector<draw::Placemark> placemarksOf(const RenderOptions& o);

/// Where a place at a height (the store's metres, unscaled; NaN: the ground there, level 0 of
/// the finest of `stores` holding it) projects in a w x h image seen from `pose`: pixels from
/// the top left; nothing behind the camera or off every grid. The globe's camera where the first
/// store is cast on the globe, else its flat frame's (the curved frame's drop left out).
using ImageProjector =
    std::function<std::optional<std::pair<double, double>>(double latDeg, double lonDeg, double heightM)>;
ImageProjector imageProjector(const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose,
                              const RenderOptions& o, int w, int h);
/// Where a placemark's ground point (the finest of `stores` holding it, heights times
/// o.heightScale) projects in a w x h image seen from `pose`: the globe's camera where the first
/// store is cast on the globe, else its flat frame's (the curved frame's drop left out). Nothing
/// behind the camera or off every grid.
std::function<std::optional<std::pair<double, double>>(const draw::Placemark&)> placemarkProjector(
    const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose, const RenderOptions& o, int w,
    int h);

/// Draws o.furniture and o.placemarks (nothing when neither) into frame.rgba.
void drawFurniture(Frame& frame, const std::vector<const clipmap::Store*>& stores, const geo::CameraPose& pose,
                   const RenderOptions& o, const std::optional<std::pair<double, double>>& sceneHeights = {});

}  // namespace tc::render
