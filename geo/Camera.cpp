#include "geo/Camera.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

namespace tc::geo {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

CameraPose parseCameraPose(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {  // "1, 2, 3": spaces beside the commas are fine
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    items.push_back(a == std::string::npos ? "" : item.substr(a, b - a + 1));
  }
  if (!text.empty() && text.back() == ',') items.emplace_back();  // "1,2,3,4,5," has an empty sixth
  if (items.size() != 5 && items.size() != 6)
    throw std::invalid_argument("camera '" + text + "': expected LAT,LON,ALT,HEADING,PITCH[,ROLL] (5 or 6 numbers)");
  static constexpr const char* kNames[] = {"LAT", "LON", "ALT", "HEADING", "PITCH", "ROLL"};
  static constexpr NumberRange kRanges[] = {kLatRange, kLonRange, kAltRange, kHeadingRange, kPitchRange, kRollRange};
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < items.size(); ++i) {
    const std::optional<double> x = parseFinite(items[i]);
    if (!x || !(*x >= kRanges[i].lo && *x <= kRanges[i].hi))
      throw std::invalid_argument("camera '" + text + "': " + kNames[i] + " '" + items[i] + "' is not " +
                                  kRanges[i].describe());
    v[i] = *x;
  }
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

double Camera::tanHalfFovY() const { return std::tan(0.5 * fovYDeg * kDegToRad); }

glm::dvec3 Camera::rayLocal(double px, double py) const {
  const double ty = tanHalfFovY(), tx = ty * aspect();
  const double sx = (2.0 * px / double(width) - 1.0) * tx;
  const double sy = (1.0 - 2.0 * py / double(height)) * ty;
  return glm::normalize(forward + sx * right + sy * up);
}

glm::dvec3 Camera::localToGridDir(glm::dvec3 d) const { return {d.x / metresPerColumn, -d.y / metresPerRow, d.z}; }

bool Camera::projectGrid(glm::dvec3 p, glm::dvec2& screen) const {
  const glm::dvec3 rel{(p.x - posGrid.x) * metresPerColumn, -(p.y - posGrid.y) * metresPerRow, p.z - posGrid.z};
  return projectPinhole(rel, right, up, forward, tanHalfFovY(), aspect(), screen);
}

bool projectPinhole(const glm::dvec3& rel, const glm::dvec3& right, const glm::dvec3& up, const glm::dvec3& forward,
                    double tanHalfFovY, double aspect, glm::dvec2& screen) {
  const double zc = glm::dot(rel, forward);
  if (!(zc > 1e-9)) return false;
  const double ty = tanHalfFovY, tx = ty * aspect;
  screen.x = 0.5 + 0.5 * glm::dot(rel, right) / (zc * tx);
  screen.y = 0.5 + 0.5 * glm::dot(rel, up) / (zc * ty);
  return true;
}

Camera makeCamera(const Georef& georef, const CameraPose& pose, double fovYDeg, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  if (!(fovYDeg > 0 && fovYDeg < 179)) throw std::invalid_argument("fov must be in (0, 179)");
  Camera c;
  const LatLon ll{pose.latDeg, pose.lonDeg};
  const glm::dvec2 g = georef.geoToGrid(ll);
  c.posGrid = {g.x, g.y, pose.altM};
  c.fovYDeg = fovYDeg;
  c.width = width;
  c.height = height;
  c.metresPerColumn = georef.metresPerColumn();
  c.metresPerRow = georef.metresPerRow();
  // Heading on the grid: true heading minus the bearing of grid north.
  const double h = (pose.headingDeg - georef.gridConvergenceDeg(ll)) * kDegToRad;
  const double p = pose.pitchDeg * kDegToRad, r = pose.rollDeg * kDegToRad;
  const glm::dvec3 f{std::sin(h) * std::cos(p), std::cos(h) * std::cos(p), std::sin(p)};
  const glm::dvec3 rt{std::cos(h), -std::sin(h), 0.0};
  const glm::dvec3 u = glm::cross(rt, f);
  c.forward = f;
  c.right = std::cos(r) * rt - std::sin(r) * u;
  c.up = std::sin(r) * rt + std::cos(r) * u;
  return c;
}

}  // namespace tc::geo
