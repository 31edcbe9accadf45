#include "app/viewer/ViewerModel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>

#include "app/render/CameraGround.h"
#include "app/render/GlobeFrame.h"
#include "app/render/FrameFurniture.h"
#include "app/render/ImageFiles.h"
#include "app/render/Sidecar.h"
#include "geo/Error.h"
#include "geo/Globe.h"

namespace tc::viewer {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// What a RayCaster fixes at construction: which colour layers it opened (for the modes that
/// show them; their opacity and on/off are setOptions()'), in what order, and the OCIO display
/// transform (compiled into the shader). `open`: the layers the caster has open now.
bool needsNewCaster(const render::RenderOptions& a, const render::RenderOptions& b,
                    const std::vector<render::LayerChoice>& open) {
  const render::DisplayOptions &da = a.display, &db = b.display;
  if (a.mode != b.mode || da.config != db.config || da.display != db.display || da.view != db.view ||
      da.input != db.input)
    return true;
  if (!render::needsColorLayer(b.mode) || b.layers == a.layers) return false;
  if (b.layers.empty()) return true;  // back to the store's own stack
  // The same names in the same order as the stack open (named before, or the store's own).
  const std::vector<render::LayerChoice>& was = a.layers.empty() ? open : a.layers;
  if (b.layers.size() != was.size()) return true;
  for (size_t i = 0; i < was.size(); ++i)
    if (b.layers[i].name != was[i].name) return true;
  return false;
}

/// "unknown option 'NAME'; did you mean NEAREST?" among the options of `scope`.
Error unknownOption(std::string_view name, unsigned scope) {
  const std::string near = render::nearestOption(name, scope);
  return Error("unknown option '" + std::string(name) + "'" + (near.empty() ? "" : "; did you mean " + near + "?"));
}

}  // namespace

ViewerModel::ViewerModel(const clipmap::Store& store, render::RenderOptions options,
                         std::vector<const clipmap::Store*> more)
    : store_(store), georef_(store.georef()), ro_(std::move(options)), more_(std::move(more)) {
  ro_.streaming = true;
  render::validateForStores(ro_, storePaths());
  for (const clipmap::Store* s : stores()) footprints_.push_back(render::footprintOf(*s));
}

std::vector<const clipmap::Store*> ViewerModel::stores() const {
  std::vector<const clipmap::Store*> all{&store_};
  all.insert(all.end(), more_.begin(), more_.end());
  return all;
}

std::vector<std::string> ViewerModel::storePaths() const {
  std::vector<std::string> p;
  for (const clipmap::Store* s : stores()) p.push_back(s->path());
  return p;
}

const clipmap::Store& ViewerModel::groundStore(const geo::LatLon& ll) const {
  if (more_.empty()) return store_;
  const int i = render::finestFootprintAt(footprints_, ll);
  return i <= 0 ? store_ : *more_[size_t(i - 1)];
}

ViewerModel::~ViewerModel() {
  if (record_) {  // quit while recording: the flight so far is kept, as it was recorded
    try {
      record_->commit();
    } catch (const Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
    }
  }
}

void ViewerModel::startRendering() {
  if (more_.empty())
    caster_ = std::make_unique<render::RayCaster>(store_, ro_);
  else
    stack_ = std::make_unique<render::StoreStack>(stores(), ro_);
}

void ViewerModel::setOption(std::string_view name, const std::string& value) {
  const render::OptionSpec* s = render::findOption(name);
  if (!s) throw unknownOption(name, render::kScript);
  if (!(s->scope & render::kScript))
    throw Error(std::string("--") + s->name + ": not settable in the viewer (give it on the command line)");
  render::RenderOptions o = ro_;
  s->apply(o, value);  // the options model's one-line error for a bad value
  render::validateForStores(o, storePaths());  // a colour layer no store has is refused now, not at the next mode
  render::placemarksOf(o);                     // a placemark file that is no vector file of points: refused now
  applyOptions(o, s->name);
}

void ViewerModel::applyOptions(const render::RenderOptions& o, std::string_view changed) {
  if (stack_) {
    try {
      if (needsNewCaster(ro_, o, stack_->caster(0).colorLayers()))
        stack_ = std::make_unique<render::StoreStack>(stores(), o);  // the old one stays until this succeeds
      else
        stack_->setOptions(o);
      ro_ = o;
    } catch (const std::exception& e) {
      stack_->setOptions(ro_);
      const std::string flag = "--" + std::string(changed);
      const std::string what = e.what();
      throw Error(what.find(flag) == std::string::npos ? flag + ": " + what : what);
    }
    return;
  }
  if (!caster_) {
    ro_ = o;
    return;
  }
  try {
    if (needsNewCaster(ro_, o, caster_->colorLayers())) {
      caster_ = std::make_unique<render::RayCaster>(store_, o);  // the old one stays until this succeeds
    } else {
      caster_->setOptions(o);  // a colour map that cannot be read throws here
    }
    ro_ = o;
  } catch (const std::exception& e) {
    caster_->setOptions(ro_);  // as it was (a failed colour map left the caster half changed)
    const std::string flag = "--" + std::string(changed);
    const std::string what = e.what();
    throw Error(what.find(flag) == std::string::npos ? flag + ": " + what : what);
  }
}

std::string ViewerModel::option(std::string_view name) const {
  if (!render::findOption(name)) throw unknownOption(name, render::kCli | render::kScript);
  return render::optionValue(ro_, name);
}

void ViewerModel::resize(int width, int height) {
  const bool changed = ro_.width != std::max(width, 1) || ro_.height != std::max(height, 1);
  ro_.width = std::max(width, 1);
  ro_.height = std::max(height, 1);
  if (stack_ && changed) stack_->setOptions(ro_);
}

geo::Camera ViewerModel::camera() const { return geo::makeCamera(georef_, pose_, ro_.fovDeg, ro_.width, ro_.height); }

bool ViewerModel::onGlobe() const { return render::castOnGlobe(ro_, georef_); }

void ViewerModel::overview() { pose_ = render::overviewPose(store_, ro_); }

void ViewerModel::home(bool animate) { moveTo(render::overviewPose(store_, ro_), animate); }

void ViewerModel::moveTo(const geo::CameraPose& target, bool animate) {
  playback_.reset();
  if (animate) {
    anim_.emplace(pose_, target);  // along the geodesic with an altitude arc
    animT_ = 0;
  } else {
    anim_.reset();
    pose_ = target;
    keepAboveGround();
  }
}

double ViewerModel::groundAt(const geo::LatLon& ll) const { return groundStore(ll).groundHeight(ll); }

double ViewerModel::clampAltitude() {
  // Never beyond goto's farthest range either: flying up grows 0.8 x AGL a second, which a long
  // `fly` (or held key) would take past any double to inf and the pose to NaN.
  pose_.altM = std::min(pose_.altM, kMaxAltitudeM);
  const geo::LatLon ll{pose_.latDeg, pose_.lonDeg};
  const clipmap::Store& under = groundStore(ll);
  const double groundM = under.groundHeight(ll);  // render::lowestAltitudeM, the height kept
  pose_.altM = std::max(pose_.altM, groundM * ro_.heightScale + render::groundClearanceM(under.georef()));
  return groundM;
}

std::string ViewerModel::placeCamera(const geo::CameraPose& p) {
  geo::CameraPose q = p;
  geo::makeCamera(georef_, q, ro_.fovDeg, ro_.width, ro_.height);  // beyond a UTM store's frame: its tc::Error
  const std::string lifted = render::liftAboveGround(groundStore({q.latDeg, q.lonDeg}), q, ro_.heightScale);
  pose_ = q;
  return lifted;
}

void ViewerModel::gotoText(const std::string& text, double rangeM, bool animate, std::optional<double> headingDeg,
                           double pitchDeg) {
  if (!(rangeM >= geo::kGotoRange.lo && rangeM <= geo::kGotoRange.hi))
    throw Error("goto: the range must be " + geo::kGotoRange.describe());
  const geo::LatLon place = geo::parseGoto(text);
  const geo::CameraPose target = render::gotoPose(groundStore(place), place, rangeM,
                                                  headingDeg.value_or(pose_.headingDeg), pitchDeg, ro_, "goto");
  moveTo(target, animate);
}

void ViewerModel::flySteps(long steps, double dt, double fwd, double right, double up, double boost) {
  if (steps <= 0) return;
  double groundM = groundAt({pose_.latDeg, pose_.lonDeg});
  if (onGlobe()) {
    // Along the geodesic (GeographicLib) in the direction of travel, the heading carried with it:
    // straight ahead follows a great circle, over the poles and across the antimeridian too. The
    // course stays at the same angle to the carried heading, so the frames walk one geodesic: one
    // line, positions along it (a fresh line every 2,000 km, or every frame when a frame goes
    // farther, as high up; GeographicLib's Direct each frame gives the same course).
    const double turn = std::atan2(right, fwd) / kDeg;  // the course from the heading
    const double across = std::hypot(fwd, right);
    constexpr double kLineM = 2e6;
    std::optional<GeographicLib::GeodesicLine> line;
    double along = 0;
    for (long i = 0; i < steps; ++i) {
      const double agl = std::max(5.0, pose_.altM - groundM * ro_.heightScale);
      const double v = 0.8 * agl * boost * dt;  // metres this frame
      const double dist = v * across;
      if (dist > 0) {
        if (!line || along > kLineM) {
          line.emplace(GeographicLib::Geodesic::WGS84(), pose_.latDeg, pose_.lonDeg, pose_.headingDeg + turn,
                       GeographicLib::Geodesic::LATITUDE | GeographicLib::Geodesic::LONGITUDE |
                           GeographicLib::Geodesic::AZIMUTH | GeographicLib::Geodesic::DISTANCE_IN);
          along = 0;
        }
        along += dist;
        double lat = 0, lon = 0, azi2 = 0;
        line->Position(along, lat, lon, azi2);
        pose_.latDeg = lat;
        pose_.lonDeg = std::remainder(lon, 360.0);
        pose_.headingDeg = std::remainder(azi2 - turn, 360.0);
      }
      pose_.altM += v * up;
      groundM = clampAltitude();
    }
    return;
  }
  for (long i = 0; i < steps; ++i) {
    const double agl = std::max(5.0, pose_.altM - groundM * ro_.heightScale);
    const double v = 0.8 * agl * boost * dt;  // metres this frame
    const double h = pose_.headingDeg * kDeg;
    const double de = v * (fwd * std::sin(h) + right * std::cos(h)), dn = v * (fwd * std::cos(h) - right * std::sin(h));
    const geo::Camera c = camera();
    const glm::dvec2 g{c.posGrid.x + de / georef_.metresPerColumn(), c.posGrid.y - dn / georef_.metresPerRow()};
    try {
      const geo::LatLon ll = georef_.gridToGeo(g);
      pose_.latDeg = ll.latDeg;
      pose_.lonDeg = ll.lonDeg;
    } catch (const Error&) {  // the edge of a UTM store's frame (35 degrees from its meridian): stay there
    }
    pose_.altM += v * up;
    groundM = clampAltitude();
  }
}

void ViewerModel::look(double dHeadingDeg, double dPitchDeg) {
  pose_.headingDeg += dHeadingDeg;
  pose_.pitchDeg = std::clamp(pose_.pitchDeg + dPitchDeg, -89.0, 89.0);
}

bool ViewerModel::probe(double px, double py, glm::dvec3& colRowHeight) const {
  if (stack_) {
    // The stack's hit is in its store's grid: through lat/lon into this store's.
    size_t i = 0;
    glm::dvec3 h;
    if (!stack_->probe(pose_, int(px), int(py), i, h)) return false;
    if (i == 0) {
      colRowHeight = h;
      return true;
    }
    try {
      const glm::dvec2 g = georef_.geoToGrid(stack_->store(i).georef().gridToGeo({h.x, h.y}));
      colRowHeight = {g.x, g.y, h.z};
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  return caster_ && caster_->probe(camera(), int(px), int(py), colRowHeight);
}

bool ViewerModel::zoomTowards(double px, double py, double factor) {
  glm::dvec3 hit;
  if (!probe(px, py, hit)) return false;
  const glm::dvec3 target{hit.x, hit.y, hit.z * ro_.heightScale};
  if (onGlobe()) {
    // In ECEF along the line to the point, the camera's axes kept: the point stays under the
    // cursor (the local heading and pitch change with the place; geo::poseFromGlobe).
    const geo::GlobeCamera c = geo::makeGlobeCamera(pose_, ro_.fovDeg, ro_.width, ro_.height);
    const geo::LatLon ll = georef_.gridToGeo({target.x, target.y});
    const glm::dvec3 t = geo::ecefFromGeodetic(ll.latDeg, ll.lonDeg, target.z);
    pose_ = geo::poseFromGlobe(t + (c.posEcef - t) * factor, c.forward, c.up);
    keepAboveGround();
    return true;
  }
  const glm::dvec3 cam = camera().posGrid;
  const glm::dvec3 p = target + (cam - target) * factor;  // along the line to the point (grid space)
  const geo::LatLon ll = georef_.gridToGeo({p.x, p.y});
  pose_.latDeg = ll.latDeg;
  pose_.lonDeg = ll.lonDeg;
  pose_.altM = p.z;
  keepAboveGround();
  return true;
}

bool ViewerModel::pickPivot(double px, double py) {
  glm::dvec3 hit;
  if (!probe(px, py, hit)) return false;
  pivot_ = {hit.x, hit.y, hit.z * ro_.heightScale};
  return true;
}

void ViewerModel::orbit(double dYawDeg, double dPitchDeg) {
  if (onGlobe()) {
    // The line of sight's heading and pitch at the pivot (its ENU basis), turned; the camera put
    // back on it at the same distance (geo::lookAtGlobe).
    const geo::LatLon ll = georef_.gridToGeo({pivot_.x, pivot_.y});
    const glm::dvec3 p = geo::ecefFromGeodetic(ll.latDeg, ll.lonDeg, pivot_.z);
    const glm::dvec3 d = p - geo::ecefFromGeodetic(pose_.latDeg, pose_.lonDeg, pose_.altM);
    const double r = glm::length(d);
    if (!(r > 0)) return;
    const geo::EnuBasis b = geo::enuBasis(ll.latDeg, ll.lonDeg);
    const double de = glm::dot(d, b.east), dn = glm::dot(d, b.north), du = glm::dot(d, b.up);
    const double heading = std::atan2(de, dn) / kDeg + dYawDeg;
    const double pitch = std::clamp(std::atan2(du, std::hypot(de, dn)) / kDeg + dPitchDeg, -89.0, -2.0);
    pose_ = geo::lookAtGlobe({ll.latDeg, ll.lonDeg, pivot_.z}, r, heading, pitch);
    keepAboveGround();
    return;
  }
  // Rotate the camera about the pivot (grid space, metres in the local frame).
  const geo::Camera c = camera();
  const glm::dvec3 rel{(c.posGrid.x - pivot_.x) * georef_.metresPerColumn(),
                       -(c.posGrid.y - pivot_.y) * georef_.metresPerRow(), c.posGrid.z - pivot_.z};
  const double r = glm::length(rel);
  if (!(r > 0)) return;
  const double pitch = std::clamp(pose_.pitchDeg + dPitchDeg, -89.0, -2.0), heading = pose_.headingDeg + dYawDeg;
  pose_ = geo::lookAtPose(georef_, pivot_, r, heading, pitch);
  keepAboveGround();
}

void ViewerModel::advance(double dt) {
  if (anim_) {
    animT_ += dt;
    pose_ = anim_->at(animT_);
    if (animT_ >= anim_->duration()) anim_.reset();
  }
  if (playback_) {
    playT_ += dt;
    pose_ = playback_->at(playback_->startTime() + playT_);
    if (playT_ >= playback_->duration()) playback_.reset();
  }
  if (record_) {
    try {
      record_->write(geo::Flight::csvRow(recordT_, pose_));
    } catch (const Error& e) {  // e.g. the disk is full: the recording stops, its temporary is gone
      std::fprintf(stderr, "%s (recording stopped, nothing written)\n", e.what());
      record_.reset();
    }
    recordT_ += dt;
  }
}

bool ViewerModel::toggleRecording(const std::string& path) {
  if (record_) {
    const std::unique_ptr<geo::AtomicFile> f = std::move(record_);
    f->commit();  // tc::Error naming the file if it cannot be completed
    return false;
  }
  auto f = std::make_unique<geo::AtomicFile>(path);
  f->write("# recorded by terracast view on " + store_.path() + "\n" + geo::Flight::csvHeader());
  record_ = std::move(f);
  recordPath_ = path;
  recordT_ = 0;
  return true;
}

void ViewerModel::play(const std::string& path) {
  playback_ = geo::Flight::load(path);
  playT_ = 0;
  anim_.reset();
}

void ViewerModel::screenshot(const std::string& png) {
  if (stack_) {
    render::Frame f = stack_->render(pose_);
    std::vector<const clipmap::Store*> drawn;  // in the stack's order (frame.store's indices)
    for (size_t i = 0; i < stack_->size(); ++i) drawn.push_back(&stack_->store(i));
    render::drawFurniture(f, drawn, pose_, ro_, stack_->sceneHeights());  // as render --from-json draws it
    render::writeDisplayImage(png, f);
    std::vector<std::string> paths;
    for (const clipmap::Store* st : stores()) paths.push_back(st->path());
    render::writeSidecar(png + ".json", paths, pose_, ro_);
    return;
  }
  if (!caster_) throw Error("screenshot: nothing is rendered yet");
  render::Frame f = caster_->render(camera());
  render::drawFurniture(f, {&store_}, pose_, ro_);
  render::writeDisplayImage(png, f);
  render::writeSidecar(png + ".json", store_.path(), pose_, ro_);
}

void ViewerModel::measureAdd(const geo::LatLon& ll) {
  const std::vector<const clipmap::Store*> shown = stores();
  if (std::none_of(shown.begin(), shown.end(), [&](const clipmap::Store* st) { return st->holds(ll); })) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6f, %.6f", ll.latDeg, ll.lonDeg);
    throw Error(std::string("measure: ") + b + " is on no store shown");
  }
  measurePlaces_.push_back(ll);
  remeasure();
}

bool ViewerModel::measurePick(double px, double py) {
  glm::dvec3 hit;
  if (!probe(px, py, hit)) return false;
  measureAdd(georef_.gridToGeo({hit.x, hit.y}));
  return true;
}

void ViewerModel::measureUndo() {
  if (!measurePlaces_.empty()) measurePlaces_.pop_back();
  remeasure();
}

void ViewerModel::measureClear() {
  measurePlaces_.clear();
  remeasure();
}

void ViewerModel::remeasure() {
  // The finest store under every place alike (a city store for a path inside it), else the first.
  const clipmap::Store* st = &store_;
  if (!measurePlaces_.empty()) {
    const int i = render::finestFootprintAt(footprints_, measurePlaces_[0]);
    bool same = true;
    for (const geo::LatLon& ll : measurePlaces_) same = same && render::finestFootprintAt(footprints_, ll) == i;
    if (same && i > 0) st = more_[size_t(i - 1)];
  }
  std::unique_ptr<measure::GroundModel>& g = measureGround_[st];
  if (!g) g = std::make_unique<measure::GroundModel>(*st, false, measure::GroundModel::Load::Tiles);
  measurement_ = measure::measurePath(*g, measurePlaces_);
}

std::string ViewerModel::measureSummary() const {
  const measure::PathMeasure& m = measurement_;
  const auto length = [](double v) {
    char b[48];
    if (v < 10000)
      std::snprintf(b, sizeof b, "%.1f m", v);
    else
      std::snprintf(b, sizeof b, "%.3f km", v / 1000);
    return std::string(b);
  };
  char b[256];
  if (measurePlaces_.empty()) return "measure: no places (click the ground with the measuring tool, or measure PLACE)";
  if (m.legs.empty()) {
    std::snprintf(b, sizeof b, "measure: 1 place, %.6f, %.6f", measurePlaces_[0].latDeg, measurePlaces_[0].lonDeg);
    return b;
  }
  const double dh = m.legs.back().toHeightM - m.legs.front().fromHeightM;
  std::snprintf(b, sizeof b, "measure: %zu places, %s along the geodesic, %s along the ground, height %+.1f m",
                measurePlaces_.size(), length(m.geodesicM).c_str(), length(m.surfaceM).c_str(), dh);
  return b;
}

}  // namespace tc::viewer
