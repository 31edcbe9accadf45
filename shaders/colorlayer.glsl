// Colour layers (issues 4, 13): each an sRGB RGBA8 pyramid with its own grid, tiles and active
// areas (toroidal slots, as the heights) and its own tile map of resident levels. A hit's
// position maps to a layer's texels through an affine transform (same CRS, aligned by world
// coordinates). Each layer's l_tex comes from the footprint of the pixel at the hit against its
// own texel; sampling is bilinear within a level and linear between the two adjacent levels
// (trilinear). The stack mixes bottom first in linear light: over the colour map, each layer
// with weight opacity * alpha (colorStack).
layout(binding = 2) uniform sampler2DArray u_colorTex[MAX_COLOR_LAYERS];  // SRGB8_ALPHA8: texelFetch returns linear
layout(binding = 6) uniform usampler2D u_colorTileMap[MAX_COLOR_LAYERS];  // l_low per colour level-0 tile
// Layer k's pyramid, mapping and opacity are u_color[k] (params.glsl). Every k passed below is
// a loop counter bounded by a uniform, so the sampler arrays are indexed dynamically uniformly.

int colorLowAt(int k, ivec2 c0) {  // c0: colour level-0 texel
  c0 = clamp(c0, ivec2(0), u_color[k].pyramid.grid - 1);
  return int(texelFetch(u_colorTileMap[k], c0 / u_color[k].pyramid.tile, 0).r);
}

ivec2 colorWrapX(int k, int l, ivec2 c) {
  ivec2 n = u_color[k].pyramid.level[l].size;
  if (u_color[k].wrap) c.x = c.x - n.x * int(floor(float(c.x) / float(n.x)));  // (GLSL % of negatives is undefined)
  return c;
}

ivec2 colorClamp(int k, int l, ivec2 c) {
  return clamp(colorWrapX(k, l, c), ivec2(0), u_color[k].pyramid.level[l].size - 1);
}

// Beyond the layer's grid (imagery smaller than the heights) nothing is covered: alpha 0.
vec4 colorTexel(int k, int l, ivec2 c) {
  c = colorWrapX(k, l, c);
  if (outsideGrid(c, u_color[k].pyramid.level[l].size)) return vec4(0.0);
  ivec2 t = c / u_color[k].pyramid.tile;
  return texelFetch(u_colorTex[k], ivec3(c - t * u_color[k].pyramid.tile, toroidalSlot(u_color[k].pyramid.level[l], t)), 0);
}

// Bilinear at level l (or the coarsest level its four texels are resident at).
vec4 colorBilinear(int k, int l, vec2 uv) {
  for (int guard = 0; guard < 32; ++guard) {
    vec2 q = uv / float(1 << l) - 0.5;
    ivec2 i0 = ivec2(floor(q));
    ivec2 c00 = colorClamp(k, l, i0), c11 = colorClamp(k, l, i0 + 1);
    ivec2 c10 = ivec2(c11.x, c00.y), c01 = ivec2(c00.x, c11.y);
    int low = max(max(colorLowAt(k, c00 << l), colorLowAt(k, c11 << l)),
                  max(colorLowAt(k, c10 << l), colorLowAt(k, c01 << l)));
    if (low > l) {
      l = low;
      continue;
    }
    vec2 f = q - vec2(i0);
    vec4 a = mix(colorTexel(k, l, i0), colorTexel(k, l, i0 + ivec2(1, 0)), f.x);
    vec4 b = mix(colorTexel(k, l, i0 + ivec2(0, 1)), colorTexel(k, l, i0 + ivec2(1, 1)), f.x);
    return mix(a, b, f.y);
  }
  return vec4(0.0);
}

// Layer k's colour at a hit (linear, alpha = coverage) and the level used (fractional l_tex).
vec4 colorAt(int k, vec3 p, float t, out float lTex) {
  vec4 m = u_color[k].affine;
  vec2 uv = vec2(m.x * p.x + m.y, m.z * p.y + m.w);
  float footprint = max(t * u_pixelAngle, 1e-6);
  int levels = u_color[k].pyramid.levels;
  lTex = clamp(log2(footprint / u_color[k].texelMetres), 0.0, float(levels - 1));
  int l0 = int(floor(lTex));
  float f = lTex - float(l0);
  int l1 = min(l0 + 1, levels - 1);
  vec4 c0 = colorBilinear(k, l0, uv);
  return f > 0.0 && l1 != l0 ? mix(c0, colorBilinear(k, l1, uv), f) : c0;
}

// The stack over `base` (linear): each layer that is on mixes in with opacity * coverage,
// bottom first. lTex: the topmost drawn layer's l_tex (-1 where none is on).
vec3 colorStack(vec3 base, vec3 p, float t, out float lTex) {
  lTex = -1.0;
  for (int k = 0; k < u_colorCount; ++k) {
    float w = u_color[k].opacity;
    if (w <= 0.0) continue;
    float lk;
    vec4 c = colorAt(k, p, t, lk);
    base = mix(base, c.rgb, clamp(w * c.a, 0.0, 1.0));
    lTex = lk;
  }
  return base;
}
