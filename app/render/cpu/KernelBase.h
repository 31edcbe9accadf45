// The kernel's base: the frame's parameters, its height levels and the types every stage shares.
// Part of the CPU backend's kernel (app/render/CpuCaster.cpp), included there only, so the whole
// kernel stays one -O3 translation unit. Keep it in step with shaders/traversal.glsl:
// test_cpu_backend compares the two pixel by pixel.
#pragma once

#include <cmath>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "app/render/FrameParams.h"

namespace tc::render::cpu {

using glm::dvec2;
using glm::dvec3;
using glm::ivec2;
using glm::vec2;
using glm::vec3;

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

/// One frame's parameters, levels and colour map slices. Names as in the shaders.
struct KernelBase {
  KernelBase(const ShaderParams& params, const std::vector<std::vector<float>>& heightLevels)
      : u(params), levels(heightLevels) {}

  const ShaderParams& u;
  const std::vector<std::vector<float>>& levels;
  std::vector<ivec2> size;  ///< per level
  std::vector<Slice> slices;

  bool outsideGrid(ivec2 c, ivec2 s) const { return c.x < 0 || c.y < 0 || c.x >= s.x || c.y >= s.y; }

  float cellHeight(int l, ivec2 c) const {
    const float h = levels[size_t(l)][size_t(c.y) * size_t(size[size_t(l)].x) + size_t(c.x)];
    return std::isnan(h) ? -BIG : h * u.heightScale;
  }
};

}  // namespace tc::render::cpu
