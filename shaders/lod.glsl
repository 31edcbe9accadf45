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
  if (u_lodMode == 2) return 0;
  vec3 k = vec3(floor(p.xy), p.z);
  vec2 a, b, c, f;
  if (!projectToScreen(k, a) || !projectToScreen(k + vec3(1, 0, 0), b) ||
      !projectToScreen(k + vec3(0, 1, 0), c) || !projectToScreen(k + vec3(0, 0, 1), f))
    return 0;
  vec2 pp = b - a, q = c - a, r = f - a;
  float A = max(cross2(pp, q), max(cross2(pp, r), cross2(q, r)));
  if (A <= 0.0) return u_levels - 1;
  float raw = u_lodMode == 0 ? -log2(A * float(u_tileSize.x) * float(u_tileSize.y))
                             : 0.5 * log2(1.0 / (A * float(u_imageSize.x) * float(u_imageSize.y)));
  return clamp(int(floor(raw + u_lodBias)), 0, u_levels - 1);
}
