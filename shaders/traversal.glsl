// §3.3-3.4 single-pass traversal of the max pyramid: analytic box entry, top-down cell-precise
// walk, descend on a hit above l_min, climb when the ray leaves the parent cell. The curved
// frame (issue 12, projected stores): the surface drops by s^2 / 2R with the horizontal distance
// s from the camera, i.e. the ray's height above the frame's datum is z(t) = o.z + t d.z +
// kappa t^2 (kappa = 0: flat), a convex parabola; the box tests use its minimum over a cell. On a grid that
// spans 360 degrees of longitude (u_wrapCols = 360 degrees in columns) a ray leaving through the
// west or east edge goes on in the next copy of the grid (x - u_wrapCols east of the east edge),
// from the top level again, at most MAX_WRAPS times.

const int MAX_WRAPS = 2;

struct Hit {
  bool hit;
  float t;      // metres along the ray
  double tD;    // the same in double (the globe's; the flat walk's t widened)
  vec3 p;       // grid point relative to u_camBase, inside the grid (a wrapped ray's hit wrapped back)
  float wrapCols;  // columns to add to p for the ray's own (unwrapped) position: 0, +-W, ...
  int level;
  ivec2 cell;   // cell at `level`
  int steps;
  int lowFetches;  // texel reads beyond the walk's one per step: tile-map reads (l_low at box hits,
                   // residency checks) and refinement's height samples (8 linear, 16 bicubic a try)
  bool boxHit;  // the hit is on the box (entry or top face), not on a refined surface inside it
};

// Ray/box slab test; returns false on a miss. A zero direction component has no boundary.
// zOut: the z slab sets tOut (the ray leaves through the top or bottom face there).
bool intersectBox(vec3 o, vec3 d, vec3 lo, vec3 hi, out float tIn, out float tOut, out bool zOut) {
  tIn = 0.0;
  tOut = BIG;
  float tzFar = BIG;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
    } else {
      float inv = 1.0 / d[i];
      float t0 = (lo[i] - o[i]) * inv, t1 = (hi[i] - o[i]) * inv;
      tIn = max(tIn, min(t0, t1));
      tOut = min(tOut, max(t0, t1));
      if (i == 2) tzFar = max(t0, t1);
    }
  }
  zOut = d.z != 0.0 && tOut == tzFar;
  return tIn <= tOut;  // equal: a DSM with H_min == H_max is a box of zero thickness
}

// Where the ray leaves the box's y and z slabs for good (BIG if it never does; -BIG if a zero
// component lies outside its slab: it is never inside).
float exitYZ(vec3 o, vec3 d, vec3 lo, vec3 hi) {
  float tOut = BIG;
  for (int i = 1; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return -BIG;
    } else {
      float inv = 1.0 / d[i];
      tOut = min(tOut, max((lo[i] - o[i]) * inv, (hi[i] - o[i]) * inv));
    }
  }
  return tOut;
}

// The ray's height at t in the curved frame (kappa = 0: the straight line).
float zAt(vec3 o, vec3 d, float kappa, float t) { return o.z + t * (d.z + kappa * t); }

// The roots of kappa t^2 + b t + c = 0 (kappa > 0), r0 <= r1; false if none.
bool parabolaRoots(float kappa, float b, float c, out float r0, out float r1) {
  float disc = b * b - 4.0 * kappa * c;
  if (disc < 0.0) return false;
  float q = -0.5 * (b + (b >= 0.0 ? sqrt(disc) : -sqrt(disc)));
  float a0 = q / kappa, a1 = q != 0.0 ? c / q : 0.0;
  r0 = min(a0, a1);
  r1 = max(a0, a1);
  return true;
}

// The curved frame's z slab: the first interval [tIn, tOut] (from t = 0) where the parabola is
// between lo and hi; bottom: it ends under lo. False if it never is.
bool curvedZSlab(vec3 o, vec3 d, float kappa, float lo, float hi, out float tIn, out float tOut, out bool bottom) {
  float a0, a1, b0, b1;
  bottom = false;
  if (!parabolaRoots(kappa, d.z, o.z - hi, a0, a1) || a1 < 0.0) return false;  // never below the top
  tIn = max(a0, 0.0);
  tOut = a1;
  if (parabolaRoots(kappa, d.z, o.z - lo, b0, b1)) {
    // Under the bottom at first (a camera below H_min): strictly, since with H_min = H_max (a
    // store of one height) the top and bottom crossings coincide and the near one is the entry.
    if (b0 < tIn && tIn < b1) tIn = b1;
    if (b0 >= tIn && b0 < tOut) {  // (at tIn itself for a store of one height: in and out there)
      tOut = b0;
      bottom = true;
    }
  }
  return tIn <= tOut;
}

// Level-l cell under point p (relative to the level-0 cell `base` of this copy of the grid),
// clamped into the level grid. On a border, the cell the ray is entering (negative direction:
// the lower one).
ivec2 cellAt(vec3 p, int l, int signs, ivec2 base) {
  vec2 f = floor(p.xy);
  ivec2 a = base + ivec2(f);
  if ((signs & 1) != 0 && p.x == f.x) a.x -= 1;
  if ((signs & 2) != 0 && p.y == f.y) a.y -= 1;
  return clamp(a, ivec2(0), u_heightLayer.grid - 1) >> l;
}

// §3.4 after a step from cell prev to c at level l: climb while the ray has left the
// level-(l+1) cell it was in; streaming: never read a level that is not resident here (coarser
// levels always are), tested at the cell just entered (its corner sample, not the border point,
// which may round to the cell being left). The flat walk and the globe's (globe.glsl).
void climb(inout int l, inout ivec2 c, ivec2 prev, inout int lowFetches) {
  while (l < u_heightLayer.levels - 1 && (c >> 1) != (prev >> 1)) {
    l += 1;
    c >>= 1;
    prev >>= 1;
  }
  if (!u_heightLayer.allResident) {
    int low = lowLevelAt(c << l);
    lowFetches += 1;
    while (l < low) {
      l += 1;
      c >>= 1;
    }
  }
}

// One copy of the grid: relative point p is level-0 grid point base + p (base = u_camBase in
// the grid itself, u_camBase -+ u_wrapCols in the copy east or west of it, so that p stays the
// ray's own position, small near the camera), from t = tStart on. Steps count on from `step`.
// Returns true when the ray, not having hit, left this copy through its west or east edge
// (where a wrapping grid goes on), with tStart = where.
bool traverseCopy(vec3 o, vec3 d, float kappa, ivec2 base, inout float tStart, inout Hit r, inout int step) {
  vec3 lo = vec3(-vec2(base), u_boxZ.x), hi = vec3(vec2(u_heightLayer.grid - base), u_boxZ.y);
  // Where the ray leaves the box's x slab: computed as intersectBox does, so that "tOut is the
  // x exit" is an exact comparison.
  float txOut = d.x != 0.0 ? ((d.x > 0.0 ? hi.x : lo.x) - o.x) * (1.0 / d.x) : BIG;
  float tIn, tOut;
  bool zOut;
  bool inBox;
  if (kappa > 0.0) {
    // The x and y slabs as a straight ray's (a zero d.z inside the z slab), the z slab the
    // parabola's.
    float zIn, zOutT;
    bool zBottom;
    inBox = intersectBox(vec3(o.xy, lo.z), vec3(d.xy, 0.0), lo, hi, tIn, tOut, zOut) &&
            curvedZSlab(o, d, kappa, lo.z, hi.z, zIn, zOutT, zBottom);
    if (inBox) {
      tIn = max(tIn, zIn);
      zOut = zOutT <= tOut;
      tOut = min(tOut, zOutT);
      // Only the bottom counts as bottomOut below: a parabola leaving through the top rises.
      zOut = zOut && zBottom;
    }
  } else {
    inBox = intersectBox(o, d, lo, hi, tIn, tOut, zOut);
  }
  tIn = max(tIn, tStart);  // a grid whose last column repeats the first overlaps the next copy
  if (!inBox || tIn > tOut) {
    // Past this copy without entering its box (above it, say, coming down beyond its edge): on
    // to the next copy if the x slab ends first.
    tStart = txOut;
    return txOut <= exitYZ(o, d, lo, hi);
  }
  // Leaving through the bottom face, z at t_out is H_min exactly: o.z + t_out * d.z rounds to
  // either side of it, and above it every box at H_min (sea level, flat ground) was missed.
  bool bottomOut = zOut && (d.z < 0.0 || kappa > 0.0);

  // Direction sign bits (§3.3): bit 0 x, bit 1 y. dir = +1 / -1 per axis; zero axes never step.
  int signs = (d.x < 0.0 ? 1 : 0) | (d.y < 0.0 ? 2 : 0);
  ivec2 dir = ivec2((signs & 1) != 0 ? -1 : 1, (signs & 2) != 0 ? -1 : 1);
  ivec2 far = ivec2((signs & 1) != 0 ? 0 : 1, (signs & 2) != 0 ? 0 : 1);  // exit border offset
  vec2 inv = vec2(d.x != 0.0 ? 1.0 / d.x : 0.0, d.y != 0.0 ? 1.0 / d.y : 0.0);

  int l = u_heightLayer.levels - 1;
  float t = tIn;
  ivec2 c = cellAt(o + t * d, l, signs, base);
  for (; step < u_stepCap; ++step) {
    r.steps = step + 1;
    // Exit of the cell's footprint: the next x or y border in the direction of travel.
    ivec2 border = ((c + far) << l) - base;
    float tx = d.x != 0.0 ? (float(border.x) - o.x) * inv.x : BIG;
    float ty = d.y != 0.0 ? (float(border.y) - o.y) * inv.y : BIG;
    float tExit = max(min(min(tx, ty), tOut), t);
    float h = cellHeight(l, c);
    // z stays inside the DSM box, as it does in exact arithmetic: a ray leaving through the
    // bottom face then meets boxes at exactly H_min (sea level, flat ground) at z = H_min
    // instead of a rounding of o.z + t_out * d.z deciding it.
    float zEn = clamp(zAt(o, d, kappa, t), lo.z, hi.z), zEx = clamp(zAt(o, d, kappa, tExit), lo.z, hi.z);
    zEx = bottomOut && tExit >= tOut ? lo.z : zEx;
    float zMin = min(zEn, zEx);
    float tv = kappa > 0.0 ? -d.z / (2.0 * kappa) : -1.0;  // the parabola's lowest point
    if (tv > t && tv < tExit) zMin = min(zMin, zAt(o, d, kappa, tv));
    if (zMin <= h) {
      if (zEn > h) {  // enters through the top face: where z(t) = h first
        float r0, r1;
        if (kappa > 0.0 && parabolaRoots(kappa, d.z, o.z - h, r0, r1))
          t = clamp(r0, t, tExit);
        else
          t += (h - zEn) / d.z;  // d.z < 0 here
      }
      vec3 p = o + t * d;
      if (kappa > 0.0) p.z = clamp(zAt(o, d, kappa, t), lo.z, hi.z);  // the parabola's height there
      // l_min = max(l_low, l_opt) (§3.4); descend while l > l_min. Evaluated lazily: nothing at
      // level 0, no tile-map read when every tile is resident (l_low = 0), l_opt only if l_low
      // allows a descent.
      bool descend = false;
      float area = -1.0;  // the stop's faceAreaAt, once measured (descent test, refinement)
      if (l > 0) {
        int low = 0;
        if (!u_heightLayer.allResident) {
          low = lowLevelAt(base + ivec2(floor(p.xy)));
          r.lowFetches += 1;
        }
        descend = l > low && lodAllowsDescent(p, l, area);
      }
      if (descend) {
        ivec2 parent = c;
        l -= 1;
        c = clamp(cellAt(p, l, signs, base), parent * 2, parent * 2 + 1);
        continue;
      }
      // §3.6: refine the box hit; no crossing of the refined surface here = on to the next box.
      // The refinement reads cells by their grid index and positions relative to u_camBase, so
      // it gets the ray in the grid's own copy (o shifted by whole columns, base - u_camBase).
      vec3 shift = vec3(vec2(base - u_camBase), 0.0);
      float tr = t;
      // Curved: the refinement gets the ray's tangent at t (within one cell the parabola is it to
      // kappa L^2: under a millimetre for 90 m cells).
      vec3 oR = vec3(o.xy, o.z - kappa * t * t), dR = vec3(d.xy, d.z + 2.0 * kappa * t);
      int method, steps;
      refineChoice(p, l, area, method, steps);
      r.lowFetches += method == TC_REFINE_LINEAR ? 8 : method == TC_REFINE_BICUBIC ? 16 : 0;
      bool refined = method == TC_REFINE_NONE ||
                     (method == TC_REFINE_LINEAR ? refineLinear(oR + shift, dR, l, c, h, t, tr)
                                                 : refineBicubic(oR + shift, dR, l, c, h, t, tExit, vec2(lo.z, hi.z), steps, tr));
      // Never a refined hit beyond the store's edge (where the samples outside the grid are
      // stand-ins): there the box hit, on the edge wall, stands.
      vec2 q = o.xy + tr * d.xy;
      if (any(lessThan(q, lo.xy)) || any(greaterThan(q, hi.xy))) tr = t;
      if (refined) {
        r.hit = true;
        r.t = tr;
        r.tD = double(tr);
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
      ++step;  // this cell was a step; the next copy's first is the next one
      tStart = tOut;
      return txOut <= tOut;
    }
    ivec2 prev = c;
    if (tx <= ty) c.x += dir.x;
    if (ty <= tx) c.y += dir.y;
    if (outsideGrid(c, u_heightLayer.level[l].size)) {
      ++step;
      tStart = t;
      return c.y >= 0 && c.y < u_heightLayer.level[l].size.y;  // out in x only: the west or east edge
    }
    climb(l, c, prev, r.lowFetches);
  }
  return false;  // step cap: discarded
}

// A ray that has hit nothing yet (both walks start from it).
Hit noHit() {
  Hit r;
  r.hit = false;
  r.t = 0.0;
  r.tD = 0.0;
  r.p = vec3(0.0);
  r.cell = ivec2(0);
  r.steps = 0;
  r.lowFetches = 0;
  r.level = -1;
  r.wrapCols = 0.0;
  r.boxHit = true;
  return r;
}

// Baseline (a) of bench sweep (issue 14): the ray marched through level 0 in uniform steps of half
// a cell (horizontally; a steep ray in 16ths of the height range), early exit at the first sample
// at or under its cell's height: relief mapping, no max pyramid, no LOD. The hit is refined as
// the walk's (refineChoice); no refined crossing: the march goes on. One grid copy (no wrap).
Hit marchLevel0(vec3 o, vec3 d, float kappa, float tMin) {
  Hit r = noHit();
  ivec2 base = u_camBase;
  vec3 lo = vec3(-vec2(base), u_boxZ.x), hi = vec3(vec2(u_heightLayer.grid - base), u_boxZ.y);
  float tIn, tOut;
  bool zOut;
  // The straight ray's box; the curved ray's x and y slabs only (its z is tested per sample).
  bool inBox = kappa > 0.0 ? intersectBox(vec3(o.xy, lo.z), vec3(d.xy, 0.0), lo, hi, tIn, tOut, zOut)
                           : intersectBox(o, d, lo, hi, tIn, tOut, zOut);
  if (!inBox) return r;
  tIn = max(tIn, tMin);
  float hxy = length(d.xy);
  float dt = hxy > 0.0 ? 0.5 / hxy : BIG;
  if (d.z != 0.0) dt = min(dt, (hi.z - lo.z + 1.0) / (16.0 * abs(d.z)));
  int signs = (d.x < 0.0 ? 1 : 0) | (d.y < 0.0 ? 2 : 0);
  vec3 shift = vec3(vec2(base - u_camBase), 0.0);
  // Leaving through the bottom face, the last sample is at t_out with z = H_min exactly (sea level,
  // flat ground: boxes at H_min are hit there, as by the walk).
  bool bottomOut = zOut && d.z < 0.0 && kappa == 0.0;
  int step = 0;
  for (float t = tIn; step < u_stepCap; t += dt) {
    ++step;
    bool last = t >= tOut;
    t = min(t, tOut);
    vec3 p = o + t * d;
    p.z = last && bottomOut ? lo.z : zAt(o, d, kappa, t);
    ivec2 c = cellAt(p, 0, signs, base);
    float h = cellHeight(0, c);
    if (p.z > h) {  // (nodata: -1e38, never under it)
      if (last) break;
      continue;
    }
    int method, steps;
    refineChoice(p, 0, -1.0, method, steps);
    r.lowFetches += method == TC_REFINE_LINEAR ? 8 : method == TC_REFINE_BICUBIC ? 16 : 0;
    float tr = t;
    vec3 oR = vec3(o.xy, o.z - kappa * t * t), dR = vec3(d.xy, d.z + 2.0 * kappa * t);
    bool refined = method == TC_REFINE_NONE ||
                   (method == TC_REFINE_LINEAR ? refineLinear(oR + shift, dR, 0, c, h, t, tr)
                                               : refineBicubic(oR + shift, dR, 0, c, h, t, t + dt, vec2(lo.z, hi.z), steps, tr));
    if (!refined) {
      if (last) break;
      continue;
    }
    r.hit = true;
    r.t = tr;
    r.tD = double(tr);
    r.p = tr == t ? vec3(p.xy, min(p.z, h)) : oR + tr * dR;
    r.level = 0;
    r.cell = c;
    r.boxHit = tr == t;
    break;
  }
  r.steps = step;
  return r;
}

Hit traverse(vec3 o, vec3 d, float kappa, float tMin) {
  if (u_traversal == TC_TRAVERSAL_MARCH) return marchLevel0(o, d, kappa, tMin);
  Hit r = noHit();
  int step = 0;
  float tStart = tMin;
  ivec2 base = u_camBase;
  for (int wrap = 0; traverseCopy(o, d, kappa, base, tStart, r, step) && u_wrapCols > 0 && wrap < MAX_WRAPS; ++wrap)
    base.x += d.x > 0.0 ? -u_wrapCols : u_wrapCols;  // east of the east edge is x - u_wrapCols
  return r;
}
