// The globe walk: globe.glsl in C++, in double as there. Part of the CPU backend's kernel
// (app/render/CpuCaster.cpp), included there only, so the whole kernel stays one -O3 translation
// unit. Keep it in step with shaders/globe.glsl: test_cpu_backend compares the two pixel by pixel.
#pragma once

#include <algorithm>
#include <cmath>

#include "app/render/cpu/FlatWalk.h"

namespace tc::render::cpu {

struct GlobeWalk : FlatWalk {
  using FlatWalk::FlatWalk;

  // --- globe.glsl (in double, as there) ---------------------------------------------------

  const glm::dvec4* gEdge = nullptr;  ///< globeBuffer's edges (after its two header dvec4s)
  dvec3 gCam{0};                      ///< the camera, ECEF metres
  double gCamShellH = 0;              ///< its shell height (globe.glsl's g_cam.w)
  dvec3 gAxes{0};                     ///< a, b (metres), e^2
  const glm::vec4* gRel = nullptr;    ///< globeRelTable's, this frame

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

  // --- globe.glsl's float tests, relative to the camera ----------------------------------------

  struct RayF {
    vec3 d;
    float P, Q, rho2, z2;
  };
  RayF rayF(dvec3 d) const {
    RayF R;
    R.d = vec3(d);
    R.P = float(gCam.x * d.x + gCam.y * d.y);
    R.Q = float(gCam.z * d.z);
    vec3 c = vec3(gCam);
    R.rho2 = c.x * c.x + c.y * c.y;
    R.z2 = c.z * c.z;
    return R;
  }
  const glm::vec4& colRel(int i) const { return gRel[std::clamp(i, 0, u.heightLayer.grid.x)]; }
  const glm::vec4& rowRel(int j) const {
    return gRel[u.heightLayer.grid.x + 1 + std::clamp(j, 0, u.heightLayer.grid.y)];
  }
  float eastOfF(const RayF& R, float t, int i) const {
    const glm::vec4& e = colRel(i);
    return e.x + t * (e.z * R.d.y - e.y * R.d.x);
  }
  float northOfF(const RayF& R, float t, int j) const {
    const glm::vec4& e = rowRel(j);
    if (e.w == 0.0f) return e.z > 0.0f ? -1.0f : 1.0f;
    float zz = e.y + t * R.d.z;
    if (e.z == 0.0f) return zz;
    float c2 = e.w * e.w, s2 = e.z * e.z;
    float A = R.d.z * R.d.z * c2 - s2 * (R.d.x * R.d.x + R.d.y * R.d.y);
    float B = 2.0f * (e.y * R.d.z * c2 - s2 * R.P);
    float f = e.x + t * (B + t * A);
    if (e.z > 0.0f) return zz <= 0.0f ? -1.0f : f;
    return zz >= 0.0f ? 1.0f : -f;
  }
  double crossMeridianF(const RayF& R, int i, double tMin) const {
    const glm::vec4& e = colRel(i);
    float nd = e.z * R.d.y - e.y * R.d.x;
    if (nd == 0.0f) return DBIG;
    double t = double(-e.x / nd);
    return t > tMin ? t : DBIG;
  }
  dvec2 crossConeF(const RayF& R, int j, double tMin) const {  // globe.glsl: the next two crossings
    const glm::vec4& e = rowRel(j);
    if (e.w == 0.0f) return dvec2(DBIG);
    if (e.z == 0.0f) {
      if (R.d.z == 0.0f) return dvec2(DBIG);
      double t = double(-e.y / R.d.z);
      return dvec2(t > tMin ? t : DBIG, DBIG);
    }
    float c2 = e.w * e.w, s2 = e.z * e.z;
    float A = R.d.z * R.d.z * c2 - s2 * (R.d.x * R.d.x + R.d.y * R.d.y);
    float B = 2.0f * (e.y * R.d.z * c2 - s2 * R.P);
    float C = e.x;
    float r0 = BIG, r1 = BIG;
    if (A == 0.0f) {
      if (B != 0.0f) r0 = -C / B;
    } else {
      float disc = B * B - 4.0f * A * C;
      if (disc < 0.0f) return dvec2(DBIG);
      float sq = std::sqrt(disc);
      float q = -0.5f * (B + (B >= 0.0f ? sq : -sq));
      r0 = q / A;
      r1 = q != 0.0f ? C / q : BIG;
      if (r0 > r1) std::swap(r0, r1);
    }
    const bool ok1 = r1 < BIG && (e.y + r1 * R.d.z) * e.z > 0.0f;
    if (double(r0) > tMin && r0 < BIG && (e.y + r0 * R.d.z) * e.z > 0.0f)
      return dvec2(double(r0), ok1 && r1 > r0 ? double(r1) : DBIG);
    return dvec2(ok1 && double(r1) > tMin ? double(r1) : DBIG, DBIG);
  }
  static dvec2 crossingsAfter(dvec2 c, double t) { return c.x > t ? c : dvec2(c.y > t ? c.y : DBIG, DBIG); }
  bool shellIntervalF(const RayF& R, float hM, double& t0, double& t1) const {
    float a = float(gAxes.x), b = float(gAxes.y), hc = float(gCamShellH);
    float A = a + hM, Bz = b + hM, Ac = a + hc, Bc = b + hc;
    float k = (A / Bz) * (A / Bz);
    float dh = float(gCamShellH - double(hM));
    float c = dh * (R.rho2 * (2.0f * a + hM + hc) / (Ac * Ac) + k * R.z2 * (2.0f * b + hM + hc) / (Bc * Bc));
    float aa = R.d.x * R.d.x + R.d.y * R.d.y + k * R.d.z * R.d.z, bb = R.P + k * R.Q;
    float disc = bb * bb - aa * c;
    if (disc < 0.0f) return false;
    float r = std::sqrt(disc);
    float q = -(bb + (bb >= 0.0f ? r : -r));
    float x0 = q / aa, x1 = q != 0.0f ? c / q : -bb / aa;
    t0 = double(std::min(x0, x1));
    t1 = double(std::max(x0, x1));
    return true;
  }
  double polishShell(dvec3 d, double hM, double t) const {
    double iA = 1.0 / (gAxes.x + hM), iB = 1.0 / (gAxes.y + hM);
    double iA2 = iA * iA, iB2 = iB * iB;
    dvec3 p = gCam + t * d;
    double F = (p.x * p.x + p.y * p.y) * iA2 + p.z * p.z * iB2 - 1.0;
    double dF = 2.0 * ((p.x * d.x + p.y * d.y) * iA2 + p.z * d.z * iB2);
    if (dF == 0.0) return t;
    double step = F / dF;
    return std::abs(step) <= 1e-5 * std::abs(t) + 1e-3 ? t - step : t;
  }
  int findColF(const RayF& R, float t, int lo, int hi) const {
    while (hi - lo > 1) {
      int m = (lo + hi) / 2;
      if (eastOfF(R, t, m) >= 0.0f)
        lo = m;
      else
        hi = m;
    }
    return lo;
  }
  int findRowF(const RayF& R, float t, int lo, int hi) const {
    while (hi - lo > 1) {
      int m = (lo + hi) / 2;
      if (northOfF(R, t, m) <= 0.0f)
        lo = m;
      else
        hi = m;
    }
    return lo;
  }
  bool insideFootprintF(const RayF& R, float t) const {
    ivec2 W = u.heightLayer.grid;
    bool rows = northOfF(R, t, 0) <= 0.0f && northOfF(R, t, W.y) >= 0.0f;
    return rows && (u.wrapCols > 0 || (eastOfF(R, t, 0) >= 0.0f && eastOfF(R, t, W.x) <= 0.0f));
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
    const RayF R = rayF(d);
    double tTop0, tTop1;
    if (!shellIntervalF(R, u.boxZ.y, tTop0, tTop1) || tTop1 < 0.0) return r;
    double t = std::max(tTop0, tMin);
    double tEnd = tTop1, b0, b1;
    if (shellIntervalF(R, u.boxZ.x, b0, b1) && b1 >= t) tEnd = std::min(tEnd, std::max(b0, t));
    bool eastward = gCam.x * d.y - gCam.y * d.x > 0.0;
    double tp = t;
    if (!insideFootprintF(R, float(t))) {
      double best = DBIG;
      const double cand[4] = {u.wrapCols > 0 ? DBIG : crossMeridian(d, 0, t),
                              u.wrapCols > 0 ? DBIG : crossMeridian(d, W.x, t), crossCone(d, 0, t),
                              crossCone(d, W.y, t)};
      for (int k = 0; k < 4; ++k) {
        if (cand[k] >= best || cand[k] > tEnd) continue;
        dvec3 q = gCam + cand[k] * d;
        if (insideFootprint(q + 1e-3 * d)) best = cand[k];
      }
      if (best >= DBIG) return r;
      t = best;
      tp = t + std::max(1e-3, 1e-6 * t);
    }
    int l = u.heightLayer.levels - 1;
    ivec2 c0 = ivec2(findColF(R, float(tp), 0, W.x), findRowF(R, float(tp), 0, W.y));
    ivec2 c = c0 >> l;
    double tx = DBIG;  // globe.glsl: each exit crossing made only where its edge is new
    dvec2 tn(DBIG), ts(DBIG);
    bool newX = true, newN = true, newS = true;
    for (int step = 0; step < u.stepCap; ++step) {
      r.steps = step + 1;
      ivec2 sz = size[size_t(l)];
      int west = c.x << l, east = std::min((c.x + 1) << l, W.x);
      int north = c.y << l, south = std::min((c.y + 1) << l, W.y);
      if (newX) tx = crossMeridianF(R, eastward ? east : west, t);
      if (newN) tn = crossConeF(R, north, t);
      if (newS) ts = crossConeF(R, south, t);
      double tExit = std::min(tx, std::min(tn.x, ts.x));
      float h = cellHeight(l, c);
      double s0, s1;
      if (h > -1e37f && shellIntervalF(R, h, s0, s1) && s1 >= t && s0 <= std::min(tExit, tEnd)) {
        double th = std::max(t, s0);
        const float thF = float(th);
        bool descend = false;
        float area = -1.0f;
        ivec2 a0 = l > 0 ? ivec2(findColF(R, thF, west, east), findRowF(R, thF, north, south)) : c;
        if (l > 0) descend = globeLodAllowsDescent(a0.x, a0.y, double(h), l, area);  // every level resident
        if (descend) {
          int halfSpan = 1 << (l - 1);
          ivec2 child = c * 2;
          if (west + halfSpan < east && eastOfF(R, thF, west + halfSpan) >= 0.0f) child.x += 1;
          if (north + halfSpan < south && northOfF(R, thF, north + halfSpan) <= 0.0f) child.y += 1;
          l -= 1;
          c = child;
          t = th;
          const int cw = c.x << l, ce = std::min((c.x + 1) << l, W.x), cn = c.y << l,
                    cs = std::min((c.y + 1) << l, W.y);
          newX = (eastward ? ce != east : cw != west) || !(tx > t);
          newN = cn != north;
          newS = cs != south;
          if (!newN) tn = crossingsAfter(tn, t);
          if (!newS) ts = crossingsAfter(ts, t);
          continue;
        }
        int method = TC_REFINE_NONE, steps = 0;
        if (u.refine != TC_REFINE_NONE) {
          if (u.refine == TC_REFINE_AUTO && area < 0.0f) area = globeFaceArea(a0.x, a0.y, double(h));
          refineChoice(vec3(0.0f), l, area, method, steps);
        }
        if (s0 >= t) th = polishShell(d, double(h), th);  // a hit on the cell's top (a descent passes its s0 on)
        const dvec3 ph = gCam + th * d;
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
          q = globeGridPoint(ph, west, east, north, south, s0 >= t ? h : float(shellHeight(ph, double(h))));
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
      newX = newN = newS = false;
      if (tExit == tx) {
        c.x += eastward ? 1 : -1;
        if (u.wrapCols > 0) c.x = (c.x + sz.x) % sz.x;
        newX = true;
      } else if (tExit == tn.x) {
        c.y -= 1;
        ts = dvec2(tn.y, DBIG);
        newN = true;
      } else {
        c.y += 1;
        tn = dvec2(ts.y, DBIG);
        newS = true;
      }
      if (outsideGrid(c, sz)) return r;
      if (t > tEnd) return r;
      const int lPrev = l;
      climb(l, c, prev);
      if (l != lPrev) newX = newN = newS = true;
    }
    return r;
  }
};

}  // namespace tc::render::cpu
