// The globe (issue 12, docs/GLOBE.md): the max-pyramid walk of traversal.glsl on WGS84 wedges.
// Rays are straight in the earth-centred frame (ECEF); a level-l cell is bounded by two meridian
// half-planes, two cones of constant geodetic latitude (apex on the axis at z = -e^2 N sin(phi))
// and the shell of its max height above the ellipsoid (the ellipsoid of semi-axes a + H, b + H:
// within 1.3 cm of the true height-H surface at 9 km). The geometry runs in double: ECEF
// magnitudes are 6.4e6 m and the plane, cone and shell terms cancel to metres near the camera.
//
// g_edge holds the level-0 cell edges, in double, from the host: g_edge[i], i = 0..W, the column
// edges (sin lon, cos lon, 0, 0); g_edge[W + 1 + j], j = 0..H, the row edges (sin lat, cos lat,
// N(lat), grid row), row 0 the north edge of the grid; an edge beyond a pole is clamped to it,
// and its grid row says where the pole lies in the grid. A level-l cell's edges are every 2^l-th.

layout(std430, binding = 1) readonly buffer Globe {
  dvec4 g_cam;    // camera position, ECEF metres; w: its shell height (the H whose shell it is on)
  dvec4 g_axes;   // a, b (metres), e^2, unused
  dvec4 g_edge[];
};

const double DBIG = 1.0e30;

// Double division and square root, seeded in float and refined by a Newton step in double
// (relative error about 1e-14; the plain operation outside [1e-30, 1e30] and at 0). NVIDIA's
// compiler makes `/` and sqrt of a double an IEEE sequence with a slow path: they were half the
// globe walk's time on an H100 (docs/BENCHMARKS.md, "The globe's double arithmetic").
double rcpD(double x) {
  double ax = abs(x);
  if (!(ax > 1e-30 && ax < 1e30)) return 1.0 / x;
  double r = double(1.0 / float(x));
  return r + r * (1.0 - x * r);
}
double sqrtD(double x) {
  if (!(x > 1e-30 && x < 1e30)) return sqrt(x);
  double y = double(inversesqrt(float(x)));
  double s = x * y;
  return s + 0.5 * y * (x - s * s);
}

// Column edge i (level-0 units, clamped into the grid): the meridian's unit normal (east is +).
dvec2 colEdge(int i) { return g_edge[clamp(i, 0, u_heightLayer.grid.x)].xy; }
dvec3 rowEdge(int j) { return g_edge[u_heightLayer.grid.x + 1 + clamp(j, 0, u_heightLayer.grid.y)].xyz; }
double rowEdgeGridRow(int j) { return g_edge[u_heightLayer.grid.x + 1 + clamp(j, 0, u_heightLayer.grid.y)].w; }

// Signed distance-like value of ECEF point p against meridian edge i: > 0 east of it.
double eastOf(dvec3 p, int i) {
  dvec2 sc = colEdge(i);
  return -sc.x * p.x + sc.y * p.y;
}

// > 0 north of the latitude cone of row edge j (sign of (z - z0) cos(phi) - sin(phi) rho), rho
// the distance of p from the axis.
double northOfRho(dvec3 p, double rho, int j) {
  dvec3 e = rowEdge(j);  // sin, cos, N
  double z0 = -g_axes.z * e.z * e.x;
  return (p.z - z0) * e.y - e.x * rho;
}
double northOf(dvec3 p, int j) { return northOfRho(p, sqrtD(p.x * p.x + p.y * p.y), j); }

// Where the ray cam + t d crosses meridian edge i, after tMin (DBIG: never).
double crossMeridian(dvec3 d, int i, double tMin) {
  dvec2 sc = colEdge(i);
  double nd = -sc.x * d.x + sc.y * d.y;
  if (nd == 0.0) return DBIG;
  double t = -(-sc.x * g_cam.x + sc.y * g_cam.y) * rcpD(nd);
  return t > tMin ? t : DBIG;
}

// Where the ray crosses the latitude cone of sin s, cos c with apex z0 on the axis (its own
// nappe) after tMin; DBIG: never.
double crossLatitudeCone(dvec3 d, double s, double c, double z0, double tMin) {
  if (abs(s) >= 1.0 - 1e-15) return DBIG;  // a pole: the cone is the axis, never crossed
  dvec3 o = dvec3(g_cam.x, g_cam.y, g_cam.z - z0);
  if (s == 0.0) {  // the equatorial plane
    if (d.z == 0.0) return DBIG;
    double t = -o.z * rcpD(d.z);
    return t > tMin ? t : DBIG;
  }
  // (oz + t dz)^2 c^2 = s^2 ((ox + t dx)^2 + (oy + t dy)^2), on the nappe where (z - z0) s > 0.
  double c2 = c * c, s2 = s * s;
  double A = d.z * d.z * c2 - s2 * (d.x * d.x + d.y * d.y);
  double B = 2.0 * (o.z * d.z * c2 - s2 * (o.x * d.x + o.y * d.y));
  double C = o.z * o.z * c2 - s2 * (o.x * o.x + o.y * o.y);
  double r0 = DBIG, r1 = DBIG;
  if (A == 0.0) {
    if (B != 0.0) r0 = -C * rcpD(B);
  } else {
    double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return DBIG;
    double sq = sqrtD(disc);
    double q = -0.5 * (B + (B >= 0.0 ? sq : -sq));
    r0 = q * rcpD(A);
    r1 = q != 0.0 ? C * rcpD(q) : DBIG;
    if (r0 > r1) { double x = r0; r0 = r1; r1 = x; }
  }
  if (r0 > tMin && r0 < DBIG && (o.z + r0 * d.z) * s > 0.0) return r0;
  if (r1 > tMin && r1 < DBIG && (o.z + r1 * d.z) * s > 0.0) return r1;
  return DBIG;
}

// Where the ray crosses the latitude cone of row edge j after tMin.
double crossCone(dvec3 d, int j, double tMin) {
  dvec3 e = rowEdge(j);
  return crossLatitudeCone(d, e.x, e.y, -g_axes.z * e.z * e.x, tMin);
}

// The t interval where the ray is inside the shell of height hM: false if it never is.
bool shellInterval(dvec3 d, double hM, out double t0, out double t1) {
  double A = g_axes.x + hM, Bz = g_axes.y + hM;
  double iA = rcpD(A);
  dvec3 inv = dvec3(iA, iA, rcpD(Bz));
  dvec3 o = g_cam.xyz * inv, v = d * inv;
  double a = dot(v, v), b = dot(o, v), c = dot(o, o) - 1.0;
  double disc = b * b - a * c;
  if (disc < 0.0) return false;
  double r = sqrtD(disc);
  double q = -(b + (b >= 0.0 ? r : -r));
  double ia = rcpD(a);
  double x0 = q * ia, x1 = q != 0.0 ? c * rcpD(q) : -b * ia;
  t0 = min(x0, x1);
  t1 = max(x0, x1);
  return true;
}

// --- The walk's tests in float, relative to the camera -----------------------------------------
// Every edge test and crossing is "the camera's value for that edge + the ray's part": the
// camera's part is what cancels (ECEF magnitudes, 6.4e6 m, to metres), so the host computes it
// per frame in double and rounds it (globeRelTable): near the camera it is small and exact to
// float's precision; the ray's part (t times a float of the direction) is as precise as t is.
// The shells' camera term comes from g_cam.w. NVIDIA's double rate made the double walk 0.2-0.4x
// the flat frame's speed (docs/BENCHMARKS.md, "The globe's double arithmetic").
layout(std430, binding = 4) readonly buffer GlobeRel {
  vec4 g_rel[];  // [i], i = 0..W: eastOf(cam, i), sin lon, cos lon, 0; [W + 1 + j], j = 0..H: the
                 // cone function of row edge j at the camera ((z - z0)^2 c^2 - s^2 rho^2), z - z0,
                 // sin lat, cos lat (0 at a pole edge)
};

// The ray's float terms: its direction, cam.xy . d.xy and cam.z d.z (from double), the camera's
// rho^2 and z^2.
struct RayF {
  vec3 d;
  float P, Q, rho2, z2;
};
RayF rayF(dvec3 d) {
  RayF R;
  R.d = vec3(d);
  R.P = float(g_cam.x * d.x + g_cam.y * d.y);
  R.Q = float(g_cam.z * d.z);
  vec3 c = vec3(g_cam.xyz);
  R.rho2 = c.x * c.x + c.y * c.y;
  R.z2 = c.z * c.z;
  return R;
}

vec4 colRel(int i) { return g_rel[clamp(i, 0, u_heightLayer.grid.x)]; }
vec4 rowRel(int j) { return g_rel[u_heightLayer.grid.x + 1 + clamp(j, 0, u_heightLayer.grid.y)]; }

// eastOf at cam + t d.
float eastOfF(RayF R, float t, int i) {
  vec4 e = colRel(i);
  return e.x + t * (e.z * R.d.y - e.y * R.d.x);
}
// A value with northOf's sign at cam + t d: the cone function there, whose sign is northOf's on
// the cone's own nappe (the side of its apex that its parallel is on) and says nothing beyond.
float northOfF(RayF R, float t, int j) {
  vec4 e = rowRel(j);
  if (e.w == 0.0) return e.z > 0.0 ? -1.0 : 1.0;  // pole edge: all is south of the north pole, north of the south
  float zz = e.y + t * R.d.z;                      // z - z0
  if (e.z == 0.0) return zz;                       // the equator's plane
  float c2 = e.w * e.w, s2 = e.z * e.z;
  float A = R.d.z * R.d.z * c2 - s2 * (R.d.x * R.d.x + R.d.y * R.d.y);
  float B = 2.0 * (e.y * R.d.z * c2 - s2 * R.P);
  float f = e.x + t * (B + t * A);
  if (e.z > 0.0) return zz <= 0.0 ? -1.0 : f;
  return zz >= 0.0 ? 1.0 : -f;
}
double crossMeridianF(RayF R, int i, double tMin) {
  vec4 e = colRel(i);
  float nd = e.z * R.d.y - e.y * R.d.x;
  if (nd == 0.0) return DBIG;
  double t = double(-e.x / nd);
  return t > tMin ? t : DBIG;
}
// The cone's first crossing after tMin (x) and the one after that (y; DBIG for none): a cell's
// exit through a cone is the next cell's entry through it, whose exit through it is then y.
dvec2 crossConeF(RayF R, int j, double tMin) {
  vec4 e = rowRel(j);
  if (e.w == 0.0) return dvec2(DBIG);  // a pole: the cone is the axis, never crossed
  if (e.z == 0.0) {
    if (R.d.z == 0.0) return dvec2(DBIG);
    double t = double(-e.y / R.d.z);
    return dvec2(t > tMin ? t : DBIG, DBIG);
  }
  float c2 = e.w * e.w, s2 = e.z * e.z;
  float A = R.d.z * R.d.z * c2 - s2 * (R.d.x * R.d.x + R.d.y * R.d.y);
  float B = 2.0 * (e.y * R.d.z * c2 - s2 * R.P);
  float C = e.x;
  float r0 = BIG, r1 = BIG;
  if (A == 0.0) {
    if (B != 0.0) r0 = -C / B;
  } else {
    float disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return dvec2(DBIG);
    float sq = sqrt(disc);
    float q = -0.5 * (B + (B >= 0.0 ? sq : -sq));
    r0 = q / A;
    r1 = q != 0.0 ? C / q : BIG;
    if (r0 > r1) { float x = r0; r0 = r1; r1 = x; }
  }
  bool ok1 = r1 < BIG && (e.y + r1 * R.d.z) * e.z > 0.0;
  if (double(r0) > tMin && r0 < BIG && (e.y + r0 * R.d.z) * e.z > 0.0)
    return dvec2(double(r0), ok1 && r1 > r0 ? double(r1) : DBIG);
  return dvec2(ok1 && double(r1) > tMin ? double(r1) : DBIG, DBIG);
}
// A crossing pair (crossConeF) from t on: the next crossing after t and the one after it.
dvec2 crossingsAfter(dvec2 c, double t) { return c.x > t ? c : dvec2(c.y > t ? c.y : DBIG, DBIG); }
// shellInterval in float: the camera's term of the shell equation, rho^2/A^2 + z^2/B^2 - 1 (what
// cancels), from the camera's own shell height hc as (hc - h) times terms that do not cancel.
bool shellIntervalF(RayF R, float hM, out double t0, out double t1) {
  float a = float(g_axes.x), b = float(g_axes.y), hc = float(g_cam.w);
  float A = a + hM, Bz = b + hM, Ac = a + hc, Bc = b + hc;
  float k = (A / Bz) * (A / Bz);
  // Everything times A^2: a' = |v|^2 A^2, b' = (o . v) A^2, c' = (|o|^2 - 1) A^2.
  float dh = float(g_cam.w - double(hM));
  float c = dh * (R.rho2 * (2.0 * a + hM + hc) / (Ac * Ac) + k * R.z2 * (2.0 * b + hM + hc) / (Bc * Bc));
  float aa = R.d.x * R.d.x + R.d.y * R.d.y + k * R.d.z * R.d.z, bb = R.P + k * R.Q;
  float disc = bb * bb - aa * c;
  if (disc < 0.0) return false;
  float r = sqrt(disc);
  float q = -(bb + (bb >= 0.0 ? r : -r));
  float x0 = q / aa, x1 = q != 0.0 ? c / q : -bb / aa;
  t0 = double(min(x0, x1));
  t1 = double(max(x0, x1));
  return true;
}
// A shell crossing found in float (t, relative error about 1e-7), polished by one Newton step
// in double on the shell's equation: the hit's depth and height are double's again. Grazing
// rays (where the step would be large) keep t.
double polishShell(dvec3 d, double hM, double t) {
  double iA = rcpD(g_axes.x + hM), iB = rcpD(g_axes.y + hM);
  double iA2 = iA * iA, iB2 = iB * iB;
  dvec3 p = g_cam.xyz + t * d;
  double F = (p.x * p.x + p.y * p.y) * iA2 + p.z * p.z * iB2 - 1.0;
  double dF = 2.0 * ((p.x * d.x + p.y * d.y) * iA2 + p.z * d.z * iB2);
  if (dF == 0.0) return t;
  double step = F * rcpD(dF);
  return abs(step) <= 1e-5 * abs(t) + 1e-3 ? t - step : t;
}
int findColF(RayF R, float t, int lo, int hi) {  // findCol at cam + t d
  while (hi - lo > 1) {
    int m = (lo + hi) / 2;
    if (eastOfF(R, t, m) >= 0.0) lo = m; else hi = m;
  }
  return lo;
}
int findRowF(RayF R, float t, int lo, int hi) {  // findRow at cam + t d
  while (hi - lo > 1) {
    int m = (lo + hi) / 2;
    if (northOfF(R, t, m) <= 0.0) lo = m; else hi = m;
  }
  return lo;
}
bool insideFootprintF(RayF R, float t) {
  ivec2 W = u_heightLayer.grid;
  bool rows = northOfF(R, t, 0) <= 0.0 && northOfF(R, t, W.y) >= 0.0;
  return rows && (u_wrapCols > 0 || (eastOfF(R, t, 0) >= 0.0 && eastOfF(R, t, W.x) <= 0.0));
}

// The level-0 column or row edge index under p among [lo, hi] (binary search by sign tests).
int findCol(dvec3 p, int lo, int hi) {  // largest i in [lo, hi) with p east of edge i
  while (hi - lo > 1) {
    int m = (lo + hi) / 2;
    if (eastOf(p, m) >= 0.0) lo = m; else hi = m;
  }
  return lo;
}
int findRow(dvec3 p, int lo, int hi) {  // largest j in [lo, hi) with p south of edge j
  double rho = sqrtD(p.x * p.x + p.y * p.y);
  while (hi - lo > 1) {
    int m = (lo + hi) / 2;
    if (northOfRho(p, rho, m) <= 0.0) lo = m; else hi = m;
  }
  return lo;
}

// §3.4 l_opt on the globe: the projected faces of the level-0 wedge (col0, row0) at height hM,
// from its south-west corner (one cell east, one cell north, one metre up), as the CPU
// reference's lodOptimalGlobe.
vec3 camSpace(dvec3 p) {
  vec3 rel = vec3(p - g_cam.xyz);
  return vec3(dot(rel, u_globeRight), dot(rel, u_globeUp), dot(rel, u_globeFwd));
}
dvec3 ecefAt(int i, int j, double hM) {
  dvec2 l = colEdge(i);
  dvec3 e = rowEdge(j);
  double r = (e.z + hM) * e.y;
  return dvec3(r * l.y, r * l.x, (e.z * (1.0 - g_axes.z) + hM) * e.x);
}
float globeFaceArea(int col0, int row0, double hM) {
  vec3 ca = camSpace(ecefAt(col0, row0 + 1, hM)), cb = camSpace(ecefAt(col0 + 1, row0 + 1, hM));
  vec3 cc = camSpace(ecefAt(col0, row0, hM)), cf = camSpace(ecefAt(col0, row0 + 1, hM + 1.0));
  return faceArea(ca, cb, cc, cf);
}
// The descent test; `area` gets globeFaceArea where it was measured (for refineChoice).
bool globeLodAllowsDescent(int col0, int row0, double hM, int l, inout float area) {
  if (u_lodMode == TC_LOD_EXACT) return true;
  area = globeFaceArea(col0, row0, hM);
  return area > lodThreshold(l);
}

// Metres per level-0 column along the parallels of level-0 row j (the hillshade's east-west cell
// size on the globe): N cos(phi) at the row's middle times the column's longitude span. The flat
// frame's is the reference latitude's (the equator for a global store: 2x too wide at 60 N).
float globeMetresPerColumn(int j) {
  dvec3 n = rowEdge(j), s = rowEdge(j + 1);
  double r = 0.5 * (n.z * n.y + s.z * s.y);
  dvec2 a = colEdge(0), b = colEdge(1);
  return float(r) * asin(float(b.x * a.y - b.y * a.x));  // sin(lon1 - lon0)
}

// Whether ECEF point p lies on the grid's footprint (a 360-degree grid: in its rows).
bool insideFootprint(dvec3 p) {
  ivec2 W = u_heightLayer.grid;
  bool rows = northOf(p, 0) <= 0.0 && northOf(p, W.y) >= 0.0;
  return rows && (u_wrapCols > 0 || (eastOf(p, 0) >= 0.0 && eastOf(p, W.x) <= 0.0));
}

// The grid point (relative to u_camBase) of ECEF point p inside columns [west, east) and rows
// [north, south): its level-0 cell from the edges around it, the fraction between them from the
// plane and cone distances (a cell is small: nearly linear); z = h.
vec3 globeGridPointIn(dvec3 p, ivec2 a, float h) {
  int i = a.x, j = a.y;
  double ew = eastOf(p, i), ee = eastOf(p, i + 1);
  double nn = northOf(p, j), ns = northOf(p, j + 1);
  double fx = ew - ee != 0.0 ? clamp(ew * rcpD(ew - ee), 0.0, 1.0) : 0.5;
  double fy = nn - ns != 0.0 ? clamp(nn * rcpD(nn - ns), 0.0, 1.0) : 0.5;
  double rn = rowEdgeGridRow(j), rs = rowEdgeGridRow(j + 1);  // j, j + 1 but at a clamped pole edge
  return vec3(float(i - u_camBase.x) + float(fx), float(rn - double(u_camBase.y) + fy * (rs - rn)), h);
}
// The same where p's level-0 cell is not known: searched within [west, east) x [north, south).
vec3 globeGridPoint(dvec3 p, int west, int east, int north, int south, float h) {
  return globeGridPointIn(p, ivec2(findCol(p, west, east), findRow(p, north, south)), h);
}

// --- §3.6 refinement on the globe: linear (refine.glsl's rule in wedge geometry) -------------------

// The height of ECEF point p as the walk measures heights: the H whose shell (semi-axes a + H,
// b + H) passes through p. Newton from the guess h (within the store's height range: 3 steps
// take 9 km of error to micrometres).
double shellHeight(dvec3 p, double h) {
  double r2 = p.x * p.x + p.y * p.y, z2 = p.z * p.z;
  for (int k = 0; k < 3; ++k) {
    double iA = rcpD(g_axes.x + h), iB = rcpD(g_axes.y + h);
    double u = r2 * iA * iA, v = z2 * iB * iB;
    h += (u + v - 1.0) * rcpD(2.0 * (u * iA + v * iB));
  }
  return h;
}

// The ray near a box hit at ECEF point p (height guess h, the hit's level-0 cell a0): its grid point g0 (relative to
// u_camBase) and shell height h0 there, its speed over the grid (level-0 columns and rows per
// metre, signed: from its east and north components over the cell's size there, the parallel's
// radius times the column's span and the meridian's M + h times the row's), its climb (metres
// of height per metre: its component along the normal) and its bend ((1 - climb^2) / 2R, R the
// normal section's radius in its azimuth, Euler's). Along the ray from the hit, s metres on:
// the grid point g0 + s rate (first order), the height h0 + s climb + s^2 bend (second order).
// The CPU reference (GlobeCaster) refines with the exact geodetic height and grid instead.
struct GlobeLocal {
  vec2 g0, rate;
  float h0, climb, bend;
};
GlobeLocal globeLocal(dvec3 p, dvec3 d, float h, ivec2 a0) {
  int j = a0.y;
  GlobeLocal L;
  double hM = shellHeight(p, double(h));
  L.h0 = float(hM);
  L.g0 = globeGridPointIn(p, a0, 0.0).xy;
  double A = g_axes.x + hM, B = g_axes.y + hM;
  double iA = rcpD(A), iB = rcpD(B);
  dvec3 n = dvec3(p.x * iA * iA, p.y * iA * iA, p.z * iB * iB);
  n *= rcpD(sqrtD(dot(n, n)));
  double rho = sqrtD(p.x * p.x + p.y * p.y), irho = rcpD(rho);
  dvec3 east3 = rho > 0.0 ? dvec3(-p.y * irho, p.x * irho, 0.0) : dvec3(0.0, 1.0, 0.0);
  dvec3 north3 = cross(n, east3);
  dvec2 a = colEdge(0), b = colEdge(1);
  float dLon = asin(float(b.x * a.y - b.y * a.x));  // sin(lon1 - lon0)
  dvec3 rn = rowEdge(j), rs = rowEdge(j + 1);
  float dLat = asin(float(rn.x * rs.y - rn.y * rs.x));  // sin(lat_north - lat_south); 0 at a clamped pole row
  if (!(dLat > 0.0)) dLat = dLon;
  double w = 1.0 - g_axes.z * n.z * n.z;  // n.z: the sine of the geodetic latitude
  double iw = rcpD(sqrtD(w));
  double M = g_axes.x * (1.0 - g_axes.z) * iw * iw * iw + hM, N = g_axes.x * iw + hM;
  float de = float(dot(d, east3)), dn = float(dot(d, north3));
  L.rate = vec2(de / float(max(rho, 1.0)) / dLon, -dn / float(M) / dLat);  // rows grow southward
  L.climb = float(dot(d, n));
  float hz2 = de * de + dn * dn;
  float invR = hz2 > 0.0 ? (dn * dn / float(M) + de * de / float(N)) / hz2 : 1.0 / float(N);
  L.bend = 0.5 * (1.0 - L.climb * L.climb) * invR;
  return L;
}

// Linear refinement of the box hit at te on level-l cell c (height h; L the ray there): the
// bilinear interpolant of the level's cell-centre samples half a cell before and after along the
// ray (horizontally, at the ray's speed over the grid; no further than the store's height range
// takes vertically), and the ray's height there; the crossing on the line between the two. Above
// at both: no crossing (false), the walk goes on. Already under half a cell before: the box hit
// stands. tr and q: the refined t and grid point (z its height).
bool refineLinearGlobe(GlobeLocal L, int l, ivec2 c, float h, double te, out double tr, out vec3 q) {
  tr = te;
  q = vec3(L.g0, L.h0);
  float s = float(1 << l), speed = length(L.rate);
  float dt = speed > 0.0 ? 0.5 * s / speed : BIG;
  if (L.climb != 0.0) dt = min(dt, (u_boxZ.y - u_boxZ.x + 1.0) / abs(L.climb));
  if (dt >= BIG) return true;
  vec2 grad;
  float f0 = L.h0 - dt * L.climb + dt * dt * L.bend - bilinearRel(l, c, L.g0 - dt * L.rate, h, grad);
  float f1 = L.h0 + dt * L.climb + dt * dt * L.bend - bilinearRel(l, c, L.g0 + dt * L.rate, h, grad);
  if (f0 > 0.0 && f1 <= 0.0) {
    float sr = -dt + f0 / (f0 - f1) * 2.0 * dt;
    tr = te + double(sr);
    q = vec3(L.g0 + sr * L.rate, L.h0 + sr * L.climb + sr * sr * L.bend);
    return true;
  }
  return f0 <= 0.0;
}

// d: the ray's unit direction (ECEF); from tMin on.
Hit traverseGlobe(dvec3 d, double tMin) {
  Hit r = noHit();
  ivec2 W = u_heightLayer.grid;
  RayF R = rayF(d);
  double tTop0, tTop1;
  if (!shellIntervalF(R, u_boxZ.y, tTop0, tTop1) || tTop1 < 0.0) return r;
  double t = max(tTop0, tMin);
  // The box's bottom is the store's H_min shell: where the ray goes under it the walk ends (a
  // ray under every box, as through the flat box's bottom face; boxes at H_min are still hit
  // there, as on the flat path).
  double tEnd = tTop1, b0, b1;
  if (shellIntervalF(R, u_boxZ.x, b0, b1) && b1 >= t) tEnd = min(tEnd, max(b0, t));
  // Longitude is monotone along a straight line (its projection on the equatorial plane sweeps
  // one way round the axis): the sign of (cam x d).z says which way.
  bool eastward = g_cam.x * d.y - g_cam.y * d.x > 0.0;
  double tp = t;  // where the walk starts: the grid's cell there
  if (!insideFootprintF(R, float(t))) {
    // A regional grid seen from outside: the ray enters its footprint through one of its four
    // walls (the first crossing whose point lies on the grid), below the top shell.
    double best = DBIG;
    double cand[4] = double[4](u_wrapCols > 0 ? DBIG : crossMeridian(d, 0, t),
                               u_wrapCols > 0 ? DBIG : crossMeridian(d, W.x, t), crossCone(d, 0, t), crossCone(d, W.y, t));
    for (int k = 0; k < 4; ++k) {
      if (cand[k] >= best || cand[k] > tEnd) continue;
      dvec3 q = g_cam.xyz + cand[k] * d;
      // On the wall itself the sign test of that wall is rounding: nudge a millimetre inside.
      if (insideFootprint(q + 1e-3 * d)) best = cand[k];
    }
    if (best >= DBIG) return r;
    t = best;
    tp = t + max(1e-3, 1e-6 * t);
  }
  int l = u_heightLayer.levels - 1;
  ivec2 c0 = ivec2(findColF(R, float(tp), 0, W.x), findRowF(R, float(tp), 0, W.y));
  ivec2 c = c0 >> l;
  // The exit crossings of the cell, each made only where its edge is new: a move east or west
  // keeps the row's cones; a move north or south the column's meridian, and the cone crossed
  // (the new cell's entry) gives its other crossing as that side's exit; a descent keeps the
  // edges the child shares with its parent; a climb makes all anew. tn, ts: the north and south
  // cones' next crossing (x) and the one after it (y).
  double tx = DBIG;
  dvec2 tn = dvec2(DBIG), ts = dvec2(DBIG);
  bool newX = true, newN = true, newS = true;
  for (int step = 0; step < u_stepCap; ++step) {
    r.steps = step + 1;
    ivec2 size = u_heightLayer.level[l].size;
    int west = c.x << l, east = min((c.x + 1) << l, W.x);
    int north = c.y << l, south = min((c.y + 1) << l, W.y);
    if (newX) tx = crossMeridianF(R, eastward ? east : west, t);
    if (newN) tn = crossConeF(R, north, t);
    if (newS) ts = crossConeF(R, south, t);
    double tExit = min(tx, min(tn.x, ts.x));
    float h = cellHeight(l, c);
    double s0, s1;
    if (h > -1e37 && shellIntervalF(R, h, s0, s1) && s1 >= t && s0 <= min(tExit, tEnd)) {
      double th = max(t, s0);
      float thF = float(th);
      bool descend = false;
      float area = -1.0;  // the stop's globeFaceArea, once measured (descent test, refinement)
      // The level-0 cell under the box hit (two binary searches over the cell's edges), once
      // for the tile map, the LOD rule and the refinement.
      ivec2 a0 = l > 0 ? ivec2(findColF(R, thF, west, east), findRowF(R, thF, north, south)) : c;
      if (l > 0) {
        int low = 0;
        if (!u_heightLayer.allResident) {
          low = lowLevelAt(a0);
          r.lowFetches += 1;
        }
        descend = l > low && globeLodAllowsDescent(a0.x, a0.y, double(h), l, area);
      }
      if (descend) {
        int halfSpan = 1 << (l - 1);
        ivec2 child = c * 2;
        if (west + halfSpan < east && eastOfF(R, thF, west + halfSpan) >= 0.0) child.x += 1;
        if (north + halfSpan < south && northOfF(R, thF, north + halfSpan) <= 0.0) child.y += 1;
        l -= 1;
        c = child;
        t = th;
        // The edges the child shares with the cell: their crossings after th stand.
        int cw = c.x << l, ce = min((c.x + 1) << l, W.x), cn = c.y << l, cs = min((c.y + 1) << l, W.y);
        newX = (eastward ? ce != east : cw != west) || !(tx > t);
        newN = cn != north;
        newS = cs != south;
        if (!newN) tn = crossingsAfter(tn, t);
        if (!newS) ts = crossingsAfter(ts, t);
        continue;
      }
      // §3.6 on the globe: linear refinement (bicubic is the flat and curved frames'; the host
      // refuses it here, RayCasterParams). No crossing of the refined surface: on to the next box.
      int method = TC_REFINE_NONE, steps = 0;
      if (u_refine != TC_REFINE_NONE) {
        if (u_refine == TC_REFINE_AUTO && area < 0.0) area = globeFaceArea(a0.x, a0.y, double(h));
        refineChoice(vec3(0.0), l, area, method, steps);
      }
      if (s0 >= t) th = polishShell(d, double(h), th);  // a hit on the cell's top (a descent passes its s0 on)
      double tr = th;
      vec3 q = vec3(0.0);
      bool refined = true;
      dvec3 ph = g_cam.xyz + th * d;
      if (method != TC_REFINE_NONE) {
        r.lowFetches += 8;
        GlobeLocal L = globeLocal(ph, d, h, a0);
        refined = refineLinearGlobe(L, l, c, h, th, tr, q);
        // Never a refined hit off the store's footprint (the samples outside it are stand-ins):
        // there the box hit, on the edge wall, stands.
        if (refined && tr != th && !insideFootprint(g_cam.xyz + tr * d)) {
          tr = th;
          q = vec3(L.g0, L.h0);
        }
      } else {
        // A box hit: its place within the cell, at the ray's height there (under the top on a
        // side wall).
        q = globeGridPointIn(ph, a0, s0 >= t ? h : float(shellHeight(ph, double(h))));  // on the top: h
      }
      if (refined) {
        r.hit = true;
        r.t = float(tr);
        r.tD = tr;
        r.p = q;
        r.level = l;
        r.cell = c;
        r.boxHit = tr == th;
        return r;
      }
    }
    if (tExit >= DBIG) return r;  // leaves the shell of the store for good
    t = tExit;
    ivec2 prev = c;
    newX = newN = newS = false;
    if (tExit == tx) {
      c.x += eastward ? 1 : -1;
      if (u_wrapCols > 0) c.x = (c.x + size.x) % size.x;
      newX = true;
    } else if (tExit == tn.x) {
      c.y -= 1;
      ts = dvec2(tn.y, DBIG);  // the cone just crossed is the new cell's south edge
      newN = true;
    } else {
      c.y += 1;
      tn = dvec2(ts.y, DBIG);
      newS = true;
    }
    if (outsideGrid(c, size)) return r;
    if (t > tEnd) return r;  // past the top shell or under the bottom: nothing beyond is hit
    int lPrev = l;
    climb(l, c, prev, r.lowFetches);
    if (l != lPrev) newX = newN = newS = true;
  }
  return r;  // step cap
}
