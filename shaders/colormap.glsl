// Colour maps (layers/Colormap.h): slices [z0, z1) with a colour at each end, interpolated in
// the table's model (TC_CMAP_*: linear RGB, sRGB RGB as GMT does, HSV), heights in metres; the
// count, model and the colours below and above the table are in the params block.
struct CmapSlice {
  vec4 z;   // z0, z1
  vec4 c0;  // rgb / hsv
  vec4 c1;
};
layout(std430, binding = 0) readonly buffer ColormapSlices { CmapSlice u_slices[]; };

vec3 srgbToLinear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec3 hsvToRgb(vec3 c) {  // h in degrees, s and v in 0..1
  const vec4 K = vec4(1.0, 2.0 / 3.0, 1.0 / 3.0, 3.0);
  vec3 p = abs(fract(vec3(c.x / 360.0) + K.xyz) * 6.0 - K.www);
  return c.z * mix(K.xxx, clamp(p - K.xxx, 0.0, 1.0), c.y);
}

vec3 colormap(float hM) {
  if (u_cmapCount == 0) return vec3(0.5);
  if (hM < u_slices[0].z.x) return u_cmapBelow;
  if (hM > u_slices[u_cmapCount - 1].z.y) return u_cmapAbove;
  int lo = 0, hi = u_cmapCount - 1;  // the last slice with z0 <= hM
  while (lo < hi) {
    int mid = (lo + hi + 1) >> 1;
    if (u_slices[mid].z.x <= hM) lo = mid;
    else hi = mid - 1;
  }
  CmapSlice s = u_slices[lo];
  float f = s.z.y > s.z.x ? clamp((hM - s.z.x) / (s.z.y - s.z.x), 0.0, 1.0) : 0.0;
  vec3 c = mix(s.c0.rgb, s.c1.rgb, f);
  if (u_cmapModel == TC_CMAP_SRGB_RGB) return srgbToLinear(clamp(c, 0.0, 1.0));
  if (u_cmapModel == TC_CMAP_HSV) return srgbToLinear(clamp(hsvToRgb(c), 0.0, 1.0));
  return c;
}

// The paper's Fig. 5 LOD views: one colour per level (linear light).
vec3 levelColour(int l) {
  const vec3 pal[12] = vec3[12](vec3(0.90, 0.10, 0.10), vec3(1.00, 0.50, 0.00), vec3(1.00, 0.90, 0.10),
                                vec3(0.30, 0.80, 0.20), vec3(0.10, 0.80, 0.80), vec3(0.15, 0.35, 0.95),
                                vec3(0.55, 0.20, 0.85), vec3(0.95, 0.30, 0.75), vec3(0.55, 0.35, 0.15),
                                vec3(0.50, 0.55, 0.10), vec3(0.05, 0.45, 0.45), vec3(0.60, 0.60, 0.60));
  return srgbToLinear(pal[clamp(l, 0, 11)]);
}

// Traversal steps as a heat map on a log scale up to the step cap: black, blue, red, yellow, white.
vec3 stepsColour(int steps) {
  float t = clamp(log2(1.0 + float(steps)) / log2(1.0 + float(u_stepCap)), 0.0, 1.0) * 4.0;
  const vec3 ramp[5] = vec3[5](vec3(0.0), vec3(0.1, 0.2, 0.9), vec3(0.9, 0.1, 0.1), vec3(1.0, 0.9, 0.1), vec3(1.0));
  int i = min(int(t), 3);
  return srgbToLinear(mix(ramp[i], ramp[i + 1], t - float(i)));
}
