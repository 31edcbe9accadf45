// Colour and shading: colorlayer.glsl, colormap.glsl, shade.glsl and raycast.comp's pixel in C++.
// Part of the CPU backend's kernel (app/render/CpuCaster.cpp), included there only, so the whole
// kernel stays one -O3 translation unit. Keep it in step with those shaders: test_cpu_backend
// compares the two pixel by pixel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "app/render/cpu/GlobeWalk.h"

namespace tc::render::cpu {

/// One frame's whole kernel: walks (flat and globe), colour layers, colour map, shading.
struct Kernel : GlobeWalk {
  using GlobeWalk::GlobeWalk;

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

}  // namespace tc::render::cpu
