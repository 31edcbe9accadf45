#pragma once
// Several stores on one globe (issue 12): `terracast render world.tcs city.tcs ...`. Each store
// has its own RayCaster (one GL context) and its own frame for the one physical camera (the
// pose: geodetic position, true heading); each is placed at its true position through its CRS.
// Where a finer store covers the ground, the coarser ones have a hole (Footprint.h,
// shaders/holes.glsl), so its hit wins there; elsewhere the nearest hit of all wins per pixel.
// Finer: the smaller level-0 cell; at equal cells the later store named.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/render/Footprint.h"
#include "app/render/GlObjects.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::render {

class StoreStack {
 public:
  /// Needs a current GL 4.5 context. Throws tc::Error for a store the options cannot render.
  StoreStack(const std::vector<const clipmap::Store*>& stores, const RenderOptions& options);

  size_t size() const { return stores_.size(); }
  /// New options for every caster (those a caster fixes at construction, such as the view mode,
  /// need a new stack: render::needsNewCaster).
  void setOptions(const RenderOptions& o);
  const RenderOptions& options() const { return opt_; }
  const clipmap::Store& store(size_t i) const { return *stores_[i]; }
  RayCaster& caster(size_t i) { return *casters_[i]; }
  const Footprint& footprint(size_t i) const { return footprints_[i]; }
  /// The store of the largest footprint (the coarsest at equal size): the overview's, and the
  /// ground under a camera outside every finer store.
  size_t base() const { return base_; }
  /// The finest store whose footprint holds p; base() where none does.
  size_t finestAt(geo::LatLon p) const;
  /// Stores from the finest; each store's holes are the footprints before it in this order.
  const std::vector<size_t>& finestFirst() const { return order_; }

  /// One store's view of the pose: its camera, or why it is not cast this frame.
  struct View {
    std::optional<geo::Camera> cam;
    std::string skipped;  ///< empty when cast
  };
  /// A projected store is cast in its own (flat or curved) frame; it is skipped where the pose
  /// is beyond its CRS (a UTM zone from the other side of the earth) or where that frame would
  /// misplace its far corner by more than half a pixel (the curved frame's arc and drop errors,
  /// rho^3 / 6R^2 and rho^4 / 8R^3): from that far the coarser stores show the ground instead.
  std::vector<View> views(const geo::CameraPose& pose) const;

  /// Settles every cast store (streaming), casts each, and keeps per pixel the nearest hit; the
  /// frame's `store` says whose (255 = a miss). Sky is the base store's.
  Frame render(const geo::CameraPose& pose, std::vector<View>* used = nullptr);

  /// One streamed frame (the viewer): each cast store steps, then the frames are composited on
  /// the GPU (shaders/composite.comp) into colorTexture(). The timing sums the stores'.
  FrameTiming step(const geo::CameraPose& pose);
  /// The last step's image (RGBA8, row 0 = top).
  GLuint colorTexture() const { return color_.get(); }
  /// The last step's hit under pixel (px, py): the store whose it is and its level-0 (col, row)
  /// and height (metres) in that store's grid; false for a miss. Synchronous (the cursor).
  bool probe(const geo::CameraPose& pose, int px, int py, size_t& storeIndex, glm::dvec3& colRowHeight) const;

  /// Heights on one datum, the base store's: a store measured from the other surface (geoid vs
  /// WGS 84 ellipsoid, Manifest::datum) moves by the EGM96 geoid's height at its centre.
  struct VerticalShift {
    bool applied = false;
    double metres = 0;   ///< added to the store's heights (frames' hit heights include it)
    double spreadM = 0;  ///< how far the geoid's height across the store strays from `metres`
  };
  const VerticalShift& verticalShift(size_t i) const { return shifts_[i]; }
  /// Each store's earth model from this pose, for the HUD: "etopo5 globe, olinda curved" (the
  /// store's file name without .tcs; "olinda not cast" where views() leaves it out).
  std::string earthText(const geo::CameraPose& pose) const;
  /// Every store's lowest and highest height on the common datum (the colour map is fitted to them).
  std::pair<double, double> sceneHeights() const { return sceneHeights_; }
  /// "PATH: heights above the ellipsoid, placed on the geoid of BASE: -35.21 m (...)"; "" when none.
  std::string describeShift(size_t i) const;

 private:
  std::vector<const clipmap::Store*> stores_;
  std::vector<Footprint> footprints_;
  std::vector<std::vector<std::string>> layerNames_;  ///< each store's colour layers, listed once (setOptions runs per slider move)
  std::vector<std::unique_ptr<RayCaster>> casters_;
  geo::CameraPose storePose(size_t i, const geo::CameraPose& pose) const;  ///< the pose store i is cast from

  std::vector<VerticalShift> shifts_;
  std::vector<size_t> order_;      ///< finest first
  std::vector<size_t> castOrder_;  ///< the base, then order_ without it
  size_t base_ = 0;
  RenderOptions opt_;
  std::pair<double, double> sceneHeights_{0, 0};
  // step(): the composite (t, owner) and colour images, and its program.
  GlProgram composite_;
  GlTexture depth_, color_;
  int imgW_ = 0, imgH_ = 0;
};

/// The curved frame's placement error (metres) at ground distance rho from the camera's nadir:
/// the arc against the tangent plane (rho^3 / 6R^2) and the parabola against the sphere
/// (rho^4 / 8R^3).
double curvedFrameErrorM(double rhoM, double radiusM);

}  // namespace tc::render
