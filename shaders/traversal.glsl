// §3.3-3.4 single-pass traversal of the max pyramid: analytic box entry, top-down cell-precise
// walk, descend on a hit above l_min, climb when the ray leaves the parent cell.

struct Hit {
  bool hit;
  float t;      // metres along the ray
  vec3 p;       // grid point relative to u_camBase
  int level;
  ivec2 cell;   // cell at `level`
  int steps;
  int lowFetches;  // tile-map reads (l_low at box hits, residency checks)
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

// Level-l cell under relative point p, clamped into the level grid. On a border, the cell the
// ray is entering (negative direction: the lower one).
ivec2 cellAt(vec3 p, int l, int signs) {
  vec2 f = floor(p.xy);
  ivec2 a = u_camBase + ivec2(f);
  if ((signs & 1) != 0 && p.x == f.x) a.x -= 1;
  if ((signs & 2) != 0 && p.y == f.y) a.y -= 1;
  return clamp(a, ivec2(0), u_heightLayer.grid - 1) >> l;
}

Hit traverse(vec3 o, vec3 d) {
  Hit r;
  r.hit = false;
  r.steps = 0;
  r.lowFetches = 0;
  r.level = -1;
  vec3 lo = vec3(-vec2(u_camBase), u_boxZ.x), hi = vec3(vec2(u_heightLayer.grid - u_camBase), u_boxZ.y);
  float tIn, tOut;
  bool zOut;
  if (!intersectBox(o, d, lo, hi, tIn, tOut, zOut)) return r;
  // Leaving through the bottom face, z at t_out is H_min exactly: o.z + t_out * d.z rounds to
  // either side of it, and above it every box at H_min (sea level, flat ground) was missed.
  bool bottomOut = zOut && d.z < 0.0;

  // Direction sign bits (§3.3): bit 0 x, bit 1 y. dir = +1 / -1 per axis; zero axes never step.
  int signs = (d.x < 0.0 ? 1 : 0) | (d.y < 0.0 ? 2 : 0);
  ivec2 dir = ivec2((signs & 1) != 0 ? -1 : 1, (signs & 2) != 0 ? -1 : 1);
  ivec2 far = ivec2((signs & 1) != 0 ? 0 : 1, (signs & 2) != 0 ? 0 : 1);  // exit border offset
  vec2 inv = vec2(d.x != 0.0 ? 1.0 / d.x : 0.0, d.y != 0.0 ? 1.0 / d.y : 0.0);

  int l = u_heightLayer.levels - 1;
  float t = tIn;
  ivec2 c = cellAt(o + t * d, l, signs);
  for (int step = 0; step < u_stepCap; ++step) {
    r.steps = step + 1;
    // Exit of the cell's footprint: the next x or y border in the direction of travel.
    ivec2 border = ((c + far) << l) - u_camBase;
    float tx = d.x != 0.0 ? (float(border.x) - o.x) * inv.x : BIG;
    float ty = d.y != 0.0 ? (float(border.y) - o.y) * inv.y : BIG;
    float tExit = max(min(min(tx, ty), tOut), t);
    float h = cellHeight(l, c);
    // z stays inside the DSM box, as it does in exact arithmetic: a ray leaving through the
    // bottom face then meets boxes at exactly H_min (sea level, flat ground) at z = H_min
    // instead of a rounding of o.z + t_out * d.z deciding it.
    float zEn = clamp(o.z + t * d.z, lo.z, hi.z), zEx = clamp(o.z + tExit * d.z, lo.z, hi.z);
    zEx = bottomOut && tExit >= tOut ? lo.z : zEx;
    if (min(zEn, zEx) <= h) {
      if (zEn > h) t += (h - zEn) / d.z;  // enters through the top face (d.z < 0 here)
      vec3 p = o + t * d;
      // l_min = max(l_low, l_opt) (§3.4); descend while l > l_min. Evaluated lazily: nothing at
      // level 0, no tile-map read when every tile is resident (l_low = 0), l_opt only if l_low
      // allows a descent.
      bool descend = false;
      if (l > 0) {
        int low = 0;
        if (!u_heightLayer.allResident) {
          low = lowLevelAt(u_camBase + ivec2(floor(p.xy)));
          r.lowFetches += 1;
        }
        descend = l > low && lodAllowsDescent(p, l);
      }
      if (descend) {
        ivec2 parent = c;
        l -= 1;
        c = clamp(cellAt(p, l, signs), parent * 2, parent * 2 + 1);
        continue;
      }
      // §3.6: refine the box hit; no crossing of the refined surface here = on to the next box.
      float tr = t;
      bool refined = u_refine == TC_REFINE_NONE ||
                     (u_refine == TC_REFINE_LINEAR ? refineLinear(o, d, l, c, h, t, tr)
                                                   : refineBicubic(o, d, l, c, h, t, tExit, vec2(lo.z, hi.z), tr));
      if (refined) {
        r.hit = true;
        r.t = tr;
        r.p = tr == t ? p : o + tr * d;
        r.level = l;
        r.cell = c;
        return r;
      }
    }
    t = tExit;
    if (t >= tOut) return r;
    ivec2 prev = c;
    if (tx <= ty) c.x += dir.x;
    if (ty <= tx) c.y += dir.y;
    if (outsideGrid(c, u_heightLayer.level[l].size)) return r;
    // Climb while the ray has left the level-(l+1) cell it was in.
    while (l < u_heightLayer.levels - 1 && (c >> 1) != (prev >> 1)) {
      l += 1;
      c >>= 1;
      prev >>= 1;
    }
    if (!u_heightLayer.allResident) {
      // Streaming: never read a level that is not resident here; coarser levels always are.
      // Test the cell just entered (its corner sample), not the border point, which may round
      // to the cell being left.
      int low = lowLevelAt(c << l);
      r.lowFetches += 1;
      while (l < low) {
        l += 1;
        c >>= 1;
      }
    }
  }
  return r;  // step cap: discarded
}
