#include "layers/Colormap.h"

#include <algorithm>
#include <cmath>

namespace tc::layers {

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

float linearToSrgb(float v) {
  v = v < 0 ? 0 : (v > 1 ? 1 : v);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

std::vector<ColorStop> defaultTopoColormap(double hMaxM) {
  // sRGB 8-bit stops after the usual hypsometric tints (cf. GMT's "globe"/"etopo1" tables).
  struct S {
    float h;
    int r, g, b;
  };
  static const S stops[] = {
      {-11000, 10, 0, 60},   {-8000, 20, 20, 110},  {-6000, 30, 50, 150},  {-4000, 40, 90, 185},  {-2000, 60, 130, 210},
      {-500, 100, 175, 230}, {-50, 150, 210, 240},  {0, 170, 225, 245},    {0.01f, 40, 110, 50},  {100, 70, 140, 60},
      {300, 120, 165, 80},   {600, 190, 190, 110},  {1200, 200, 160, 90},  {2000, 160, 115, 70},  {3000, 130, 100, 85},
      {4000, 150, 145, 140}, {5000, 220, 220, 220}, {6500, 255, 255, 255}, {9000, 255, 255, 255},
  };
  // Land tints span the data: a DSM whose highest point is below the table's snow line gets the
  // whole land ramp over its own range (as GMT's makecpt -T would); the sea stays absolute.
  const double landScale = hMaxM > 0 && hMaxM < 6500 ? std::max(hMaxM / 6500.0, 0.005) : 1.0;
  std::vector<ColorStop> out;
  for (const S& s : stops)
    out.push_back({s.h > 0.01f ? float(double(s.h) * landScale) : s.h, srgbToLinear(float(s.r) / 255.f),
                   srgbToLinear(float(s.g) / 255.f), srgbToLinear(float(s.b) / 255.f)});
  return out;
}

}  // namespace tc::layers
