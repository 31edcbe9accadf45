// The CPU backend: shaders/traversal.glsl, lod.glsl, refine.glsl, shade.glsl and
// colormap.glsl, line for line in C++ with GLM's GLSL types, reading the same ShaderParams. Keep
// the two in step: a change to one of those shaders' flat walk is a change here (test_cpu_backend
// compares the images pixel by pixel).
#include "app/render/CpuCaster.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <cmath>
#include <thread>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "app/render/EglContext.h"
#include "app/render/FrameParams.h"
#include "geo/Error.h"
#include "shaders/ShaderEnums.h"

namespace tc::render {

namespace {

using glm::ivec2;
using glm::vec2;
using glm::vec3;
using glm::dvec3;

constexpr float BIG = 3.0e38f;
constexpr double DBIG = 1.0e30;
constexpr int MAX_WRAPS = 2;

struct Hit {
  bool hit = false;
  float t = 0;
  vec3 p{0};
  float wrapCols = 0;
  int level = -1;
  ivec2 cell{0};
  int steps = 0;
  int lowFetches = 0;
  bool boxHit = true;
};

struct Slice {
  float z0, z1;
  vec3 c0, c1;
};

/// One frame's kernel: the parameters, the levels, the colour map. Names as in the shaders.
struct Kernel {
  const ShaderParams& u;
  const std::vector<std::vector<float>>& levels;
  std::vector<ivec2> size;  ///< per level
  std::vector<Slice> slices;

  bool outsideGrid(ivec2 c, ivec2 s) const { return c.x < 0 || c.y < 0 || c.x >= s.x || c.y >= s.y; }

  float cellHeight(int l, ivec2 c) const {
    const float h = levels[size_t(l)][size_t(c.y) * size_t(size[size_t(l)].x) + size_t(c.x)];
    return std::isnan(h) ? -BIG : h * u.heightScale;
  }

  // --- traversal.glsl ---------------------------------------------------------------------

  static bool intersectBox(vec3 o, vec3 d, vec3 lo, vec3 hi, float& tIn, float& tOut, bool& zOut) {
    tIn = 0.0f;
    tOut = BIG;
    float tzFar = BIG;
    for (int i = 0; i < 3; ++i) {
      if (d[i] == 0.0f) {
        if (o[i] < lo[i] || o[i] > hi[i]) return false;
      } else {
        float inv = 1.0f / d[i];
        float t0 = (lo[i] - o[i]) * inv, t1 = (hi[i] - o[i]) * inv;
        tIn = std::max(tIn, std::min(t0, t1));
        tOut = std::min(tOut, std::max(t0, t1));
        if (i == 2) tzFar = std::max(t0, t1);
      }
    }
    zOut = d.z != 0.0f && tOut == tzFar;
    return tIn <= tOut;
  }

  static float exitYZ(vec3 o, vec3 d, vec3 lo, vec3 hi) {
    float tOut = BIG;
    for (int i = 1; i < 3; ++i) {
      if (d[i] == 0.0f) {
        if (o[i] < lo[i] || o[i] > hi[i]) return -BIG;
      } else {
        float inv = 1.0f / d[i];
        tOut = std::min(tOut, std::max((lo[i] - o[i]) * inv, (hi[i] - o[i]) * inv));
      }
    }
    return tOut;
  }

  static float zAt(vec3 o, vec3 d, float kappa, float t) { return o.z + t * (d.z + kappa * t); }

  static bool parabolaRoots(float kappa, float b, float c, float& r0, float& r1) {
    float disc = b * b - 4.0f * kappa * c;
    if (disc < 0.0f) return false;
    float q = -0.5f * (b + (b >= 0.0f ? std::sqrt(disc) : -std::sqrt(disc)));
    float a0 = q / kappa, a1 = q != 0.0f ? c / q : 0.0f;
    r0 = std::min(a0, a1);
    r1 = std::max(a0, a1);
    return true;
  }

  static bool curvedZSlab(vec3 o, vec3 d, float kappa, float lo, float hi, float& tIn, float& tOut, bool& bottom) {
    float a0, a1, b0, b1;
    bottom = false;
    if (!parabolaRoots(kappa, d.z, o.z - hi, a0, a1) || a1 < 0.0f) return false;
    tIn = std::max(a0, 0.0f);
    tOut = a1;
    if (parabolaRoots(kappa, d.z, o.z - lo, b0, b1)) {
      if (b0 < tIn && tIn < b1) tIn = b1;
      if (b0 >= tIn && b0 < tOut) {
        tOut = b0;
        bottom = true;
      }
    }
    return tIn <= tOut;
  }

  ivec2 cellAt(vec3 p, int l, int signs, ivec2 base) const {
    vec2 f = glm::floor(vec2(p));
    ivec2 a = base + ivec2(f);
    if ((signs & 1) != 0 && p.x == f.x) a.x -= 1;
    if ((signs & 2) != 0 && p.y == f.y) a.y -= 1;
    return glm::clamp(a, ivec2(0), u.heightLayer.grid - 1) >> l;
  }

  void climb(int& l, ivec2& c, ivec2 prev) const {
    while (l < u.heightLayer.levels - 1 && (c >> 1) != (prev >> 1)) {
      l += 1;
      c >>= 1;
      prev >>= 1;
    }
    // Every level resident: no l_low.
  }

  bool traverseCopy(vec3 o, vec3 d, float kappa, ivec2 base, float& tStart, Hit& r, int& step) const {
    vec3 lo = vec3(-vec2(base), u.boxZ.x), hi = vec3(vec2(u.heightLayer.grid - base), u.boxZ.y);
    float txOut = d.x != 0.0f ? ((d.x > 0.0f ? hi.x : lo.x) - o.x) * (1.0f / d.x) : BIG;
    float tIn, tOut;
    bool zOut;
    bool inBox;
    if (kappa > 0.0f) {
      float zIn, zOutT;
      bool zBottom;
      inBox = intersectBox(vec3(o.x, o.y, lo.z), vec3(d.x, d.y, 0.0f), lo, hi, tIn, tOut, zOut) &&
              curvedZSlab(o, d, kappa, lo.z, hi.z, zIn, zOutT, zBottom);
      if (inBox) {
        tIn = std::max(tIn, zIn);
        zOut = zOutT <= tOut;
        tOut = std::min(tOut, zOutT);
        zOut = zOut && zBottom;
      }
    } else {
      inBox = intersectBox(o, d, lo, hi, tIn, tOut, zOut);
    }
    tIn = std::max(tIn, tStart);
    if (!inBox || tIn > tOut) {
      tStart = txOut;
      return txOut <= exitYZ(o, d, lo, hi);
    }
    bool bottomOut = zOut && (d.z < 0.0f || kappa > 0.0f);

    int signs = (d.x < 0.0f ? 1 : 0) | (d.y < 0.0f ? 2 : 0);
    ivec2 dir = ivec2((signs & 1) != 0 ? -1 : 1, (signs & 2) != 0 ? -1 : 1);
    ivec2 far = ivec2((signs & 1) != 0 ? 0 : 1, (signs & 2) != 0 ? 0 : 1);
    vec2 inv = vec2(d.x != 0.0f ? 1.0f / d.x : 0.0f, d.y != 0.0f ? 1.0f / d.y : 0.0f);

    int l = u.heightLayer.levels - 1;
    float t = tIn;
    ivec2 c = cellAt(o + t * d, l, signs, base);
    for (; step < u.stepCap; ++step) {
      r.steps = step + 1;
      ivec2 border = ((c + far) << l) - base;
      float tx = d.x != 0.0f ? (float(border.x) - o.x) * inv.x : BIG;
      float ty = d.y != 0.0f ? (float(border.y) - o.y) * inv.y : BIG;
      float tExit = std::max(std::min(std::min(tx, ty), tOut), t);
      float h = cellHeight(l, c);
      float zEn = glm::clamp(zAt(o, d, kappa, t), lo.z, hi.z), zEx = glm::clamp(zAt(o, d, kappa, tExit), lo.z, hi.z);
      zEx = bottomOut && tExit >= tOut ? lo.z : zEx;
      float zMin = std::min(zEn, zEx);
      float tv = kappa > 0.0f ? -d.z / (2.0f * kappa) : -1.0f;
      if (tv > t && tv < tExit) zMin = std::min(zMin, zAt(o, d, kappa, tv));
      if (zMin <= h) {
        if (zEn > h) {
          float r0, r1;
          if (kappa > 0.0f && parabolaRoots(kappa, d.z, o.z - h, r0, r1))
            t = glm::clamp(r0, t, tExit);
          else
            t += (h - zEn) / d.z;
        }
        vec3 p = o + t * d;
        if (kappa > 0.0f) p.z = glm::clamp(zAt(o, d, kappa, t), lo.z, hi.z);
        bool descend = false;
        float area = -1.0f;
        if (l > 0) descend = lodAllowsDescent(p, l, area);
        if (descend) {
          ivec2 parent = c;
          l -= 1;
          c = glm::clamp(cellAt(p, l, signs, base), parent * 2, parent * 2 + 1);
          continue;
        }
        vec3 shift = vec3(vec2(base - u.camBase), 0.0f);
        float tr = t;
        vec3 oR = vec3(o.x, o.y, o.z - kappa * t * t), dR = vec3(d.x, d.y, d.z + 2.0f * kappa * t);
        int method, steps;
        refineChoice(p, l, area, method, steps);
        r.lowFetches += method == TC_REFINE_LINEAR ? 8 : method == TC_REFINE_BICUBIC ? 16 : 0;
        bool refined = method == TC_REFINE_NONE ||
                       (method == TC_REFINE_LINEAR
                            ? refineLinear(oR + shift, dR, l, c, h, t, tr)
                            : refineBicubic(oR + shift, dR, l, c, h, t, tExit, vec2(lo.z, hi.z), steps, tr));
        vec2 q = vec2(o) + tr * vec2(d);
        if (q.x < lo.x || q.y < lo.y || q.x > hi.x || q.y > hi.y) tr = t;
        if (refined) {
          r.hit = true;
          r.t = tr;
          r.p = (tr == t ? p : oR + tr * dR) + shift;
          r.wrapCols = -shift.x;
          r.level = l;
          r.cell = c;
          r.boxHit = tr == t;
          return false;
        }
      }
      t = tExit;
      if (t >= tOut) {
        ++step;
        tStart = tOut;
        return txOut <= tOut;
      }
      ivec2 prev = c;
      if (tx <= ty) c.x += dir.x;
      if (ty <= tx) c.y += dir.y;
      if (outsideGrid(c, size[size_t(l)])) {
        ++step;
        tStart = t;
        return c.y >= 0 && c.y < size[size_t(l)].y;
      }
      climb(l, c, prev);
    }
    return false;
  }

  Hit traverse(vec3 o, vec3 d, float kappa) const {
    Hit r;
    int step = 0;
    float tStart = 0.0f;
    ivec2 base = u.camBase;
    for (int wrap = 0; traverseCopy(o, d, kappa, base, tStart, r, step) && u.wrapCols > 0 && wrap < MAX_WRAPS; ++wrap)
      base.x += d.x > 0.0f ? -u.wrapCols : u.wrapCols;
    return r;
  }

  // --- lod.glsl ---------------------------------------------------------------------------

  bool projectToScreen(vec3 g, vec2& s) const {
    vec3 rel =
        vec3((g.x - u.camFrac.x) * u.metresPerCell.x, -(g.y - u.camFrac.y) * u.metresPerCell.y, g.z - u.camFrac.z);
    float zc = glm::dot(rel, u.fwd);
    if (zc <= 1e-6f) return false;
    s = 0.5f + 0.5f * vec2(glm::dot(rel, u.right), glm::dot(rel, u.up)) / (zc * u.tanHalf);
    return true;
  }

  static float cross2(vec2 a, vec2 b) { return std::abs(a.x * b.y - a.y * b.x); }

  int lodOptimal(vec3 p) const {
    if (u.lodMode == TC_LOD_EXACT) return 0;
    vec3 k = vec3(std::floor(p.x), std::floor(p.y), p.z);
    vec2 a, b, c, f;
    if (!projectToScreen(k, a) || !projectToScreen(k + vec3(1, 0, 0), b) || !projectToScreen(k + vec3(0, 1, 0), c) ||
        !projectToScreen(k + vec3(0, 0, 1), f))
      return 0;
    vec2 pp = b - a, q = c - a, r = f - a;
    float A = std::max(cross2(pp, q), std::max(cross2(pp, r), cross2(q, r)));
    if (A <= 0.0f) return u.heightLayer.levels - 1;
    float raw = u.lodMode == TC_LOD_PAPER ? -std::log2(A * float(u.heightLayer.tile.x) * float(u.heightLayer.tile.y))
                                          : 0.5f * std::log2(1.0f / (A * float(u.imageSize.x) * float(u.imageSize.y)));
    return glm::clamp(int(std::floor(raw + u.lodBias)), 0, u.heightLayer.levels - 1);
  }

  float faceArea(vec3 ca, vec3 cb, vec3 cc, vec3 cf) const {
    if (std::min(std::min(ca.z, cb.z), std::min(cc.z, cf.z)) <= 1e-6f) return BIG;
    // As the shader's divisions, by reciprocals (GPUs divide so too): 4 divisions, not 8.
    const vec2 it = 1.0f / u.tanHalf;
    vec2 a = vec2(ca) * (it / ca.z), b = vec2(cb) * (it / cb.z);
    vec2 c = vec2(cc) * (it / cc.z), f = vec2(cf) * (it / cf.z);
    vec2 pp = b - a, q = c - a, r = f - a;
    return 0.25f * std::max(cross2(pp, q), std::max(cross2(pp, r), cross2(q, r)));
  }

  vec3 cornerRel(vec3 p) const {
    vec2 k = glm::floor(vec2(p));
    return vec3((k.x - u.camFrac.x) * u.metresPerCell.x, -(k.y - u.camFrac.y) * u.metresPerCell.y, p.z - u.camFrac.z);
  }

  float faceAreaAt(vec3 p) const {
    vec3 rel = cornerRel(p);
    vec3 ca = vec3(glm::dot(rel, u.right), glm::dot(rel, u.up), glm::dot(rel, u.fwd));
    return faceArea(ca, ca + u.camStepX, ca + u.camStepY, ca + u.camStepZ);
  }

  bool lodAllowsDescent(vec3 p, int l, float& area) const {
    if (u.lodMode == TC_LOD_EXACT) return true;
    if (u.lodTest == TC_LOD_TEST_DEPTH) return glm::dot(cornerRel(p), u.fwd) < u.lodDepth[l];
    area = faceAreaAt(p);
    return area > u.lodThreshold[l];
  }

  void refineChoice(vec3 p, int l, float area, int& method, int& steps) const {
    method = u.refine;
    steps = u.refineSteps;
    if (method != TC_REFINE_AUTO && (method != TC_REFINE_BICUBIC || steps > 0)) return;
    float a = area >= 0.0f ? area : faceAreaAt(p);
    float cellArea = a >= BIG ? BIG : a * float(1 << (2 * l));
    if (method == TC_REFINE_AUTO) method = cellArea > u.refineArea ? TC_REFINE_LINEAR : TC_REFINE_NONE;
    if (steps <= 0) {
      float px = a >= BIG ? 1e6f : std::sqrt(cellArea * float(u.imageSize.x) * float(u.imageSize.y));
      float n = std::ceil(px / std::max(u.maxErrorPx, 0.25f));
      steps = n >= 64.0f ? 64 : std::max(int(n), 2);
    }
  }

  // --- refine.glsl (linear) ---------------------------------------------------------------

  bool refineHeight(int l, ivec2 c, float& h) const {
    h = 0.0f;
    if (outsideGrid(c, size[size_t(l)])) return false;
    h = cellHeight(l, c);
    return h > -1e37f;
  }

  float refineHeightOr(int l, ivec2 c, float fallback) const {
    float h;
    return refineHeight(l, c, h) ? h : fallback;
  }

  vec2 inCell(int l, ivec2 c, vec2 pRel) const { return (pRel - vec2((c << l) - u.camBase)) / float(1 << l); }

  float bilinearRel(int l, ivec2 c, vec2 pRel, float fallback, vec2& grad) const {
    vec2 q = inCell(l, c, pRel) - 0.5f;
    vec2 f0 = glm::floor(q);
    ivec2 i = c + ivec2(f0);
    vec2 a = q - f0;
    float h00 = refineHeightOr(l, i, fallback), h10 = refineHeightOr(l, i + ivec2(1, 0), fallback);
    float h01 = refineHeightOr(l, i + ivec2(0, 1), fallback), h11 = refineHeightOr(l, i + ivec2(1, 1), fallback);
    grad = vec2(glm::mix(h10 - h00, h11 - h01, a.y), glm::mix(h01 - h00, h11 - h10, a.x)) / float(1 << l);
    return glm::mix(glm::mix(h00, h10, a.x), glm::mix(h01, h11, a.x), a.y);
  }

  bool refineLinear(vec3 o, vec3 d, int l, ivec2 c, float h, float te, float& tr) const {
    float s = float(1 << l), hxy = glm::length(vec2(d));
    float dt = hxy > 0.0f ? 0.5f * s / hxy : BIG;
    if (d.z != 0.0f) dt = std::min(dt, (u.boxZ.y - u.boxZ.x + 1.0f) / std::abs(d.z));
    if (dt >= BIG) dt = 0.5f * s;
    float t0 = te - dt, t1 = te + dt;
    vec2 g;
    float f0 = o.z + t0 * d.z - bilinearRel(l, c, vec2(o) + t0 * vec2(d), h, g);
    float f1 = o.z + t1 * d.z - bilinearRel(l, c, vec2(o) + t1 * vec2(d), h, g);
    tr = te;
    if (f0 > 0.0f && f1 <= 0.0f) {
      tr = t0 + f0 / (f0 - f1) * (t1 - t0);
      return true;
    }
    return f0 <= 0.0f;
  }

  struct Patch {
    float p[4], ts[4], tt[4];
  };

  Patch makePatch(int l, ivec2 c, float h) const {
    Patch P;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        ivec2 jn = c + ivec2(i, j);
        float nw, ne, sw, se;
        bool bnw = refineHeight(l, jn - ivec2(1, 1), nw), bne = refineHeight(l, jn - ivec2(0, 1), ne);
        bool bsw = refineHeight(l, jn - ivec2(1, 0), sw), bse = refineHeight(l, jn, se);
        float m = h;
        if (bnw) m = std::min(m, nw);
        if (bne) m = std::min(m, ne);
        if (bsw) m = std::min(m, sw);
        if (bse) m = std::min(m, se);
        float sumS = 0.0f, sumT = 0.0f;
        int nS = 0, nT = 0;
        if (bnw && bne) {
          sumS += ne - nw;
          nS++;
        }
        if (bsw && bse) {
          sumS += se - sw;
          nS++;
        }
        if (bnw && bsw) {
          sumT += sw - nw;
          nT++;
        }
        if (bne && bse) {
          sumT += se - ne;
          nT++;
        }
        P.p[i + 2 * j] = m;
        P.ts[i + 2 * j] = nS > 0 ? sumS / float(nS) : 0.0f;
        P.tt[i + 2 * j] = nT > 0 ? sumT / float(nT) : 0.0f;
      }
    return P;
  }

  static glm::vec4 hermite(float s) {
    float s2 = s * s, s3 = s2 * s;
    return glm::vec4(2.0f * s3 - 3.0f * s2 + 1.0f, -2.0f * s3 + 3.0f * s2, s3 - 2.0f * s2 + s, s3 - s2);
  }

  static float patchAt(const Patch& P, vec2 st) {
    glm::vec4 bs = hermite(st.x), bt = hermite(st.y);
    float z = 0.0f;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        int k = i + 2 * j;
        z += bs[i] * bt[j] * P.p[k] + bs[i] * bt[2 + j] * P.tt[k] + bs[2 + i] * bt[j] * P.ts[k];
      }
    return z;
  }

  bool refineBicubic(vec3 o, vec3 d, int l, ivec2 c, float h, float te, float tb, vec2 boxZ, int nSteps,
                     float& tr) const {
    Patch P = makePatch(l, c, h);
    tr = te;
    vec2 st = glm::clamp(inCell(l, c, vec2(o) + te * vec2(d)), 0.0f, 1.0f);
    float fp = glm::clamp(o.z + te * d.z, boxZ.x, boxZ.y) - glm::clamp(patchAt(P, st), boxZ.x, h);
    if (fp <= 0.0f) return true;
    float tp = te;
    for (int k = 1; k <= nSteps; ++k) {
      float tk = te + (tb - te) * float(k) / float(nSteps);
      st = glm::clamp(inCell(l, c, vec2(o) + tk * vec2(d)), 0.0f, 1.0f);
      float fk = glm::clamp(o.z + tk * d.z, boxZ.x, boxZ.y) - glm::clamp(patchAt(P, st), boxZ.x, h);
      if (fk <= 0.0f) {
        tr = tp + fp / (fp - fk) * (tk - tp);
        return true;
      }
      tp = tk;
      fp = fk;
    }
    return false;
  }

  // --- globe.glsl (in double, as there) ---------------------------------------------------

  const glm::dvec4* gEdge = nullptr;  ///< globeBuffer's edges (after its two header dvec4s)
  dvec3 gCam{0};                      ///< the camera, ECEF metres
  dvec3 gAxes{0};                     ///< a, b (metres), e^2

  glm::dvec2 colEdge(int i) const { return glm::dvec2(gEdge[std::clamp(i, 0, u.heightLayer.grid.x)]); }
  const glm::dvec4& rowEdge4(int j) const {
    return gEdge[u.heightLayer.grid.x + 1 + std::clamp(j, 0, u.heightLayer.grid.y)];
  }
  dvec3 rowEdge(int j) const { return dvec3(rowEdge4(j)); }
  double rowEdgeGridRow(int j) const { return rowEdge4(j).w; }

  double eastOf(dvec3 p, int i) const {
    glm::dvec2 sc = colEdge(i);
    return -sc.x * p.x + sc.y * p.y;
  }

  double northOfRho(dvec3 p, double rho, int j) const {
    dvec3 e = rowEdge(j);
    double z0 = -gAxes.z * e.z * e.x;
    return (p.z - z0) * e.y - e.x * rho;
  }
  double northOf(dvec3 p, int j) const { return northOfRho(p, std::sqrt(p.x * p.x + p.y * p.y), j); }

  double crossMeridian(dvec3 d, int i, double tMin) const {
    glm::dvec2 sc = colEdge(i);
    double nd = -sc.x * d.x + sc.y * d.y;
    if (nd == 0.0) return DBIG;
    double t = -(-sc.x * gCam.x + sc.y * gCam.y) / nd;
    return t > tMin ? t : DBIG;
  }

  double crossLatitudeCone(dvec3 d, double s, double c, double z0, double tMin) const {
    if (std::abs(s) >= 1.0 - 1e-15) return DBIG;
    dvec3 o = dvec3(gCam.x, gCam.y, gCam.z - z0);
    if (s == 0.0) {
      if (d.z == 0.0) return DBIG;
      double t = -o.z / d.z;
      return t > tMin ? t : DBIG;
    }
    double c2 = c * c, s2 = s * s;
    double A = d.z * d.z * c2 - s2 * (d.x * d.x + d.y * d.y);
    double B = 2.0 * (o.z * d.z * c2 - s2 * (o.x * d.x + o.y * d.y));
    double C = o.z * o.z * c2 - s2 * (o.x * o.x + o.y * o.y);
    double r0 = DBIG, r1 = DBIG;
    if (A == 0.0) {
      if (B != 0.0) r0 = -C / B;
    } else {
      double disc = B * B - 4.0 * A * C;
      if (disc < 0.0) return DBIG;
      double q = -0.5 * (B + (B >= 0.0 ? std::sqrt(disc) : -std::sqrt(disc)));
      r0 = q / A;
      r1 = q != 0.0 ? C / q : DBIG;
      if (r0 > r1) std::swap(r0, r1);
    }
    if (r0 > tMin && r0 < DBIG && (o.z + r0 * d.z) * s > 0.0) return r0;
    if (r1 > tMin && r1 < DBIG && (o.z + r1 * d.z) * s > 0.0) return r1;
    return DBIG;
  }

  double crossCone(dvec3 d, int j, double tMin) const {
    dvec3 e = rowEdge(j);
    return crossLatitudeCone(d, e.x, e.y, -gAxes.z * e.z * e.x, tMin);
  }

  bool shellInterval(dvec3 d, double hM, double& t0, double& t1) const {
    double A = gAxes.x + hM, Bz = gAxes.y + hM;
    dvec3 inv = dvec3(1.0 / A, 1.0 / A, 1.0 / Bz);
    dvec3 o = gCam * inv, v = d * inv;
    double a = glm::dot(v, v), b = glm::dot(o, v), c = glm::dot(o, o) - 1.0;
    double disc = b * b - a * c;
    if (disc < 0.0) return false;
    double r = std::sqrt(disc);
    double q = -(b + (b >= 0.0 ? r : -r));
    double x0 = q / a, x1 = q != 0.0 ? c / q : -b / a;
    t0 = std::min(x0, x1);
    t1 = std::max(x0, x1);
    return true;
  }

  int findCol(dvec3 p, int lo, int hi) const {
    while (hi - lo > 1) {
      int m = (lo + hi) / 2;
      if (eastOf(p, m) >= 0.0)
        lo = m;
      else
        hi = m;
    }
    return lo;
  }
  int findRow(dvec3 p, int lo, int hi) const {
    const double rho = std::sqrt(p.x * p.x + p.y * p.y);
    while (hi - lo > 1) {
      int m = (lo + hi) / 2;
      if (northOfRho(p, rho, m) <= 0.0)
        lo = m;
      else
        hi = m;
    }
    return lo;
  }

  vec3 camSpace(dvec3 p) const {
    vec3 rel = vec3(p - gCam);
    return vec3(glm::dot(rel, u.globeRight), glm::dot(rel, u.globeUp), glm::dot(rel, u.globeFwd));
  }
  dvec3 ecefAt(int i, int j, double hM) const {
    glm::dvec2 l = colEdge(i);
    dvec3 e = rowEdge(j);
    double r = (e.z + hM) * e.y;
    return dvec3(r * l.y, r * l.x, (e.z * (1.0 - gAxes.z) + hM) * e.x);
  }
  float globeFaceArea(int col0, int row0, double hM) const {
    vec3 ca = camSpace(ecefAt(col0, row0 + 1, hM)), cb = camSpace(ecefAt(col0 + 1, row0 + 1, hM));
    vec3 cc = camSpace(ecefAt(col0, row0, hM)), cf = camSpace(ecefAt(col0, row0 + 1, hM + 1.0));
    return faceArea(ca, cb, cc, cf);
  }
  bool globeLodAllowsDescent(int col0, int row0, double hM, int l, float& area) const {
    if (u.lodMode == TC_LOD_EXACT) return true;
    area = globeFaceArea(col0, row0, hM);
    return area > u.lodThreshold[l];
  }

  float globeMetresPerColumn(int j) const {
    dvec3 n = rowEdge(j), s = rowEdge(j + 1);
    double r = 0.5 * (n.z * n.y + s.z * s.y);
    glm::dvec2 a = colEdge(0), b = colEdge(1);
    return float(r) * std::asin(float(b.x * a.y - b.y * a.x));
  }

  bool insideFootprint(dvec3 p) const {
    ivec2 W = u.heightLayer.grid;
    bool rows = northOf(p, 0) <= 0.0 && northOf(p, W.y) >= 0.0;
    return rows && (u.wrapCols > 0 || (eastOf(p, 0) >= 0.0 && eastOf(p, W.x) <= 0.0));
  }

  vec3 globeGridPoint(dvec3 p, int west, int east, int north, int south, float h) const {
    int i = findCol(p, west, east), j = findRow(p, north, south);
    double ew = eastOf(p, i), ee = eastOf(p, i + 1);
    double nn = northOf(p, j), ns = northOf(p, j + 1);
    double fx = ew - ee != 0.0 ? std::clamp(ew / (ew - ee), 0.0, 1.0) : 0.5;
    double fy = nn - ns != 0.0 ? std::clamp(nn / (nn - ns), 0.0, 1.0) : 0.5;
    double rn = rowEdgeGridRow(j), rs = rowEdgeGridRow(j + 1);
    return vec3(float(i - u.camBase.x) + float(fx), float(rn - double(u.camBase.y) + fy * (rs - rn)), h);
  }

  double shellHeight(dvec3 p, double h) const {
    double r2 = p.x * p.x + p.y * p.y, z2 = p.z * p.z;
    for (int k = 0; k < 3; ++k) {
      double A = gAxes.x + h, B = gAxes.y + h;
      double F = r2 / (A * A) + z2 / (B * B) - 1.0;
      double dF = -2.0 * (r2 / (A * A * A) + z2 / (B * B * B));
      h -= F / dF;
    }
    return h;
  }

  struct GlobeLocal {
    vec2 g0, rate;
    float h0, climb, bend;
  };
  GlobeLocal globeLocal(dvec3 p, dvec3 d, float h, int west, int east, int north, int south, int j) const {
    GlobeLocal L;
    double hM = shellHeight(p, double(h));
    L.h0 = float(hM);
    L.g0 = vec2(globeGridPoint(p, west, east, north, south, 0.0f));
    double A = gAxes.x + hM, B = gAxes.y + hM;
    dvec3 n = glm::normalize(dvec3(p.x / (A * A), p.y / (A * A), p.z / (B * B)));
    double rho = std::sqrt(p.x * p.x + p.y * p.y);
    dvec3 east3 = rho > 0.0 ? dvec3(-p.y / rho, p.x / rho, 0.0) : dvec3(0.0, 1.0, 0.0);
    dvec3 north3 = glm::cross(n, east3);
    glm::dvec2 a = colEdge(0), b = colEdge(1);
    float dLon = std::asin(float(b.x * a.y - b.y * a.x));
    dvec3 rn = rowEdge(j), rs = rowEdge(j + 1);
    float dLat = std::asin(float(rn.x * rs.y - rn.y * rs.x));
    if (!(dLat > 0.0f)) dLat = dLon;
    double w = 1.0 - gAxes.z * n.z * n.z;
    double M = gAxes.x * (1.0 - gAxes.z) / (w * std::sqrt(w)) + hM, N = gAxes.x / std::sqrt(w) + hM;
    float de = float(glm::dot(d, east3)), dn = float(glm::dot(d, north3));
    L.rate = vec2(de / float(std::max(rho, 1.0)) / dLon, -dn / float(M) / dLat);
    L.climb = float(glm::dot(d, n));
    float hz2 = de * de + dn * dn;
    float invR = hz2 > 0.0f ? (dn * dn / float(M) + de * de / float(N)) / hz2 : 1.0f / float(N);
    L.bend = 0.5f * (1.0f - L.climb * L.climb) * invR;
    return L;
  }

  bool refineLinearGlobe(const GlobeLocal& L, int l, ivec2 c, float h, double te, double& tr, vec3& q) const {
    tr = te;
    q = vec3(L.g0, L.h0);
    float s = float(1 << l), speed = glm::length(L.rate);
    float dt = speed > 0.0f ? 0.5f * s / speed : BIG;
    if (L.climb != 0.0f) dt = std::min(dt, (u.boxZ.y - u.boxZ.x + 1.0f) / std::abs(L.climb));
    if (dt >= BIG) return true;
    vec2 grad;
    float f0 = L.h0 - dt * L.climb + dt * dt * L.bend - bilinearRel(l, c, L.g0 - dt * L.rate, h, grad);
    float f1 = L.h0 + dt * L.climb + dt * dt * L.bend - bilinearRel(l, c, L.g0 + dt * L.rate, h, grad);
    if (f0 > 0.0f && f1 <= 0.0f) {
      float sr = -dt + f0 / (f0 - f1) * 2.0f * dt;
      tr = te + double(sr);
      q = vec3(L.g0 + sr * L.rate, L.h0 + sr * L.climb + sr * sr * L.bend);
      return true;
    }
    return f0 <= 0.0f;
  }

  Hit traverseGlobe(dvec3 d, double tMin) const {
    Hit r;
    r.p = vec3(0.0f);
    ivec2 W = u.heightLayer.grid;
    double tTop0, tTop1;
    if (!shellInterval(d, double(u.boxZ.y), tTop0, tTop1) || tTop1 < 0.0) return r;
    double t = std::max(tTop0, tMin);
    double tEnd = tTop1, b0, b1;
    if (shellInterval(d, double(u.boxZ.x), b0, b1) && b1 >= t) tEnd = std::min(tEnd, std::max(b0, t));
    bool eastward = gCam.x * d.y - gCam.y * d.x > 0.0;
    dvec3 p = gCam + t * d;
    if (!insideFootprint(p)) {
      double best = DBIG;
      const double cand[4] = {u.wrapCols > 0 ? DBIG : crossMeridian(d, 0, t),
                              u.wrapCols > 0 ? DBIG : crossMeridian(d, W.x, t), crossCone(d, 0, t), crossCone(d, W.y, t)};
      for (int k = 0; k < 4; ++k) {
        if (cand[k] >= best || cand[k] > tEnd) continue;
        dvec3 q = gCam + cand[k] * d;
        if (insideFootprint(q + 1e-3 * d)) best = cand[k];
      }
      if (best >= DBIG) return r;
      t = best;
      p = gCam + (t + 1e-3) * d;
    }
    int l = u.heightLayer.levels - 1;
    ivec2 c0 = ivec2(findCol(p, 0, W.x), findRow(p, 0, W.y));
    ivec2 c = c0 >> l;
    double tx = DBIG, tn = DBIG, ts = DBIG;
    int keep = 0;  // globe.glsl: 1 the row's crossings stand, 2 the column's
    for (int step = 0; step < u.stepCap; ++step) {
      r.steps = step + 1;
      ivec2 sz = size[size_t(l)];
      int west = c.x << l, east = std::min((c.x + 1) << l, W.x);
      int north = c.y << l, south = std::min((c.y + 1) << l, W.y);
      if (keep != 2) tx = crossMeridian(d, eastward ? east : west, t);
      if (keep != 1) {
        tn = crossCone(d, north, t);
        ts = crossCone(d, south, t);
      }
      keep = 0;
      double tExit = std::min(tx, std::min(tn, ts));
      float h = cellHeight(l, c);
      double s0, s1;
      if (h > -1e37f && shellInterval(d, double(h), s0, s1) && s1 >= t && s0 <= std::min(tExit, tEnd)) {
        double th = std::max(t, s0);
        dvec3 ph = gCam + th * d;
        bool descend = false;
        float area = -1.0f;
        ivec2 a0 = l > 0 ? ivec2(findCol(ph, west, east), findRow(ph, north, south)) : c;
        if (l > 0) descend = globeLodAllowsDescent(a0.x, a0.y, double(h), l, area);  // every level resident
        if (descend) {
          int halfSpan = 1 << (l - 1);
          ivec2 child = c * 2;
          if (west + halfSpan < east && eastOf(ph, west + halfSpan) >= 0.0) child.x += 1;
          if (north + halfSpan < south && northOf(ph, north + halfSpan) <= 0.0) child.y += 1;
          l -= 1;
          c = child;
          t = th;
          continue;
        }
        int method = TC_REFINE_NONE, steps = 0;
        if (u.refine != TC_REFINE_NONE) {
          if (u.refine == TC_REFINE_AUTO && area < 0.0f) area = globeFaceArea(a0.x, a0.y, double(h));
          refineChoice(vec3(0.0f), l, area, method, steps);
        }
        double tr = th;
        vec3 q = vec3(0.0f);
        bool refined = true;
        if (method != TC_REFINE_NONE) {
          r.lowFetches += 8;
          GlobeLocal L = globeLocal(ph, d, h, west, east, north, south, a0.y);
          refined = refineLinearGlobe(L, l, c, h, th, tr, q);
          if (refined && tr != th && !insideFootprint(gCam + tr * d)) {
            tr = th;
            q = vec3(L.g0, L.h0);
          }
        } else {
          q = globeGridPoint(ph, west, east, north, south, float(shellHeight(ph, double(h))));
        }
        if (refined) {
          r.hit = true;
          r.t = float(tr);
          r.p = q;
          r.level = l;
          r.cell = c;
          r.boxHit = tr == th;
          return r;
        }
      }
      if (tExit >= DBIG) return r;
      t = tExit;
      ivec2 prev = c;
      if (tExit == tx) {
        c.x += eastward ? 1 : -1;
        if (u.wrapCols > 0) c.x = (c.x + sz.x) % sz.x;
        keep = 1;
      } else if (tExit == tn) {
        c.y -= 1;
        keep = 2;
      } else {
        c.y += 1;
        keep = 2;
      }
      if (outsideGrid(c, sz)) return r;
      if (t > tEnd) return r;
      const int lPrev = l;
      climb(l, c, prev);
      if (l != lPrev) keep = 0;
    }
    return r;
  }

  // --- colorlayer.glsl (every level in memory: no tile map, l_low 0) ------------------------

  struct ColorLevels {
    const std::vector<std::vector<uint32_t>>* texels = nullptr;  ///< [level][row * width + col], RGBA8 sRGB
    std::vector<ivec2> size;                                     ///< per level
  };
  std::vector<ColorLevels> colors{};
  const float* srgbLut = nullptr;  ///< sRGB byte -> linear (what an SRGB8_ALPHA8 texelFetch returns)

  ivec2 colorWrapX(int k, int l, ivec2 c) const {
    ivec2 n = colors[size_t(k)].size[size_t(l)];
    if (u.color[k].wrap != 0) c.x = c.x - n.x * int(std::floor(float(c.x) / float(n.x)));
    return c;
  }

  glm::vec4 colorTexel(int k, int l, ivec2 c) const {
    c = colorWrapX(k, l, c);
    const ivec2 n = colors[size_t(k)].size[size_t(l)];
    if (outsideGrid(c, n)) return glm::vec4(0.0f);
    const uint32_t t = (*colors[size_t(k)].texels)[size_t(l)][size_t(c.y) * size_t(n.x) + size_t(c.x)];
    const auto* b = reinterpret_cast<const uint8_t*>(&t);
    return glm::vec4(srgbLut[b[0]], srgbLut[b[1]], srgbLut[b[2]], float(b[3]) / 255.0f);
  }

  glm::vec4 colorBilinear(int k, int l, vec2 uv) const {
    vec2 q = uv / float(1 << l) - 0.5f;
    ivec2 i0 = ivec2(glm::floor(q));
    vec2 f = q - vec2(i0);
    glm::vec4 a = glm::mix(colorTexel(k, l, i0), colorTexel(k, l, i0 + ivec2(1, 0)), f.x);
    glm::vec4 b = glm::mix(colorTexel(k, l, i0 + ivec2(0, 1)), colorTexel(k, l, i0 + ivec2(1, 1)), f.x);
    return glm::mix(a, b, f.y);
  }

  glm::vec4 colorAt(int k, vec3 p, float t, float& lTex) const {
    glm::vec4 m = u.color[k].affine;
    vec2 uv = vec2(m.x * p.x + m.y, m.z * p.y + m.w);
    float footprint = std::max(t * u.pixelAngle, 1e-6f);
    int nLevels = u.color[k].pyramid.levels;
    lTex = glm::clamp(std::log2(footprint / u.color[k].texelMetres), 0.0f, float(nLevels - 1));
    int l0 = int(std::floor(lTex));
    float f = lTex - float(l0);
    int l1 = std::min(l0 + 1, nLevels - 1);
    glm::vec4 c0 = colorBilinear(k, l0, uv);
    return f > 0.0f && l1 != l0 ? glm::mix(c0, colorBilinear(k, l1, uv), f) : c0;
  }

  vec3 colorStack(vec3 base, vec3 p, float t, float& lTex) const {
    lTex = -1.0f;
    for (int k = 0; k < u.colorCount; ++k) {
      float w = u.color[k].opacity;
      if (w <= 0.0f) continue;
      float lk;
      glm::vec4 c = colorAt(k, p, t, lk);
      base = glm::mix(base, vec3(c), glm::clamp(w * c.a, 0.0f, 1.0f));
      lTex = lk;
    }
    return base;
  }

  // --- colormap.glsl, shade.glsl ----------------------------------------------------------

  static vec3 srgbToLinear(vec3 c) {
    vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = c[i] > 0.04045f ? std::pow((c[i] + 0.055f) / 1.055f, 2.4f) : c[i] / 12.92f;
    return r;
  }

  static vec3 hsvToRgb(vec3 c) {
    const glm::vec4 K = glm::vec4(1.0f, 2.0f / 3.0f, 1.0f / 3.0f, 3.0f);
    vec3 p = glm::abs(glm::fract(vec3(c.x / 360.0f) + vec3(K)) * 6.0f - vec3(K.w));
    return c.z * glm::mix(vec3(K.x), glm::clamp(p - vec3(K.x), 0.0f, 1.0f), c.y);
  }

  vec3 colormap(float hM) const {
    if (u.cmapCount == 0) return vec3(0.5f);
    if (hM < slices[0].z0) return u.cmapBelow;
    if (hM > slices[size_t(u.cmapCount - 1)].z1) return u.cmapAbove;
    int lo = 0, hi = u.cmapCount - 1;
    while (lo < hi) {
      int mid = (lo + hi + 1) >> 1;
      if (slices[size_t(mid)].z0 <= hM)
        lo = mid;
      else
        hi = mid - 1;
    }
    const Slice& s = slices[size_t(lo)];
    float f = s.z1 > s.z0 ? glm::clamp((hM - s.z0) / (s.z1 - s.z0), 0.0f, 1.0f) : 0.0f;
    vec3 c = glm::mix(s.c0, s.c1, f);
    if (u.cmapModel == TC_CMAP_SRGB_RGB) return srgbToLinear(glm::clamp(c, 0.0f, 1.0f));
    if (u.cmapModel == TC_CMAP_HSV) return srgbToLinear(glm::clamp(hsvToRgb(c), 0.0f, 1.0f));
    return c;
  }

  static vec3 levelColour(int l) {
    static const vec3 pal[12] = {vec3(0.90f, 0.10f, 0.10f), vec3(1.00f, 0.50f, 0.00f), vec3(1.00f, 0.90f, 0.10f),
                                 vec3(0.30f, 0.80f, 0.20f), vec3(0.10f, 0.80f, 0.80f), vec3(0.15f, 0.35f, 0.95f),
                                 vec3(0.55f, 0.20f, 0.85f), vec3(0.95f, 0.30f, 0.75f), vec3(0.55f, 0.35f, 0.15f),
                                 vec3(0.50f, 0.55f, 0.10f), vec3(0.05f, 0.45f, 0.45f), vec3(0.60f, 0.60f, 0.60f)};
    return srgbToLinear(pal[glm::clamp(l, 0, 11)]);
  }

  vec3 stepsColour(int steps) const {
    float t = glm::clamp(std::log2(1.0f + float(steps)) / std::log2(1.0f + float(u.stepCap)), 0.0f, 1.0f) * 4.0f;
    static const vec3 ramp[5] = {vec3(0.0f), vec3(0.1f, 0.2f, 0.9f), vec3(0.9f, 0.1f, 0.1f), vec3(1.0f, 0.9f, 0.1f),
                                 vec3(1.0f)};
    int i = std::min(int(t), 3);
    return srgbToLinear(glm::mix(ramp[i], ramp[i + 1], t - float(i)));
  }

  float neighbourHeight(int l, ivec2 c, float fallback) const {
    if (outsideGrid(c, size[size_t(l)])) return fallback;
    float h = cellHeight(l, c);
    return h < -1e37f ? fallback : h;
  }

  vec3 shadeHit(const Hit& h, ivec2 px) const {
    float hc = cellHeight(h.level, h.cell);
    float hw = neighbourHeight(h.level, h.cell - ivec2(1, 0), hc);
    float he = neighbourHeight(h.level, h.cell + ivec2(1, 0), hc);
    float hn = neighbourHeight(h.level, h.cell - ivec2(0, 1), hc);
    float hs = neighbourHeight(h.level, h.cell + ivec2(0, 1), hc);
    float s = float(1 << h.level);
    vec2 mpc = u.metresPerCell;
    if (u.globe != 0) mpc.x = globeMetresPerColumn(int(std::floor(h.p.y)) + u.camBase.y);
    vec2 grad = vec2((he - hw) / (2.0f * s * mpc.x), (hn - hs) / (2.0f * s * mpc.y));
    if (u.refine != TC_REFINE_NONE && !h.boxHit) {
      vec2 g;
      bilinearRel(h.level, h.cell, vec2(h.p), hc, g);
      grad = vec2(g.x / mpc.x, -g.y / mpc.y);
      hc = h.p.z;
    }
    vec3 n = glm::normalize(vec3(-grad, 1.0f));
    float lambert = std::max(glm::dot(n, u.sunDir), 0.0f);
    bool textured = u.colorCount > 0 && (u.mode == TC_MODE_TEXTURED || u.mode == TC_MODE_L_TEX ||
                                         (u.mode == TC_MODE_SPLIT && px.x < u.imageSize.x / 2));
    vec3 albedo;
    if (textured) {
      float lTex;
      albedo = colorStack(colormap(hc / u.heightScale), h.p, h.t, lTex);
      if (u.mode == TC_MODE_L_TEX) albedo = lTex < 0.0f ? vec3(0.5f) : levelColour(int(std::floor(lTex + 0.5f)));
    } else {
      albedo = u.mode == TC_MODE_L_LOW   ? levelColour(0)  // every level resident: l_low = 0
               : u.mode == TC_MODE_L_OPT ? levelColour(lodOptimal(h.p + vec3(h.wrapCols, 0.0f, 0.0f)))
                                         : colormap(hc / u.heightScale);
    }
    return u.shade != 0 ? albedo * (u.ambient + (1.0f - u.ambient) * lambert) : albedo;
  }

  static vec3 sky(vec3 dLocal) {
    float e = glm::clamp(dLocal.z, -1.0f, 1.0f);
    vec3 horizon = vec3(0.60f, 0.72f, 0.85f), zenith = vec3(0.10f, 0.25f, 0.55f), ground = vec3(0.05f, 0.06f, 0.08f);
    return e >= 0.0f ? glm::mix(horizon, zenith, std::pow(e, 0.6f)) : glm::mix(horizon, ground, std::pow(-e, 0.4f));
  }

  // --- raycast.comp -----------------------------------------------------------------------

  /// Pixel px: the hit, the info and the linear colour (before the display transform).
  void castPixel(ivec2 px, float* hitOut, float* infoOut, vec3& linear) const {
    vec2 s = (2.0f * (vec2(px) + 0.5f) / vec2(u.imageSize) - 1.0f) * vec2(1.0f, -1.0f) * u.tanHalf;
    vec3 dLocal = glm::normalize(u.fwd + s.x * u.right + s.y * u.up);
    Hit h;
    if (u.globe != 0) {
      h = traverseGlobe(glm::normalize(dvec3(u.globeFwd + s.x * u.globeRight + s.y * u.globeUp)), 0.0);
    } else {
      vec3 d = vec3(dLocal.x / u.metresPerCell.x, -dLocal.y / u.metresPerCell.y, dLocal.z);
      float kappa = u.curveE * dLocal.x * dLocal.x + u.curveN * dLocal.y * dLocal.y;
      h = traverse(u.camFrac, d, kappa);
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    if (h.hit) {
      hitOut[0] = h.p.x;
      hitOut[1] = h.p.y;
      hitOut[2] = h.p.z / u.heightScale;
      hitOut[3] = h.t;
      infoOut[0] = float(h.level);
      infoOut[1] = float(h.steps);
      infoOut[2] = 1.0f;
      infoOut[3] = float(h.lowFetches);
      linear = u.mode == TC_MODE_STEPS ? stepsColour(h.steps) : shadeHit(h, px);
    } else {
      hitOut[0] = hitOut[1] = hitOut[2] = hitOut[3] = nan;
      infoOut[0] = nan;
      infoOut[1] = float(h.steps);
      infoOut[2] = 0.0f;
      infoOut[3] = float(h.lowFetches);
      linear = u.mode == TC_MODE_STEPS ? stepsColour(h.steps) : sky(dLocal);
    }
  }
};

}  // namespace

CpuCaster::CpuCaster(const clipmap::Store& store, const RenderOptions& options, int threads, uint64_t maxBytes)
    : store_(store), opt_(options) {
  const clipmap::Manifest& m = store.manifest();
  opt_.earth = earthFor(opt_, m.georef());  // auto: the globe for a geographic store, as RayCaster
  const auto refuse = [&](const std::string& what) {
    throw Error("--backend cpu: " + what + " (give --backend gl where a GL 4.5 device is)");
  };
  if (opt_.traversal == Traversal::March) refuse("no --traversal march (bench sweep's baseline)");
  // The colour layers a draping mode reads, opened before anything is read (the memory check counts them).
  if (needsColorLayer(opt_.mode)) {
    layerChoices_ = drawnColorLayers(opt_, store.path());
    for (const LayerChoice& c : layerChoices_) {
      ColorLayer layer{std::make_unique<clipmap::Store>(openColorLayerStore(store.path(), c.name)), {}, {}};
      layer.align = colorAlignment(m, layer.store->manifest());
      colors_.push_back(std::move(layer));
    }
  }
  uint64_t bytes = 0;
  for (const clipmap::LevelInfo& li : m.levels) bytes += uint64_t(li.width) * uint64_t(li.height) * sizeof(float);
  for (const ColorLayer& c : colors_)
    for (const clipmap::LevelInfo& li : c.store->manifest().levels)
      bytes += uint64_t(li.width) * uint64_t(li.height) * sizeof(uint32_t);
  if (bytes > maxBytes) {
    char b[160];
    std::snprintf(b, sizeof b, "%s: every level in memory takes %.1f GiB, more than the CPU backend's %.1f GiB",
                  store.path().c_str(), double(bytes) / double(1u << 30), double(maxBytes) / double(1u << 30));
    throw Error(std::string(b) + " (give --backend gl, which streams)");
  }
  threads_ = threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
  levels_.resize(m.levels.size());
  for (size_t l = 0; l < m.levels.size(); ++l) levels_[l] = store.readLevel(int(l));
  for (ColorLayer& c : colors_)
    for (int l = 0; l < c.store->manifest().levelCount(); ++l) c.levels.push_back(c.store->readLevelRgba8(l));
  if (opt_.earth == EarthModel::Globe && m.georef().crs().kind == geo::CrsKind::Geographic)
    globe_ = globeBuffer(m.georef());
  display_ = std::make_unique<DisplayTransform>(opt_.display, DisplayTransform::Use::Cpu);
}

CpuCaster::~CpuCaster() = default;

FrameModel CpuCaster::frameModel(const geo::Camera& cam) const {
  const clipmap::Manifest& m = store_.manifest();
  const FrameModel f = render::frameModel(opt_.earth, m.georef(), m.hMinM * opt_.heightScale,
                                          m.hMaxM * opt_.heightScale, cam, opt_.maxErrorPx);
  return f;
}

std::string CpuCaster::describe() const {
  return "CPU backend, " + std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
}

Frame CpuCaster::render(const geo::Camera& cam) {
  const auto t0 = std::chrono::steady_clock::now();
  const clipmap::Manifest& m = store_.manifest();
  const int stepCap = opt_.stepCap > 0 ? opt_.stepCap : 2 * std::max(m.tileW, m.tileH);
  ShaderParams p = frameParams(m, opt_, cam, frameModel(cam), std::nullopt, stepCap);
  p.heightLayer.grid = {int(m.width), int(m.height)};
  p.heightLayer.tile = {m.tileW, m.tileH};
  p.heightLayer.levels = m.levelCount();
  p.heightLayer.allResident = 1;
  const layers::Colormap cm = frameColormap(m, opt_, std::nullopt);
  p.cmapCount = int(cm.slices.size());
  p.cmapModel = int(cm.model);
  p.cmapBelow = {cm.below[0], cm.below[1], cm.below[2]};
  p.cmapAbove = {cm.above[0], cm.above[1], cm.above[2]};
  p.colorCount = int(colors_.size());
  p.pixelAngle = pixelAngle(cam);
  for (size_t i = 0; i < colors_.size(); ++i) {
    p.color[i] = colorLayerParams(colors_[i].align, layerChoices_[i], cam);
    const clipmap::Manifest& lm = colors_[i].store->manifest();
    LayerParams& lp = p.color[i].pyramid;
    lp.grid = {int(lm.width), int(lm.height)};
    lp.tile = {lm.tileW, lm.tileH};
    lp.levels = lm.levelCount();
    lp.allResident = 1;
    for (int l = 0; l < lm.levelCount(); ++l)
      lp.level[l].size = {int(lm.levels[size_t(l)].width), int(lm.levels[size_t(l)].height)};
  }
  Kernel k{p, levels_, {}, {}};
  static const std::array<float, 256> kSrgb = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = double(i) / 255.0;
      t[size_t(i)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  k.srgbLut = kSrgb.data();
  for (const ColorLayer& c : colors_) {
    Kernel::ColorLevels cl;
    cl.texels = &c.levels;
    for (const clipmap::LevelInfo& li : c.store->manifest().levels) cl.size.push_back({int(li.width), int(li.height)});
    k.colors.push_back(std::move(cl));
  }
  for (const clipmap::LevelInfo& li : m.levels) k.size.push_back({int(li.width), int(li.height)});
  if (p.globe != 0) {
    // globe.glsl's buffer: a, b, e^2 in its second header dvec4, the edges after; the camera per frame.
    k.gEdge = reinterpret_cast<const glm::dvec4*>(globe_.data() + 8);
    k.gAxes = {globe_[4], globe_[5], globe_[6]};
    k.gCam = globeFrame(m.georef(), cam).posEcef;
  }
  for (const layers::ColorSlice& s : cm.slices)
    k.slices.push_back({float(s.z0), float(s.z1), {s.c0[0], s.c0[1], s.c0[2]}, {s.c1[0], s.c1[1], s.c1[2]}});

  Frame f;
  f.width = cam.width;
  f.height = cam.height;
  const size_t n = size_t(cam.width) * size_t(cam.height);
  f.hit.resize(n * 4);
  f.info.resize(n * 4);
  f.rgba.resize(n * 4);
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  // Rows handed out one at a time (a row's cost varies from sky to grazing terrain).
  std::atomic<int> nextRow{0};
  auto work = [&] {
    std::vector<float> rgb(size_t(cam.width) * 3);
    for (int y; (y = nextRow.fetch_add(1)) < cam.height;) {
      for (int x = 0; x < cam.width; ++x) {
        const size_t i = size_t(y) * size_t(cam.width) + size_t(x);
        vec3 c;
        k.castPixel({x, y}, &f.hit[4 * i], &f.info[4 * i], c);
        if (p.mode == TC_MODE_SPLIT && std::abs(x - cam.width / 2) < 1) c = vec3(1.0f);
        rgb[3 * size_t(x)] = c.x;
        rgb[3 * size_t(x) + 1] = c.y;
        rgb[3 * size_t(x) + 2] = c.z;
      }
      display_->applyCpu(rgb.data(), cam.width);
      for (int x = 0; x < cam.width; ++x) {
        const size_t i = size_t(y) * size_t(cam.width) + size_t(x);
        for (int ch = 0; ch < 3; ++ch)
          f.rgba[4 * i + size_t(ch)] =
              uint8_t(std::lround(std::clamp(rgb[3 * size_t(x) + size_t(ch)], 0.0f, 1.0f) * 255.0f));
        f.rgba[4 * i + 3] = 255;
        // Positions relative to the camera's integer cell, as the shader writes them: add it back in double.
        if (!std::isnan(f.hit[4 * i])) {
          f.hit[4 * i + 0] = float(double(f.hit[4 * i + 0]) + bx);
          f.hit[4 * i + 1] = float(double(f.hit[4 * i + 1]) + by);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  f.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

RenderOptions cpuBackendOptions(RenderOptions ro) {
  ro.streaming = false;
  return ro;
}

bool glAvailable() {
  try {
    EglContext ctx;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace tc::render
