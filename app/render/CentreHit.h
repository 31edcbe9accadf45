#pragma once
// The scene point under the view centre for a static render's active area (§3.3 clip centre,
// README `--active N`): the centre ray's first hit, cast on the CPU against the store's tiles.

#include <glm/vec3.hpp>

#include "clipmap/Store.h"

namespace tc::render {

/// First hit of the ray o + t d (level-0 grid units, z in metres times heightScale) on the
/// store's level-0 boxes, found coarse to fine: each level's walk starts at the coarser level's
/// first box hit (by the max property no finer box is touched before it) and reads only the
/// tiles it crosses. A level whose walk passes maxStepsPerLevel cells, or meets a tile that
/// cannot be read, leaves the coarser level's hit standing. False if the ray misses every box.
/// Any thread (Store::readTile is thread-safe).
bool centreRayHit(const clipmap::Store& store, const glm::dvec3& o, const glm::dvec3& d, double heightScale,
                  glm::dvec3& hit, int maxStepsPerLevel = 1 << 16);

}  // namespace tc::render
