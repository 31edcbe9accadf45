#version 450 core
// The viewshed on the GPU (issue 16): app/measure/Viewshed.cpp's patch test, one invocation per
// target cell of the window. The sight line's place and height come from each cell's local frame
// (its centre on the ellipsoid relative to the observer; the up vector and the map from a
// tangent-plane offset to grid columns and rows: exact to a fraction of a millimetre within a
// cell), so no CRS or trigonometry is needed here. The clearance on each patch of the bilinear
// ground is a quadratic in the line's parameter, its minimum in closed form, as on the CPU; the
// arithmetic is double (see locate).
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Heights { float hgt[]; };   // the store's, the window's cells
layout(std430, binding = 1) readonly buffer Geoid { float und[]; };     // EGM96 at the cells (u_geoid)
layout(std430, binding = 2) readonly buffer Origins { double p0[]; };   // 3 a cell: centre at h = 0 - observer
layout(std430, binding = 3) readonly buffer Frames { float fr[]; };     // 10 a cell: up, a0, a1, 1 / 2R
layout(std430, binding = 4) readonly buffer Targets { double tg[]; };   // 4 a cell: ECEF - observer, in range
layout(std430, binding = 5) writeonly buffer Result { uint res[]; };    // 0 out of range, 1 hidden, 2 seen
layout(std430, binding = 6) buffer Counters { uint cnt[]; };            // nodes, patches

layout(location = 0) uniform ivec2 u_win;
layout(location = 1) uniform ivec2 u_obsCell;
layout(location = 2) uniform float u_cellM;
layout(location = 3) uniform float u_refraction;
layout(location = 4) uniform int u_geoid;

const float kMeanEarthRadiusM = 6371008.8;

double H(int c, int r) {
  c = clamp(c, 0, u_win.x - 1);
  r = clamp(r, 0, u_win.y - 1);
  return double(hgt[r * u_win.x + c]);
}

double N(dvec2 g) {
  if (u_geoid == 0) return 0.0;
  vec2 x = clamp(vec2(g) - 0.5, vec2(0.0), vec2(u_win - 1));
  ivec2 i = min(ivec2(x), max(u_win - 2, ivec2(0)));
  ivec2 j = min(i + 1, u_win - 1);
  vec2 f = x - vec2(i);
  float a = mix(und[i.y * u_win.x + i.x], und[i.y * u_win.x + j.x], f.x);
  float b = mix(und[j.y * u_win.x + i.x], und[j.y * u_win.x + j.x], f.x);
  return double(mix(a, b, f.y));
}

// The store's ground at window grid point g as Ground.cpp samples it: bilinear between the
// centres, the nearest cell where a corner is nodata (NaN if that one is too).
double storeHeight(dvec2 g) {
  dvec2 x = g - 0.5;
  ivec2 i = ivec2(floor(x));
  dvec2 f = x - dvec2(i);
  double h = mix(mix(H(i.x, i.y), H(i.x + 1, i.y), f.x), mix(H(i.x, i.y + 1), H(i.x + 1, i.y + 1), f.x), f.y);
  if (isnan(float(h))) h = H(int(floor(g.x)), int(floor(g.y)));
  return h;
}

// Point x (relative to the observer): its window grid point and height above the ellipsoid, from
// the local frame of the cell holding it (`cell`: the guess in, the cell out). In double: a
// sight line meets a target on the ground at a grazing angle, its clearance a millimetre before
// the target micrometres, under float's resolution of the heights and places.
void locate(dvec3 x, inout ivec2 cell, out dvec2 g, out double h) {
  for (int it = 0; it < 4; ++it) {
    int k = cell.y * u_win.x + cell.x;
    dvec3 d = x - dvec3(p0[3 * k], p0[3 * k + 1], p0[3 * k + 2]);
    dvec3 n = dvec3(fr[10 * k], fr[10 * k + 1], fr[10 * k + 2]);
    dvec3 a0 = dvec3(fr[10 * k + 3], fr[10 * k + 4], fr[10 * k + 5]);
    dvec3 a1 = dvec3(fr[10 * k + 6], fr[10 * k + 7], fr[10 * k + 8]);
    g = dvec2(cell) + 0.5 + dvec2(dot(a0, d), dot(a1, d));
    // The height over the tangent plane, plus the ellipsoid's fall below it over the horizontal
    // offset u (|u|^2 / 2R, R the Gaussian mean radius there): 1.7 m at half an ETOPO5 cell,
    // 0.2 mm at half a 90 m cell.
    double t = dot(n, d);
    dvec3 u = d - n * t;
    h = t + dot(u, u) * double(fr[10 * k + 9]);
    ivec2 c2 = clamp(ivec2(floor(g)), ivec2(0), u_win - 1);
    if (c2 == cell) return;
    cell = c2;
  }
}

void main() {
  uint id = gl_GlobalInvocationID.x;
  if (id >= uint(u_win.x * u_win.y)) return;
  if (tg[4 * id + 3] == 0.0) {
    res[id] = 0u;
    return;
  }
  dvec3 T = dvec3(tg[4 * id], tg[4 * id + 1], tg[4 * id + 2]);
  double len = length(T);
  if (!(len > 0.0)) {
    res[id] = 2u;
    return;
  }
  int n = max(1, int(ceil(float(len) / u_cellM)));
  double chord = len / double(n), sag = chord * chord / (2.0 * double(kMeanEarthRadiusM));
  double sLo = min(0.5, 1e-3 / len), sHi = 1.0 - sLo;
  uint nodes = 1u, patches = 0u;
  ivec2 cell = u_obsCell;
  dvec2 ga;
  double ha;
  locate(dvec3(0.0), cell, ga, ha);
  ha -= N(ga);
  bool visible = true;
  for (int k = 0; k < n && visible; ++k) {
    double sa = double(k) / double(n), sb = double(k + 1) / double(n);
    dvec3 xb = T * (double(k + 1) / double(n));
    dvec2 gb;
    double hb;
    locate(xb, cell, gb, hb);
    double xm = sb * len;
    hb += double(u_refraction) * xm * (len - xm) / (2.0 * double(kMeanEarthRadiusM)) - N(gb);
    ++nodes;
    dvec2 pa = ga - 0.5, pb = gb - 0.5, dp = pb - pa;
    // The patch edges crossed (x or y an integer in patch coordinates: integers e with
    // min < e <= max, as on the CPU), each axis's in the order the line meets them, merged: the
    // pieces between are single patches.
    double ex = dp.x > 0.0 ? floor(pa.x) + 1.0 : floor(pa.x), ey = dp.y > 0.0 ? floor(pa.y) + 1.0 : floor(pa.y);
    int nx = dp.x > 0.0 ? int(floor(pb.x) - floor(pa.x)) : dp.x < 0.0 ? int(floor(pa.x) - floor(pb.x)) : 0;
    int ny = dp.y > 0.0 ? int(floor(pb.y) - floor(pa.y)) : dp.y < 0.0 ? int(floor(pa.y) - floor(pb.y)) : 0;
    double sx = dp.x > 0.0 ? 1.0 : -1.0, sy = dp.y > 0.0 ? 1.0 : -1.0;
    double vLo = (sLo - sa) / (sb - sa), vHi = (sHi - sa) / (sb - sa);
    double vPrev = 0.0;
    for (int guard = 0; guard < 64 && vPrev < 1.0; ++guard) {
      double vx = nx > 0 ? (ex - pa.x) / dp.x : 2.0, vy = ny > 0 ? (ey - pa.y) / dp.y : 2.0;
      double vNext = min(min(vx, vy), 1.0);
      if (vNext == vx && nx > 0) {
        ex += sx;
        --nx;
      } else if (vNext == vy && ny > 0) {
        ey += sy;
        --ny;
      }
      double v0 = max(vPrev, vLo), v1 = min(vNext, vHi);
      vPrev = vNext;
      if (!(v1 > v0)) continue;
      dvec2 pm = pa + 0.5 * (v0 + v1) * dp;
      ++patches;
      int i = int(floor(pm.x)), j = int(floor(pm.y));
      double h00 = H(i, j), h10 = H(i + 1, j), h01 = H(i, j + 1), h11 = H(i + 1, j + 1);
      double m = 1e30;
      if (isnan(float(h00 + h10 + h01 + h11))) {
        for (int q = 0; q <= 8; ++q) {
          double v = v0 + (v1 - v0) * double(q) / 8.0;
          double g = storeHeight(pa + v * dp + 0.5);
          if (!isnan(float(g))) m = min(m, ha + v * (hb - ha) - sag * v * (1.0 - v) - g);
        }
      } else {
        double ax = pa.x - double(i), bx = dp.x, ay = pa.y - double(j), by = dp.y;
        double dx = h10 - h00, dy = h01 - h00, dxy = h00 - h10 - h01 + h11;
        double c0 = ha - (h00 + dx * ax + dy * ay + dxy * ax * ay);  // the chord's sag kept, as on the CPU
        double c1 = (hb - ha) - sag - (dx * bx + dy * by + dxy * (ax * by + bx * ay));
        double c2 = sag - dxy * bx * by;
        m = min(c0 + v0 * (c1 + v0 * c2), c0 + v1 * (c1 + v1 * c2));
        if (c2 > 0.0) {
          double vs = -c1 / (2.0 * c2);
          if (vs > v0 && vs < v1) m = min(m, c0 + vs * (c1 + vs * c2));
        }
      }
      if (m < 0.0) {
        visible = false;
        break;
      }
    }
    ga = gb;
    ha = hb;
  }
  res[id] = visible ? 2u : 1u;
  atomicAdd(cnt[0], nodes);
  atomicAdd(cnt[1], patches);
}
