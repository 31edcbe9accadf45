#pragma once
// The CPU reference's own camera (DESIGN.md "Tests and evidence": written independently of the
// renderer). It places a pinhole in a store's grid from the pose as the user gives it without
// geo::Camera or geo::makeCamera: the direction of true north is found by stepping along the
// meridian through the georeference (no meridian-convergence formula), heading, pitch and roll
// are composed as rotations, and ray generation and projection are its own. A mistake in the
// renderer's camera model therefore shows up as a GPU-vs-reference difference.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geo/Camera.h"
#include "geo/Georef.h"

namespace tc::reference {

struct Pinhole {
  glm::dvec3 eyeGrid{0};  ///< (column, row, z in metres: the altitude, as the boxes' scaled heights)
  /// Unit axes in the local frame (x east, y north, z up, metres).
  glm::dvec3 fwd{0, 1, 0}, right{1, 0, 0}, up{0, 0, 1};
  double tanHalfX = 1, tanHalfY = 1;  ///< half the image plane's width and height at unit distance
  int width = 1, height = 1;
  double metresPerColumn = 1, metresPerRow = 1;

  /// From a pose (degrees, metres above the datum; heading clockwise from true north, pitch < 0
  /// looks down, roll > 0 banks right) and the vertical field of view in degrees.
  static Pinhole fromPose(const geo::Georef& georef, const geo::CameraPose& pose, double fovYDeg, int width,
                          int height);
  /// From a camera's position and axes only (tests place cameras by hand); the field of view,
  /// rays and projection are still this struct's own maths.
  static Pinhole fromAxes(const geo::Camera& cam);

  /// Unit ray through image point (x, y) in pixels (y = 0 the top edge, x + 0.5 a pixel centre),
  /// as grid units per metre travelled: (dcol, drow, dz).
  glm::dvec3 rayGrid(double x, double y) const;
  /// Grid point (col, row, z) to normalised screen coordinates [0,1]^2 (x right, y up); false at
  /// or behind the plane of the eye.
  bool project(glm::dvec3 pGrid, glm::dvec2& screen) const;
};

}  // namespace tc::reference
