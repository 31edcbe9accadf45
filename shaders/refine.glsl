// §3.6 surface refinement after the box hit at the level where the walk stops (DESIGN.md
// "Refinement"; the CPU reference's app/reference/Refine.h states the same rules):
// linear = the ray against the line between two bilinear samples half a cell before and after
// the hit; bicubic = a Hermite patch per cell (corner heights the min of four cells, one-sided
// differences as corner tangents shared by the patches that meet there, zero twist), clamped into
// the cell's box, marched in nSteps fixed steps (--refine-steps, or lod.glsl's refineChoice). No crossing: the walk goes on.

// Height of level-l cell c for refinement; false outside the grid, for nodata, not resident.
bool refineHeight(int l, ivec2 c, out float h) {
  h = 0.0;
  if (outsideGrid(c, u_heightLayer.level[l].size)) return false;
  if (!u_heightLayer.allResident && lowLevelAt(c << l) > l) return false;
  h = cellHeight(l, c);
  return h > -1e37;
}

float refineHeightOr(int l, ivec2 c, float fallback) {
  float h;
  return refineHeight(l, c, h) ? h : fallback;
}

// Position relative to the corner of level-l cell c, in level-l cells (small numbers: no
// precision lost to large absolute grid coordinates).
vec2 inCell(int l, ivec2 c, vec2 pRel) { return (pRel - vec2((c << l) - u_camBase)) / float(1 << l); }

// Bilinear interpolant of the cell-centre samples around pRel; missing samples take `fallback`.
float bilinearRel(int l, ivec2 c, vec2 pRel, float fallback, out vec2 grad) {
  vec2 q = inCell(l, c, pRel) - 0.5;
  vec2 f0 = floor(q);
  ivec2 i = c + ivec2(f0);
  vec2 a = q - f0;
  float h00 = refineHeightOr(l, i, fallback), h10 = refineHeightOr(l, i + ivec2(1, 0), fallback);
  float h01 = refineHeightOr(l, i + ivec2(0, 1), fallback), h11 = refineHeightOr(l, i + ivec2(1, 1), fallback);
  grad = vec2(mix(h10 - h00, h11 - h01, a.y), mix(h01 - h00, h11 - h10, a.x)) / float(1 << l);
  return mix(mix(h00, h10, a.x), mix(h01, h11, a.x), a.y);
}

bool refineLinear(vec3 o, vec3 d, int l, ivec2 c, float h, float te, out float tr) {
  float s = float(1 << l), hxy = length(d.xy);
  float dt = hxy > 0.0 ? 0.5 * s / hxy : BIG;
  if (d.z != 0.0) dt = min(dt, (u_boxZ.y - u_boxZ.x + 1.0) / abs(d.z));
  if (dt >= BIG) dt = 0.5 * s;
  float t0 = te - dt, t1 = te + dt;
  vec2 g;
  float f0 = o.z + t0 * d.z - bilinearRel(l, c, o.xy + t0 * d.xy, h, g);
  float f1 = o.z + t1 * d.z - bilinearRel(l, c, o.xy + t1 * d.xy, h, g);
  tr = te;
  if (f0 > 0.0 && f1 <= 0.0) {
    tr = t0 + f0 / (f0 - f1) * (t1 - t0);
    return true;
  }
  return f0 <= 0.0;  // under the surface already: the box hit stands
}

// The Hermite patch of cell c: p[i][j] corner heights, ts / tt corner tangents along s (east)
// and t (south), i = s end, j = t end.
struct Patch {
  float p[4], ts[4], tt[4];  // index i + 2 j
};

Patch makePatch(int l, ivec2 c, float h) {
  Patch P;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      ivec2 jn = c + ivec2(i, j);  // junction between cells jn - 1 and jn
      float nw, ne, sw, se;
      bool bnw = refineHeight(l, jn - ivec2(1, 1), nw), bne = refineHeight(l, jn - ivec2(0, 1), ne);
      bool bsw = refineHeight(l, jn - ivec2(1, 0), sw), bse = refineHeight(l, jn, se);
      float m = h;
      if (bnw) m = min(m, nw);
      if (bne) m = min(m, ne);
      if (bsw) m = min(m, sw);
      if (bse) m = min(m, se);
      float sumS = 0.0, sumT = 0.0;
      int nS = 0, nT = 0;
      if (bnw && bne) { sumS += ne - nw; nS++; }
      if (bsw && bse) { sumS += se - sw; nS++; }
      if (bnw && bsw) { sumT += sw - nw; nT++; }
      if (bne && bse) { sumT += se - ne; nT++; }
      P.p[i + 2 * j] = m;
      P.ts[i + 2 * j] = nS > 0 ? sumS / float(nS) : 0.0;
      P.tt[i + 2 * j] = nT > 0 ? sumT / float(nT) : 0.0;
    }
  return P;
}

vec4 hermite(float s) {
  float s2 = s * s, s3 = s2 * s;
  return vec4(2.0 * s3 - 3.0 * s2 + 1.0, -2.0 * s3 + 3.0 * s2, s3 - 2.0 * s2 + s, s3 - s2);
}

float patchAt(Patch P, vec2 st) {
  vec4 bs = hermite(st.x), bt = hermite(st.y);
  float z = 0.0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      int k = i + 2 * j;
      z += bs[i] * bt[j] * P.p[k] + bs[i] * bt[2 + j] * P.tt[k] + bs[2 + i] * bt[j] * P.ts[k];
    }
  return z;
}

bool refineBicubic(vec3 o, vec3 d, int l, ivec2 c, float h, float te, float tb, vec2 boxZ, int nSteps, out float tr) {
  Patch P = makePatch(l, c, h);
  tr = te;
  vec2 st = clamp(inCell(l, c, o.xy + te * d.xy), 0.0, 1.0);
  float fp = clamp(o.z + te * d.z, boxZ.x, boxZ.y) - clamp(patchAt(P, st), boxZ.x, h);
  if (fp <= 0.0) return true;
  float tp = te;
  for (int k = 1; k <= nSteps; ++k) {
    float tk = te + (tb - te) * float(k) / float(nSteps);
    st = clamp(inCell(l, c, o.xy + tk * d.xy), 0.0, 1.0);
    float fk = clamp(o.z + tk * d.z, boxZ.x, boxZ.y) - clamp(patchAt(P, st), boxZ.x, h);
    if (fk <= 0.0) {
      tr = tp + fp / (fp - fk) * (tk - tp);
      return true;
    }
    tp = tk;
    fp = fk;
  }
  return false;
}
