#pragma once
// Pinhole camera placed in a store's projected local frame from a geographic pose.
// Double precision on the host; the GPU receives floats relative to the camera.

#include <string>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "geo/Georef.h"
#include "geo/Number.h"

namespace tc::geo {

/// A pose as the user gives it: degrees and metres above the height datum of the data.
/// Heading is clockwise from true north, pitch from the horizontal (negative looks down),
/// roll positive banks to the right.
struct CameraPose {
  double latDeg = 0, lonDeg = 0, altM = 0;
  double headingDeg = 0, pitchDeg = 0, rollDeg = 0;
};

/// What a typed pose's numbers may be (--camera, --heading, --pitch, the viewer's `camera`): the
/// altitude from below the Dead Sea's floor to far beyond the Moon (--range's 1e9 m).
inline constexpr NumberRange kLatRange{-90, 90, "deg"}, kLonRange{-360, 360, "deg"}, kAltRange{-1e5, 1e9, "m"},
    kHeadingRange{-360, 360, "deg"}, kPitchRange{-90, 90, "deg"}, kRollRange{-360, 360, "deg"};

/// Parses "LAT,LON,ALT,HEADING,PITCH[,ROLL]", each number strict (geo/Number.h) and within the
/// ranges above; throws std::invalid_argument "camera 'TEXT': ALT 'X' is not a number in ...".
CameraPose parseCameraPose(const std::string& text);

/// The camera in the local frame of one store. posGrid is (column, row, height in metres);
/// right/up/forward are unit vectors in the local frame (x east, y north, z up).
struct Camera {
  glm::dvec3 posGrid{0};
  glm::dvec3 right{1, 0, 0}, up{0, 0, 1}, forward{0, 1, 0};
  double fovYDeg = 45;
  int width = 1, height = 1;
  double metresPerColumn = 1, metresPerRow = 1;

  double tanHalfFovY() const;
  double aspect() const { return double(width) / double(height); }
  /// Unit direction in the local frame through pixel (px, py); py = 0 is the top image row,
  /// (px + 0.5, py + 0.5) the pixel centre.
  glm::dvec3 rayLocal(double px, double py) const;
  /// The same direction in grid units per metre travelled: (dcol, drow, dz).
  glm::dvec3 localToGridDir(glm::dvec3 dLocal) const;
  /// Projects a grid-space point (col, row, z metres) to normalised screen coordinates in
  /// [0,1]^2 (x right, y up). Returns false if the point is at or behind the camera plane.
  bool projectGrid(glm::dvec3 pGrid, glm::dvec2& screen) const;
};

/// A pinhole's projection of a camera-relative vector `rel` (any metric frame, the axes' frame)
/// to normalised screen coordinates [0,1]^2 (x right, y up); false at or behind the camera
/// plane. Shared by Camera (the local frame) and GlobeCamera (ECEF).
bool projectPinhole(const glm::dvec3& rel, const glm::dvec3& right, const glm::dvec3& up, const glm::dvec3& forward,
                    double tanHalfFovY, double aspect, glm::dvec2& screen);

/// Places a pose in the frame of georef. Grid north differs from true north in UTM; the heading
/// is corrected by the meridian convergence.
Camera makeCamera(const Georef& georef, const CameraPose& pose, double fovYDeg, int width, int height);

}  // namespace tc::geo
