// Tile access: every read of the height layer goes through the texture array and the tile map
// (§3.4), so streaming changes only the host side.
layout(binding = 0) uniform sampler2DArray u_heights;  // R32F, one layer per resident tile
layout(binding = 1) uniform usampler2D u_tileMap;      // R8UI, one texel per level-0 tile: l_low

// The array slot of a resident tile of a level (either layer): toroidal in its active area.
int toroidalSlot(LevelParams lv, ivec2 tile) {
  return lv.slotBase + (tile.y % lv.area.y) * lv.area.x + (tile.x % lv.area.x);
}

// Whether c lies outside a grid of `size` cells (size read by the caller: see params.glsl).
bool outsideGrid(ivec2 c, ivec2 size) { return any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, size)); }

// Max height (scaled metres) of level-l cell c; -BIG for nodata. c must be inside the level
// grid and its tile resident.
float cellHeight(int l, ivec2 c) {
  ivec2 tile = c / u_heightLayer.tile;
  ivec2 texel = c - tile * u_heightLayer.tile;
  int slot = toroidalSlot(u_heightLayer.level[l], tile);
  float h = texelFetch(u_heights, ivec3(texel, slot), 0).r;
  return mix(h * u_heightScale, -BIG, isnan(h));  // a select, not a branch (params.glsl)
}

// l_low at level-0 sample a (absolute, clamped into the grid).
int lowLevelAt(ivec2 a) {
  a = clamp(a, ivec2(0), u_heightLayer.grid - 1);
  return int(texelFetch(u_tileMap, a / u_heightLayer.tile, 0).r);
}
