#include "app/reference/Refine.h"

#include <algorithm>
#include <cmath>

#include "geo/Error.h"

namespace tc::reference {

Refine parseRefine(const std::string& s) {
  if (s == "none") return Refine::None;
  if (s == "linear") return Refine::Linear;
  if (s == "bicubic") return Refine::Bicubic;
  if (s == "auto") return Refine::Auto;
  throw Error("--refine: '" + s + "' is not one of none, linear, bicubic, auto");
}

const char* toString(Refine r) {
  switch (r) {
    case Refine::None:
      return "none";
    case Refine::Linear:
      return "linear";
    case Refine::Bicubic:
      return "bicubic";
    case Refine::Auto:
      return "auto";
  }
  return "?";
}

double bilinearAt(const CellHeights& h, double x, double y, double fallback) {
  const double u = x - 0.5, v = y - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int64_t i = int64_t(fu), j = int64_t(fv);
  const double a = u - fu, b = v - fv;
  auto at = [&](int64_t cx, int64_t cy) {
    const double z = h(cx, cy);
    return std::isnan(z) ? fallback : z;
  };
  return (1 - b) * ((1 - a) * at(i, j) + a * at(i + 1, j)) + b * ((1 - a) * at(i, j + 1) + a * at(i + 1, j + 1));
}

namespace {

// Hermite basis: value at 0, value at 1, tangent at 0, tangent at 1.
void basis(double s, double b[4]) {
  const double s2 = s * s, s3 = s2 * s;
  b[0] = 2 * s3 - 3 * s2 + 1;
  b[1] = -2 * s3 + 3 * s2;
  b[2] = s3 - 2 * s2 + s;
  b[3] = s3 - s2;
}

void dbasis(double s, double b[4]) {
  const double s2 = s * s;
  b[0] = 6 * s2 - 6 * s;
  b[1] = -6 * s2 + 6 * s;
  b[2] = 3 * s2 - 4 * s + 1;
  b[3] = 3 * s2 - 2 * s;
}

/// b - a where both exist, else nothing (a missing cell adds no slope).
void difference(double a, double b, double& sum, int& n) {
  if (std::isnan(a) || std::isnan(b)) return;
  sum += b - a;
  ++n;
}

}  // namespace

double Patch::combine(const double bs[4], const double bt[4]) const {
  // G = [[p00 p01 tt00 tt01] [p10 p11 tt10 tt11] [ts00 ts01 0 0] [ts10 ts11 0 0]] (zero twist).
  double z = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      z += bs[i] * bt[j] * p[i][j] + bs[i] * bt[2 + j] * tt[i][j] + bs[2 + i] * bt[j] * ts[i][j];
  return z;
}

double Patch::raw(double s, double t) const {
  double bs[4], bt[4];
  basis(s, bs);
  basis(t, bt);
  return combine(bs, bt);
}

double Patch::at(double s, double t) const { return std::clamp(raw(s, t), lo, hi); }

double Patch::dds(double s, double t) const {
  double bs[4], bt[4];
  dbasis(s, bs);
  basis(t, bt);
  return combine(bs, bt);
}

Patch makePatch(const CellHeights& h, int64_t cx, int64_t cy, double c, double lo) {
  Patch P;
  P.lo = lo;
  P.hi = c;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      // Junction (jx, jy) between cells jx-1 | jx and rows jy-1 | jy.
      const int64_t jx = cx + i, jy = cy + j;
      const double nw = h(jx - 1, jy - 1), ne = h(jx, jy - 1), sw = h(jx - 1, jy), se = h(jx, jy);
      double m = c;  // the cell itself is one of the four; missing ones do not count
      for (double v : {nw, ne, sw, se})
        if (!std::isnan(v)) m = std::min(m, v);
      P.p[i][j] = m;
      double sum = 0;
      int n = 0;
      difference(nw, ne, sum, n);  // across the vertical edge, upper row
      difference(sw, se, sum, n);  // lower row
      P.ts[i][j] = n ? sum / n : 0;
      sum = 0;
      n = 0;
      difference(nw, sw, sum, n);  // across the horizontal edge, left column
      difference(ne, se, sum, n);
      P.tt[i][j] = n ? sum / n : 0;
    }
  return P;
}

Patch makePaperPatch(const CellHeights& h, int64_t cx, int64_t cy, double c, double lo) {
  Patch P = makePatch(h, cx, cy, c, lo);  // corner values as the paper's (min of four)
  auto H = [&](int64_t x, int64_t y) {
    const double v = h(x, y);
    return std::isnan(v) ? c : v;
  };
  const double W = H(cx - 1, cy), E = H(cx + 1, cy), N = H(cx, cy - 1), S = H(cx, cy + 1);
  for (int j = 0; j < 2; ++j) {
    P.ts[0][j] = c - W;  // west corners: backward difference
    P.ts[1][j] = E - c;  // east corners: forward
  }
  for (int i = 0; i < 2; ++i) {
    P.tt[i][0] = c - N;  // north corners (t = 0)
    P.tt[i][1] = S - c;  // south corners
  }
  return P;
}

}  // namespace tc::reference
