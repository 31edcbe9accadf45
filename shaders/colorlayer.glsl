// Colour layers (issue 4): an sRGB RGBA8 pyramid with its own grid, tiles and active areas
// (toroidal slots, as the heights), its own tile map of resident levels. A hit's position maps
// to colour texels through an affine transform (same CRS, aligned by world coordinates). l_tex
// comes from the footprint of the pixel at the hit against a colour texel; sampling is bilinear
// within a level and linear between the two adjacent levels (trilinear).
layout(binding = 2) uniform sampler2DArray u_colorTex;  // SRGB8_ALPHA8: texelFetch returns linear
layout(binding = 3) uniform usampler2D u_colorTileMap;  // l_low per colour level-0 tile
// Its pyramid is u_colorLayer, the mapping u_colorAffine / u_colorWrap (params.glsl).

int colorLowAt(ivec2 c0) {  // c0: colour level-0 texel
  c0 = clamp(c0, ivec2(0), u_colorLayer.grid - 1);
  return int(texelFetch(u_colorTileMap, c0 / u_colorLayer.tile, 0).r);
}

ivec2 colorWrapX(int l, ivec2 c) {
  ivec2 n = u_colorLayer.level[l].size;
  if (u_colorWrap) c.x = c.x - n.x * int(floor(float(c.x) / float(n.x)));  // (GLSL % of negatives is undefined)
  return c;
}

ivec2 colorClamp(int l, ivec2 c) { return clamp(colorWrapX(l, c), ivec2(0), u_colorLayer.level[l].size - 1); }

// Beyond the layer's grid (imagery smaller than the heights) nothing is covered: alpha 0.
vec4 colorTexel(int l, ivec2 c) {
  c = colorWrapX(l, c);
  if (outsideGrid(c, u_colorLayer.level[l].size)) return vec4(0.0);
  ivec2 t = c / u_colorLayer.tile;
  return texelFetch(u_colorTex, ivec3(c - t * u_colorLayer.tile, toroidalSlot(u_colorLayer.level[l], t)), 0);
}

// Bilinear at level l (or the coarsest level its four texels are resident at).
vec4 colorBilinear(int l, vec2 uv) {
  for (int guard = 0; guard < 32; ++guard) {
    vec2 q = uv / float(1 << l) - 0.5;
    ivec2 i0 = ivec2(floor(q));
    ivec2 c00 = colorClamp(l, i0), c11 = colorClamp(l, i0 + 1);
    ivec2 c10 = ivec2(c11.x, c00.y), c01 = ivec2(c00.x, c11.y);
    int low = max(max(colorLowAt(c00 << l), colorLowAt(c11 << l)), max(colorLowAt(c10 << l), colorLowAt(c01 << l)));
    if (low > l) {
      l = low;
      continue;
    }
    vec2 f = q - vec2(i0);
    vec4 a = mix(colorTexel(l, i0), colorTexel(l, i0 + ivec2(1, 0)), f.x);
    vec4 b = mix(colorTexel(l, i0 + ivec2(0, 1)), colorTexel(l, i0 + ivec2(1, 1)), f.x);
    return mix(a, b, f.y);
  }
  return vec4(0.0);
}

// The colour at a hit (linear, alpha = coverage) and the level used (fractional l_tex).
vec4 colorAt(vec3 p, float t, out float lTex) {
  vec2 uv = vec2(u_colorAffine.x * p.x + u_colorAffine.y, u_colorAffine.z * p.y + u_colorAffine.w);
  float footprint = max(t * u_pixelAngle, 1e-6);
  lTex = clamp(log2(footprint / u_colorTexelMetres), 0.0, float(u_colorLayer.levels - 1));
  int l0 = int(floor(lTex));
  float f = lTex - float(l0);
  int l1 = min(l0 + 1, u_colorLayer.levels - 1);
  vec4 c0 = colorBilinear(l0, uv);
  return f > 0.0 && l1 != l0 ? mix(c0, colorBilinear(l1, uv), f) : c0;
}
