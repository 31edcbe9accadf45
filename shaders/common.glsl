// Uniforms shared by the ray-cast parts. Grid space: x = column, y = row (level-0 samples,
// relative to the integer cell u_camBase so floats stay small near the camera), z = height in
// metres times the height scale.
const int MAX_LEVELS = 32;
const float BIG = 3.0e38;

uniform ivec2 u_gridSize;            // W, H (level-0 samples)
uniform ivec2 u_tileSize;            // n, m
uniform int u_levels;                // L
uniform ivec2 u_levelSize[MAX_LEVELS];    // texels per level
uniform int u_levelBase[MAX_LEVELS];      // first array slot of each level's active area
uniform ivec2 u_levelActive[MAX_LEVELS];  // active area (tiles) per level, toroidal
uniform bool u_allResident;          // every tile resident: skip the per-step residency check
uniform float u_heightScale;
uniform vec2 u_boxZ;                 // H_min * S, H_max * S

uniform ivec2 u_camBase;             // integer part of the camera's (col, row)
uniform vec3 u_camFrac;              // camera position relative to u_camBase (z in metres)
uniform vec3 u_right, u_up, u_fwd;   // local frame (x east, y north, z up), unit
uniform vec2 u_tanHalf;              // tan(fov/2) * aspect, tan(fov/2)
uniform vec2 u_metresPerCell;        // Rx, Ry
uniform ivec2 u_imageSize;

uniform int u_lodMode;               // TC_LOD_*
uniform float u_lodBias;
uniform int u_stepCap;
