// Several stores on one globe (app/render/StoreStack, docs/GLOBE.md "Several stores"): where a
// finer store covers the ground, this store's surface is not there. A hit whose point lies in
// such a hole does not count: if the ray, where it leaves the hole, is under this store's
// surface, it hits the hole's wall there (the step between the two stores' surfaces); else the
// walk goes on from there. The finer store is cast on its own; the nearest hit of all wins.
//
// A hole is four constraints, inside where all four are >= 0 (h_c[4k .. 4k + 3]):
//   w = 0   a plane through the earth's centre (xyz its normal): n . p, p in ECEF metres;
//   w = +-1 a cone of constant geodetic latitude (x sin, y cos, z its apex on the axis):
//           w * ((p.z - z0) cos - sin * rho), i.e. north (+1) or south (-1) of that parallel;
//   w = 2   a half-plane of this store's level-0 grid: x col + y row + z (absolute cells).
// The globe walk uses the first two kinds, the flat and curved frames the third. The four are
// the finer grid's north, east, south and west edges.
//
// A hole is only where the finer store has data (its Coverage, app/render/Footprint.h): after
// the 4 h_count.x terms come 2 dvec4s a hole, h_c[4 n + 2k] = (first word of its bits in
// m_bits or -1 for none, coverage width, height, cells per coverage cell) and h_c[4 n + 2k + 1]
// = (its first level-0 column, its columns, rows). The point's place in the finer grid is the
// ratios of its edge terms, west / (west + east) and north / (north + south): exact for the
// flat frame's half-planes of the same CRS, nearly so for planes and cones over a city.

layout(std430, binding = 2) readonly buffer Holes {
  ivec4 h_count;  // x: holes
  dvec4 h_c[];
};
layout(std430, binding = 3) readonly buffer HoleMasks {
  uint m_bits[];
};

// Whether the finer store of hole k has data where its edge terms are e (north, east, south,
// west; all >= 0 inside).
bool holeCovered(int k, dvec4 e) {
  dvec4 m = h_c[4 * h_count.x + 2 * k], r = h_c[4 * h_count.x + 2 * k + 1];
  if (m.x < 0.0) return true;
  double u = e.w + e.y > 0.0 ? e.w / (e.w + e.y) : 0.5, v = e.x + e.z > 0.0 ? e.x / (e.x + e.z) : 0.5;
  int col = clamp(int(floor((r.x + u * r.y) / m.w)), 0, int(m.y) - 1);
  int row = clamp(int(floor(v * r.z / m.w)), 0, int(m.z) - 1);
  uint i = uint(row) * uint(m.y) + uint(col);
  return ((m_bits[uint(m.x) + (i >> 5)] >> (i & 31u)) & 1u) != 0u;
}

const int MAX_HOLE_PASSES = 4;

double holeTermGlobe(dvec4 c, dvec3 p) {
  if (c.w == 0.0) return dot(c.xyz, p);
  return c.w * ((p.z - c.z) * c.y - c.x * sqrt(p.x * p.x + p.y * p.y));
}

// The hole holding ECEF point p (where its finer store has data), or -1.
int holeAtGlobe(dvec3 p) {
  for (int k = 0; k < h_count.x; ++k) {
    // Built whole: NVIDIA's compiler cannot write a dvec4 component by a variable index.
    dvec4 e = dvec4(holeTermGlobe(h_c[4 * k], p), holeTermGlobe(h_c[4 * k + 1], p), holeTermGlobe(h_c[4 * k + 2], p),
                    holeTermGlobe(h_c[4 * k + 3], p));
    if (all(greaterThanEqual(e, dvec4(0.0))) && holeCovered(k, e)) return k;
  }
  return -1;
}

// Where the ray g_cam + t d, inside hole k at t0, leaves it (DBIG: never).
double holeExitGlobe(int k, dvec3 d, double t0) {
  double tOut = DBIG;
  for (int i = 0; i < 4; ++i) {
    dvec4 c = h_c[4 * k + i];
    if (c.w == 0.0) {
      double nd = dot(c.xyz, d);
      if (nd < 0.0) tOut = min(tOut, max(t0, -dot(c.xyz, g_cam.xyz) / nd));
    } else {
      tOut = min(tOut, crossLatitudeCone(d, c.x, c.y, c.z, t0));
    }
  }
  return tOut;
}

double holeTermGrid(dvec4 c, dvec2 q) { return c.x * q.x + c.y * q.y + c.z; }

// The hole holding absolute grid point q (where its finer store has data), or -1.
int holeAtGrid(dvec2 q) {
  for (int k = 0; k < h_count.x; ++k) {
    dvec4 e = dvec4(holeTermGrid(h_c[4 * k], q), holeTermGrid(h_c[4 * k + 1], q), holeTermGrid(h_c[4 * k + 2], q),
                    holeTermGrid(h_c[4 * k + 3], q));
    if (all(greaterThanEqual(e, dvec4(0.0))) && holeCovered(k, e)) return k;
  }
  return -1;
}

// Where the grid ray q0 + t dq (absolute cells), inside hole k at t0, leaves it.
double holeExitGrid(int k, dvec2 q0, dvec2 dq, double t0) {
  double tOut = DBIG;
  for (int i = 0; i < 4; ++i) {
    dvec4 c = h_c[4 * k + i];
    double nd = c.x * dq.x + c.y * dq.y;
    if (nd < 0.0) tOut = min(tOut, max(t0, -(c.x * q0.x + c.y * q0.y + c.z) / nd));
  }
  return tOut;
}

// This store's height (scaled metres) at level-0 cell a (absolute, inside the grid): the finest
// level resident there; -BIG for nodata.
float groundAt(ivec2 a, out int level) {
  level = u_heightLayer.allResident ? 0 : lowLevelAt(a);
  return cellHeight(level, a >> level);
}

// A cast on the globe with the holes: the first hit outside them, or a wall hit.
Hit castGlobe(vec3 dF) {
  dvec3 d = dvec3(dF);
  d *= rcpD(sqrtD(dot(d, d)));
  double tMin = 0.0;
  int steps = 0, fetches = 0;
  Hit h = noHit();
  for (int pass = 0; pass < MAX_HOLE_PASSES; ++pass) {
    h = traverseGlobe(d, tMin);
    steps += h.steps;
    fetches += h.lowFetches;
    if (!h.hit || h_count.x == 0) break;
    int k = holeAtGlobe(g_cam.xyz + h.tD * d);
    if (k < 0) break;
    h.hit = false;
    double tOut = holeExitGlobe(k, d, h.tD);
    if (tOut >= DBIG) break;
    dvec3 p = g_cam.xyz + (tOut + 1e-3) * d;
    ivec2 W = u_heightLayer.grid;
    if (insideFootprint(p)) {
      vec3 q = globeGridPoint(p, 0, W.x, 0, W.y, 0.0);
      ivec2 a = clamp(ivec2(floor(q.xy)) + u_camBase, ivec2(0), W - 1);
      int level;
      float g = groundAt(a, level);
      fetches += u_heightLayer.allResident ? 0 : 1;
      double A = g_axes.x + double(g), B = g_axes.y + double(g);
      if (g > -1e37 && (p.x * p.x + p.y * p.y) / (A * A) + p.z * p.z / (B * B) <= 1.0) {
        h.hit = true;  // the wall: under this store's surface where the ray leaves the hole
        h.t = float(tOut);
        h.tD = tOut;
        h.p = vec3(q.xy, g);
        h.level = level;
        h.cell = a >> level;
        h.boxHit = true;
        break;
      }
    }
    tMin = tOut + 1e-3;
  }
  h.steps = steps;
  h.lowFetches = fetches;
  return h;
}

// A cast in the flat or curved frame with the holes.
Hit castFlat(vec3 o, vec3 d, float kappa) {
  float tMin = 0.0;
  int steps = 0, fetches = 0;
  Hit h = noHit();
  for (int pass = 0; pass < MAX_HOLE_PASSES; ++pass) {
    h = traverse(o, d, kappa, tMin);
    steps += h.steps;
    fetches += h.lowFetches;
    if (!h.hit || h_count.x == 0) break;
    int k = holeAtGrid(dvec2(h.p.xy) + dvec2(u_camBase));
    if (k < 0) break;
    h.hit = false;
    // The ray in the hit's copy of the grid (a wrapped ray's columns less wrapCols).
    dvec2 q0 = dvec2(o.xy) + dvec2(u_camBase) - dvec2(h.wrapCols, 0.0), dq = dvec2(d.xy);
    double tOut = holeExitGrid(k, q0, dq, double(h.t));
    if (tOut >= DBIG) break;
    float tw = float(tOut) + max(1e-3, 1e-6 * float(tOut));
    dvec2 q = q0 + double(tw) * dq;
    ivec2 a = ivec2(floor(q));
    if (!outsideGrid(a, u_heightLayer.grid)) {
      int level;
      float g = groundAt(a, level);
      fetches += u_heightLayer.allResident ? 0 : 1;
      float z = zAt(o, d, kappa, float(tOut));
      if (g > -1e37 && z <= g) {
        h.hit = true;  // the wall
        h.t = float(tOut);
        h.tD = tOut;
        h.p = vec3(vec2(q - dvec2(u_camBase)), g);
        h.level = level;
        h.cell = a >> level;
        h.boxHit = true;
        break;
      }
    }
    tMin = tw;
  }
  h.steps = steps;
  h.lowFetches = fetches;
  return h;
}
