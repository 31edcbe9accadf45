#pragma once
// Camera flights: keyframes from a CSV file (t,lat,lon,alt,heading,pitch,roll; seconds,
// degrees, metres; a header line and # comments allowed), sampled at any time by interpolation.

#include <iosfwd>
#include <string>
#include <vector>

#include "geo/Camera.h"

namespace tc::geo {

struct Keyframe {
  double t = 0;
  CameraPose pose;
};

class Flight {
 public:
  /// Throws tc::Error "FILE: line N: problem" (missing file, bad numbers, t not increasing,
  /// fewer than two keyframes, latitude or pitch out of range).
  static Flight load(const std::string& path);
  /// load's parser on an open stream; `path` names it in messages.
  static Flight parse(std::istream& in, const std::string& path);
  static Flight fromKeyframes(std::vector<Keyframe> k, const std::string& name = "flight");

  double duration() const { return keys_.back().t - keys_.front().t; }
  double startTime() const { return keys_.front().t; }
  const std::vector<Keyframe>& keyframes() const { return keys_; }
  /// Linear in latitude, longitude (the short way across the antimeridian), altitude; the
  /// angles along their shortest arc. Clamped to the first and last keyframe.
  CameraPose at(double t) const;

  /// The format's writing side (what load reads): the header line, and one keyframe's row.
  static std::string csvHeader();
  static std::string csvRow(double t, const CameraPose& p);

 private:
  std::vector<Keyframe> keys_;
};

}  // namespace tc::geo
