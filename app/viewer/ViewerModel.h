#pragma once
// The viewer's model (issue 10): the camera pose, the render options and the navigation — fly,
// zoom towards a point, orbit a pivot, look, goto and its animation, keep above the ground, flight
// recording and playback, screenshots. No window, no HUD: the window loop (ViewCommand.cpp), the
// HUD (Hud.h) and the script interpreter (Script.h) all drive this. Its only GL is through
// render::RayCaster, so every method that renders or probes runs on the GL thread; without a
// caster (before startRendering) the options and the pose still work, and probing finds nothing.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "app/measure/Profile.h"
#include "app/render/RayCaster.h"
#include "app/render/RenderOptions.h"
#include "app/render/StoreStack.h"
#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Camera.h"
#include "geo/Flight.h"
#include "geo/Goto.h"

namespace tc::viewer {

class ViewerModel {
 public:
  static constexpr double kGotoRangeM = 2000;  ///< goto's distance from the target unless given
  static constexpr double kMaxAltitudeM = 1e9;  ///< the highest the navigation goes (goto's farthest range)

  /// `options` as the command line gave them, checked against the store (render::validateFor: a
  /// mode that needs a colour layer the store lacks is a tc::Error now, not a sidecar that lies
  /// later); the viewer always streams.
  /// `more`: further stores cast with `store` on one globe (render::StoreStack; `store` the
  /// largest, whose frame the navigation and the cursor use).
  ViewerModel(const clipmap::Store& store, render::RenderOptions options, std::vector<const clipmap::Store*> more = {});
  ~ViewerModel();
  ViewerModel(const ViewerModel&) = delete;
  ViewerModel& operator=(const ViewerModel&) = delete;

  /// Makes the ray caster (a current GL 4.5 context needed); stopRendering releases it (before
  /// the context goes).
  void startRendering();
  void stopRendering() {
    caster_.reset();
    stack_.reset();
  }
  /// The caster of `store` (with several stores: the stack's caster of it).
  render::RayCaster* caster() { return stack_ ? &stack_->caster(0) : caster_.get(); }
  /// Several stores: the stack that casts them (null for one store).
  render::StoreStack* stack() { return stack_.get(); }
  /// Every store shown: `store` first.
  std::vector<const clipmap::Store*> stores() const;
  std::vector<std::string> storePaths() const;  ///< stores()' paths

  const clipmap::Store& store() const { return store_; }
  const geo::Georef& georef() const { return georef_; }
  const render::RenderOptions& options() const { return ro_; }

  /// Sets one option by its table name (scope kScript), validated by the options model: a bad
  /// value or an unknown name throws its one-line tc::Error and changes nothing. Options that the
  /// caster fixes at construction (view mode, colour layer, OCIO) make a new caster; a caster that
  /// cannot be made (no such colour layer, OCIO config) is an error naming the option, and the
  /// options and caster stay as they were.
  void setOption(std::string_view name, const std::string& value);
  /// The canonical text of any option's value (the table's get; `size` is the window's).
  std::string option(std::string_view name) const;
  /// The window's framebuffer size in pixels (what the camera and screenshots use).
  void resize(int width, int height);

  // --- The camera.
  const geo::CameraPose& pose() const { return pose_; }
  void setPose(const geo::CameraPose& p) { pose_ = p; }
  /// A pose the user typed (--camera, the script's `camera`): set, and lifted above the ground
  /// when it is below it (render::liftAboveGround, as `render` does); the message saying so,
  /// empty when the pose was left as it was.
  std::string placeCamera(const geo::CameraPose& p);
  geo::Camera camera() const;
  /// What the store shows first (render::overviewPose): the whole globe for a global store on
  /// the globe, else straight down over the store's centre, high enough to see all of it.
  void overview();
  /// Back to the overview (the key O, the script's `home`): flown there along the geodesic when
  /// `animate`, else at once.
  void home(bool animate);
  /// Navigation on the globe (render::earthFor: --earth, auto for a geographic store): fly along
  /// geodesics, zoom and orbit in ECEF; else in the store's flat frame.
  bool onGlobe() const;
  /// Ground height (metres, unscaled) under a lat/lon; the data's minimum outside or for nodata.
  double groundAt(const geo::LatLon& ll) const;
  /// Never below the surface: at least 2 m (or 5 % of a cell on coarse grids) above it, scaled
  /// (render::lowestAltitudeM); never above kMaxAltitudeM.
  void keepAboveGround() { clampAltitude(); }

  // --- Navigation. Angles in degrees, distances in metres, pixels from the top left.
  /// Puts a typed position (decimal, DMS, UTM, MGRS) on the screen centre, `rangeM` metres away
  /// (within geo::kGotoRange, else tc::Error), looking with `headingDeg` and `pitchDeg`; `animate`
  /// flies there along the geodesic (advance() moves it).
  void gotoText(const std::string& text, double rangeM, bool animate, std::optional<double> headingDeg = {},
                double pitchDeg = -45);
  /// Keyboard flight in the local frame: forward/right along the ground, up; speed by height
  /// above the ground (0.8 x AGL per second, times `boost`).
  void fly(double dt, double fwd, double right, double up, double boost) { flySteps(1, dt, fwd, right, up, boost); }
  /// `steps` such frames of `dt` seconds each with the same keys held (the script's `fly`). On
  /// the globe the straight course is one geodesic: followed along one GeographicLib line, each
  /// frame's ground read once.
  void flySteps(long steps, double dt, double fwd, double right, double up, double boost);
  /// Mouse look: turns the heading and pitch (pitch kept within +-89).
  void look(double dHeadingDeg, double dPitchDeg);
  /// Moves along the line to the point under pixel (px, py) to `factor` times its distance;
  /// false (nothing moved) when the pixel shows no terrain.
  bool zoomTowards(double px, double py, double factor);
  /// The pivot for orbit(): the point under pixel (px, py); false for a miss.
  bool pickPivot(double px, double py);
  /// Turns the camera about the pivot (pitch kept within -89..-2), the distance unchanged.
  void orbit(double dYawDeg, double dPitchDeg);
  /// The last frame's hit under pixel (px, py): level-0 col, row and height in metres (unscaled).
  bool probe(double px, double py, glm::dvec3& colRowHeight) const;

  // --- Time: per frame, the goto animation, a flight being played, the recording.
  void advance(double dt);
  bool animating() const { return anim_.has_value() || playback_.has_value(); }
  /// Starts recording the flight to `path` (the flight CSV format), or stops a recording; true
  /// when recording now.
  bool toggleRecording(const std::string& path);
  bool recording() const { return record_ != nullptr; }
  const std::string& recordPath() const { return recordPath_; }
  /// Plays a flight file (tc::Error if it cannot be read).
  void play(const std::string& path);

  // --- Measuring (issue 16): a path of picked places; its length along the geodesics
  // (GeographicLib) and along the ground (level 0, a sample per cell, as `terracast profile`),
  // on the finest store that holds every place (read a tile at a time).
  /// Adds a place (tc::Error if no store shown holds it).
  void measureAdd(const geo::LatLon& ll);
  /// Adds the place under pixel (px, py); false (nothing added) when the pixel shows no terrain.
  bool measurePick(double px, double py);
  void measureUndo();  ///< the last place off
  void measureClear();
  const std::vector<geo::LatLon>& measurePlaces() const { return measurePlaces_; }
  /// The path's legs and lengths (recomputed when the places change).
  const measure::PathMeasure& measurement() const { return measurement_; }
  /// One line: places, lengths (geodesic, along the ground), the height change end to end.
  std::string measureSummary() const;

  /// The current view rendered (settled by the caster) to `png`, with a JSON sidecar beside it
  /// (`png`.json: store, camera, every option) that `terracast render --from-json` reproduces.
  void screenshot(const std::string& png);

 private:
  void applyOptions(const render::RenderOptions& o, std::string_view changed);
  /// The store whose ground is under ll: the finest there (with several stores), else `store`.
  const clipmap::Store& groundStore(const geo::LatLon& ll) const;
  /// To `target`: animated (the goto path) or at once, kept above the ground.
  void moveTo(const geo::CameraPose& target, bool animate);
  /// keepAboveGround(); returns the ground height (metres, unscaled) it read under the camera.
  double clampAltitude();

  const clipmap::Store& store_;
  geo::Georef georef_;
  render::RenderOptions ro_;
  std::unique_ptr<render::RayCaster> caster_;
  std::vector<const clipmap::Store*> more_;
  std::vector<render::Footprint> footprints_;  ///< of stores(), in that order
  std::unique_ptr<render::StoreStack> stack_;  ///< with more_: instead of caster_
  geo::CameraPose pose_;
  glm::dvec3 pivot_{0};
  std::optional<geo::GotoPath> anim_;  // an animated goto in progress
  double animT_ = 0;
  std::unique_ptr<geo::AtomicFile> record_;  // one row per frame; appears under its name when stopped
  std::string recordPath_;
  double recordT_ = 0;
  std::optional<geo::Flight> playback_;
  double playT_ = 0;
  std::vector<geo::LatLon> measurePlaces_;
  measure::PathMeasure measurement_;
  std::map<const clipmap::Store*, std::unique_ptr<measure::GroundModel>> measureGround_;  // by store, tiles kept
  void remeasure();
};

}  // namespace tc::viewer
