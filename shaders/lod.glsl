// §3.4 l_opt: the screen-space size of a level-0 cell's box at p.

// Grid point (relative to u_camBase) -> normalised screen [0,1]^2; false behind the camera.
bool projectToScreen(vec3 g, out vec2 s) {
  vec3 rel = vec3((g.x - u_camFrac.x) * u_metresPerCell.x, -(g.y - u_camFrac.y) * u_metresPerCell.y,
                  g.z - u_camFrac.z);
  float zc = dot(rel, u_fwd);
  if (zc <= 1e-6) return false;
  s = 0.5 + 0.5 * vec2(dot(rel, u_right), dot(rel, u_up)) / (zc * u_tanHalf);
  return true;
}

float cross2(vec2 a, vec2 b) { return abs(a.x * b.y - a.y * b.x); }

// Corner kappa = (floor col, floor row, z); lambda, mu, nu one cell along x, y and one unit up.
// Paper: 2^l_opt = P / A with P = 1/(n m); pixel rule: a cell's area of about one pixel.
int lodOptimal(vec3 p) {
  if (u_lodMode == TC_LOD_EXACT) return 0;
  vec3 k = vec3(floor(p.xy), p.z);
  vec2 a, b, c, f;
  if (!projectToScreen(k, a) || !projectToScreen(k + vec3(1, 0, 0), b) ||
      !projectToScreen(k + vec3(0, 1, 0), c) || !projectToScreen(k + vec3(0, 0, 1), f))
    return 0;
  vec2 pp = b - a, q = c - a, r = f - a;
  float A = max(cross2(pp, q), max(cross2(pp, r), cross2(q, r)));
  if (A <= 0.0) return u_heightLayer.levels - 1;
  float raw = u_lodMode == TC_LOD_PAPER ? -log2(A * float(u_heightLayer.tile.x) * float(u_heightLayer.tile.y))
                                        : 0.5 * log2(1.0 / (A * float(u_imageSize.x) * float(u_imageSize.y)));
  return clamp(int(floor(raw + u_lodBias)), 0, u_heightLayer.levels - 1);
}

// The descent test of §3.4 without the logarithm: l > l_opt  <=>  raw + bias < l  <=>  A > T_l,
// with T_l = 2^(bias - l) / (n m) (paper) or 2^(2 (bias - l)) / (W H) (pixel) precomputed per
// level on the host (u_lodThreshold4). The three neighbours' camera-space positions are the
// corner's plus a constant per axis (u_camStepX/Y/Z), so one full projection is enough.
float lodThreshold(int l) { return u_lodThreshold4[l >> 2][l & 3]; }

// The largest projected face of a box corner and its three neighbours in camera space (right,
// up, forward), in normalised screen units [0,1]^2; BIG when a corner is at or behind the
// camera plane (l_opt = 0 there).
float faceArea(vec3 ca, vec3 cb, vec3 cc, vec3 cf) {
  if (min(min(ca.z, cb.z), min(cc.z, cf.z)) <= 1e-6) return BIG;
  vec2 a = ca.xy / (ca.z * u_tanHalf), b = cb.xy / (cb.z * u_tanHalf);
  vec2 c = cc.xy / (cc.z * u_tanHalf), f = cf.xy / (cf.z * u_tanHalf);
  // Screen [0,1]^2 is half of these normalised-device units per axis: areas scale by 1/4.
  vec2 pp = b - a, q = c - a, r = f - a;
  return 0.25 * max(cross2(pp, q), max(cross2(pp, r), cross2(q, r)));
}


// The level-0 box corner under p (grid point relative to u_camBase) relative to the camera, in
// metres of the frame (east, north, up).
vec3 cornerRel(vec3 p) {
  vec2 k = floor(p.xy);
  return vec3((k.x - u_camFrac.x) * u_metresPerCell.x, -(k.y - u_camFrac.y) * u_metresPerCell.y, p.z - u_camFrac.z);
}

// faceArea of the level-0 box corner under p.
float faceAreaAt(vec3 p) {
  vec3 rel = cornerRel(p);
  vec3 ca = vec3(dot(rel, u_right), dot(rel, u_up), dot(rel, u_fwd));
  return faceArea(ca, ca + u_camStepX, ca + u_camStepY, ca + u_camStepZ);
}

// The descent test at p for level l; `area` gets faceAreaAt(p) where the test measured it (else
// stays -1), for refineChoice at the same stop.
bool lodAllowsDescent(vec3 p, int l, inout float area) {
  if (u_lodMode == TC_LOD_EXACT) return true;
  if (u_lodTest == TC_LOD_TEST_DEPTH) return dot(cornerRel(p), u_fwd) < u_lodDepth4[l >> 2][l & 3];
  area = faceAreaAt(p);
  return area > lodThreshold(l);
}

// --refine auto and automatic bicubic steps at a hit on level-l cell at p: the method and the
// steps (refine.glsl). Auto: linear where the level-l cell covers more than --max-error pixels
// (its level-0 face area times 4^l above u_refineArea, the LOD rule's measure), none elsewhere.
// Steps 0: the cell's size on screen over max(--max-error, 0.25) px, 2..64 (autoRefineSteps).
// `area`: faceAreaAt(p) if the descent test measured it at this stop, else -1.
void refineChoice(vec3 p, int l, float area, out int method, out int steps) {
  method = u_refine;
  steps = u_refineSteps;
  if (method != TC_REFINE_AUTO && (method != TC_REFINE_BICUBIC || steps > 0)) return;
  float a = area >= 0.0 ? area : faceAreaAt(p);
  float cellArea = a >= BIG ? BIG : a * float(1 << (2 * l));
  if (method == TC_REFINE_AUTO) method = cellArea > u_refineArea ? TC_REFINE_LINEAR : TC_REFINE_NONE;
  if (steps <= 0) {
    float px = a >= BIG ? 1e6 : sqrt(cellArea * float(u_imageSize.x) * float(u_imageSize.y));
    float n = ceil(px / max(u_maxErrorPx, 0.25));
    steps = n >= 64.0 ? 64 : max(int(n), 2);
  }
}
