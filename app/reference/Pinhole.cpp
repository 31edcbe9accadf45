#include "app/reference/Pinhole.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace tc::reference {

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

/// v turned by `angle` (radians, right-handed) about the unit axis a (Rodrigues' formula).
glm::dvec3 rotate(glm::dvec3 v, glm::dvec3 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(a, v) * s + a * glm::dot(a, v) * (1.0 - c);
}

/// The local-frame direction (x east, y north) of a grid step (dcol, drow).
glm::dvec2 localOf(const geo::Georef& g, glm::dvec2 dGrid) {
  return {dGrid.x * g.metresPerColumn(), -dGrid.y * g.metresPerRow()};
}

}  // namespace

Pinhole Pinhole::fromPose(const geo::Georef& g, const geo::CameraPose& pose, double fovYDeg, int width, int height) {
  Pinhole p;
  const glm::dvec2 eye = g.geoToGrid({pose.latDeg, pose.lonDeg});
  p.eyeGrid = {eye.x, eye.y, pose.altM};
  // True north in the grid: a short step along the meridian (central where both sides exist).
  // 1e-5 degrees is about a metre: the chord's error against the tangent is of order 1e-10.
  const double step = 1e-5;
  const double latN = std::min(pose.latDeg + step, 90.0), latS = std::max(pose.latDeg - step, -90.0);
  const glm::dvec2 n = glm::normalize(localOf(g, g.geoToGrid({latN, pose.lonDeg}) - g.geoToGrid({latS, pose.lonDeg})));
  const glm::dvec3 north{n.x, n.y, 0.0}, zUp{0, 0, 1};
  // Heading turns clockwise seen from above (about -z), pitch about the level right axis, roll
  // about the optical axis.
  const glm::dvec3 level = rotate(north, -zUp, pose.headingDeg * kRad);
  const glm::dvec3 right0 = rotate(level, -zUp, 90.0 * kRad);
  p.fwd = rotate(level, right0, pose.pitchDeg * kRad);
  const glm::dvec3 up0 = rotate(zUp, right0, pose.pitchDeg * kRad);
  p.right = rotate(right0, p.fwd, pose.rollDeg * kRad);
  p.up = rotate(up0, p.fwd, pose.rollDeg * kRad);
  p.tanHalfY = std::tan(fovYDeg * kRad / 2.0);
  p.tanHalfX = p.tanHalfY * double(width) / double(height);
  p.width = width;
  p.height = height;
  p.metresPerColumn = g.metresPerColumn();
  p.metresPerRow = g.metresPerRow();
  return p;
}

Pinhole Pinhole::fromAxes(const geo::Camera& cam) {
  Pinhole p;
  p.eyeGrid = cam.posGrid;
  p.fwd = cam.forward;
  p.right = cam.right;
  p.up = cam.up;
  p.tanHalfY = std::tan(cam.fovYDeg * kRad / 2.0);
  p.tanHalfX = p.tanHalfY * double(cam.width) / double(cam.height);
  p.width = cam.width;
  p.height = cam.height;
  p.metresPerColumn = cam.metresPerColumn;
  p.metresPerRow = cam.metresPerRow;
  return p;
}

glm::dvec3 Pinhole::rayGrid(double x, double y) const {
  // The image plane at unit distance spans [-tanHalfX, tanHalfX] x [-tanHalfY, tanHalfY].
  const double u = (x / double(width) * 2.0 - 1.0) * tanHalfX;
  const double v = (1.0 - y / double(height) * 2.0) * tanHalfY;
  const glm::dvec3 d = glm::normalize(fwd + u * right + v * up);
  return {d.x / metresPerColumn, -d.y / metresPerRow, d.z};
}

bool Pinhole::project(glm::dvec3 pGrid, glm::dvec2& screen) const {
  const glm::dvec3 rel{(pGrid.x - eyeGrid.x) * metresPerColumn, (eyeGrid.y - pGrid.y) * metresPerRow,
                       pGrid.z - eyeGrid.z};
  const double depth = glm::dot(rel, fwd);
  if (!(depth > 1e-9)) return false;
  screen = {0.5 + 0.5 * glm::dot(rel, right) / (depth * tanHalfX), 0.5 + 0.5 * glm::dot(rel, up) / (depth * tanHalfY)};
  return true;
}

}  // namespace tc::reference
