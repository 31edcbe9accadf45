// Hillshade from the height layer's gradient at the hit level, sky where rays miss. u_mode is
// app/render/RenderOptions.h's ViewMode (TC_MODE_*).

float neighbourHeight(int l, ivec2 c, float fallback) {
  if (outsideGrid(c, u_heightLayer.level[l].size)) return fallback;
  if (!u_heightLayer.allResident && lowLevelAt(c << l) > l) return fallback;
  float h = cellHeight(l, c);
  return h < -1e37 ? fallback : h;
}

vec3 shadeHit(Hit h, ivec2 px) {
  float hc = cellHeight(h.level, h.cell);
  float hw = neighbourHeight(h.level, h.cell - ivec2(1, 0), hc);
  float he = neighbourHeight(h.level, h.cell + ivec2(1, 0), hc);
  float hn = neighbourHeight(h.level, h.cell - ivec2(0, 1), hc);  // row - 1 is north
  float hs = neighbourHeight(h.level, h.cell + ivec2(0, 1), hc);
  float s = float(1 << h.level);
  // The cell size where the hit is: on the globe the parallel's (globe.glsl), else the frame's.
  vec2 mpc = u_metresPerCell;
  if (u_globe != 0) mpc.x = globeMetresPerColumn(int(floor(h.p.y)) + u_camBase.y);
  vec2 grad = vec2((he - hw) / (2.0 * s * mpc.x), (hn - hs) / (2.0 * s * mpc.y));
  if (u_refine != TC_REFINE_NONE && !h.boxHit) {
    // A refined surface is smooth: its normal from the bilinear interpolant's gradient at the
    // hit (per level-0 cell, rows grow southward), its colour from the hit's own height. A hit
    // the refinement left on the box (a wall: the ray was under the surface already, as at the
    // store's edge) is shaded as without refinement: the box's top colour, the cells' gradient.
    vec2 g;
    bilinearRel(h.level, h.cell, h.p.xy, hc, g);
    grad = vec2(g.x / mpc.x, -g.y / mpc.y);
    hc = h.p.z;
  }
  vec3 n = normalize(vec3(-grad, 1.0));
  float lambert = max(dot(n, u_sunDir), 0.0);
  // textured, split (textured on the left), l_tex read the colour layers.
  bool textured = u_colorCount > 0 && (u_mode == TC_MODE_TEXTURED || u_mode == TC_MODE_L_TEX ||
                                       (u_mode == TC_MODE_SPLIT && px.x < u_imageSize.x / 2));
  vec3 albedo;
  if (textured) {
    float lTex;
    albedo = colorStack(colormap(hc / u_heightScale), h.p, h.t, lTex);
    if (u_mode == TC_MODE_L_TEX) albedo = lTex < 0.0 ? vec3(0.5) : levelColour(int(floor(lTex + 0.5)));
  } else {
    albedo = u_mode == TC_MODE_L_LOW   ? levelColour(lowLevelAt(h.cell << h.level))
             : u_mode == TC_MODE_L_OPT ? levelColour(lodOptimal(h.p + vec3(h.wrapCols, 0.0, 0.0)))  // l_opt where the ray is
                           : colormap(hc / u_heightScale);
  }
  return u_shade ? albedo * (u_ambient + (1.0 - u_ambient) * lambert) : albedo;
}

vec3 sky(vec3 dLocal) {
  float e = clamp(dLocal.z, -1.0, 1.0);
  vec3 horizon = vec3(0.60, 0.72, 0.85), zenith = vec3(0.10, 0.25, 0.55), ground = vec3(0.05, 0.06, 0.08);
  return e >= 0.0 ? mix(horizon, zenith, pow(e, 0.6)) : mix(horizon, ground, pow(-e, 0.4));
}

vec3 linearToSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}
