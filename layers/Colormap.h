#pragma once
// Colour maps for untextured DSMs: height (metres) -> linear-light RGB, piecewise linear
// between stops.

#include <vector>

namespace tc::layers {

struct ColorStop {
  float heightM;
  float r, g, b;  ///< linear light
};

/// The default pseudo-topographic map with bathymetry: deep blues to light cyan below sea level,
/// a hinge at 0 m (0 m and below is water, as SRTM's sea), then green lowlands, yellow-brown
/// uplands, grey rock and white peaks. Land stops are stretched to hMaxM when the data stays
/// below 6500 m, so a 160 m coastal DEM shows its relief.
std::vector<ColorStop> defaultTopoColormap(double hMaxM);

/// sRGB-encoded 0..1 to linear light (IEC 61966-2-1).
float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace tc::layers
