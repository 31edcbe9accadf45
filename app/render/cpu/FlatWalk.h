// The flat walk: traversal.glsl, lod.glsl and refine.glsl (linear and bicubic) in C++. Part of the
// CPU backend's kernel (app/render/CpuCaster.cpp), included there only, so the whole kernel stays
// one -O3 translation unit. Keep it in step with those shaders: test_cpu_backend compares the two
// pixel by pixel.
#pragma once

#include <algorithm>
#include <cmath>

#include "app/render/cpu/KernelBase.h"
#include "shaders/ShaderEnums.h"

namespace tc::render::cpu {

struct FlatWalk : KernelBase {
  using KernelBase::KernelBase;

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
};

}  // namespace tc::render::cpu
