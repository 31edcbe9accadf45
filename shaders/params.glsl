// Every shader parameter in one std140 uniform block, mirrored member for member by
// app/render/ShaderParams.h (whose static_asserts pin each offset written here). The host fills
// it per frame and uploads it only when its bytes changed; samplers and images keep their own
// bindings. Enumerations come from ShaderEnums.h (TC_MODE_*, TC_LOD_*, TC_REFINE_*, TC_CMAP_*).
//
// Where a ?: or a short-circuit would read a parameter on one side only, pass it in as an
// argument (outsideGrid) or select with mix() (cellHeight): Mesa flattens such a small branch
// into a select when it reads a loose uniform but keeps the branch when it reads a block member
// (reading it into a local first does not help: the load sinks back into the branch), and those
// branches in the traversal loop cost llvmpipe about a tenth of a frame.
//
// Grid space: x = column, y = row (level-0 samples, relative to the integer cell u_camBase so
// floats stay small near the camera), z = height in metres times the height scale.
const int MAX_LEVELS = 32;
const float BIG = 3.0e38;

// One level of a tiled layer (heights or colour): its size and where its active area sits in
// the layer's texture array (toroidal slots, §3.1).
struct LevelParams {
  ivec2 size;    // texels of this level
  ivec2 area;    // active area in tiles: the toroidal modulus (`active` is reserved)
  int slotBase;  // first array slot of the active area
};  // std140: 32 bytes (a struct rounds up to 16)

// A tiled layer's pyramid as resident now (app/render/GpuLayer fills it).
struct LayerParams {
  ivec2 grid;        // level-0 texels (W, H)
  ivec2 tile;        // texels per tile (n, m)
  int levels;        // L
  bool allResident;  // every tile resident: the residency checks can be skipped
  LevelParams level[MAX_LEVELS];
};  // 1056 bytes

// A colour layer of the stack (issue 13): its pyramid, where it lies on the heights, how it mixes.
const int MAX_COLOR_LAYERS = 4;
struct ColorLayerParams {
  LayerParams pyramid;
  vec4 affine;        // colour texel u = x * p.x + y, v = z * p.y + w (p relative to u_camBase)
  float texelMetres;  // its level-0 texel in metres
  float opacity;      // 0..1, times its own alpha (coverage); 0: off, not read
  bool wrap;          // it spans 360 degrees of longitude
};  // 1088 bytes

layout(std140, binding = 0) uniform Params {
  LayerParams u_heightLayer;  // the height pyramid (texture unit 0, tile map unit 1)
  // The colour layers drawn over the colour map, bottom first (u_colorTex[k] and
  // u_colorTileMap[k], colorlayer.glsl); u_colorCount of them are set.
  ColorLayerParams u_color[MAX_COLOR_LAYERS];
  // §3.4 descent thresholds T_l, four levels per vec4 (a scalar array would take 16 bytes a
  // level): T_l = u_lodThreshold4[l >> 2][l & 3] (lod.glsl's lodThreshold).
  vec4 u_lodThreshold4[MAX_LEVELS / 4];
  vec3 u_camFrac;   // camera position relative to u_camBase (z in metres)
  float u_heightScale;
  vec3 u_right;     // local frame (x east, y north, z up), unit
  float u_lodBias;
  vec3 u_up;
  float u_ambient;  // shade.glsl: ambient light fraction
  vec3 u_fwd;
  int u_colorCount;  // colour layers in u_color
  vec3 u_camStepX;  // (right, up, forward) . one cell / unit along x, y, z
  float u_pixelAngle;  // radians per pixel (vertical)
  vec3 u_camStepY;
  int u_stepCap;
  vec3 u_camStepZ;
  int u_lodMode;    // TC_LOD_*
  vec3 u_sunDir;    // local frame, unit, towards the sun
  int u_mode;       // TC_MODE_*
  vec3 u_cmapBelow; // linear light
  int u_cmapCount;  // colour map slices (the SSBO at binding 0)
  vec3 u_cmapAbove;
  int u_cmapModel;  // TC_CMAP_*
  ivec2 u_camBase;     // integer part of the camera's (col, row)
  vec2 u_tanHalf;      // tan(fov/2) * aspect, tan(fov/2)
  vec2 u_metresPerCell;  // Rx, Ry
  ivec2 u_imageSize;
  vec2 u_boxZ;         // H_min * S, H_max * S
  int u_refine;        // TC_REFINE_*
  int u_refineSteps;
  bool u_shade;        // hillshade on (else flat albedo)
  int u_wrapCols;      // columns of one turn around the globe on a height grid spanning 360 degrees
                       // of longitude (rays go on across its west and east edges), else 0
  float u_maxErrorPx;  // --max-error: refine auto refines hit cells larger on screen; auto steps
  float u_refineArea;  // u_maxErrorPx^2 / (W H), against lod.glsl's projected face area
  // The globe (globe.glsl): the camera's axes in ECEF (its position is the Globe buffer's, in
  // double); u_globe 0 = the flat local frame.
  vec3 u_globeRight;
  int u_globe;
  vec3 u_globeUp;
  float u_curveE;  // the curved flat frame (traversal.glsl): 1 / 2N and 1 / 2M at the store's
  vec3 u_globeFwd; // centre; the surface drops by (u_curveE dE^2 + u_curveN dN^2) t^2 along a
  float u_curveN;  // unit local direction (dE, dN, dz); both 0: flat
  int u_traversal; // TC_TRAVERSAL_*
  int u_lodTest;    // TC_LOD_TEST_*
  // --lod-test depth: descend from level l while p's depth (metres along u_fwd) is under
  // u_lodDepth4[l >> 2][l & 3] (lod.glsl's lodAllowsDescent).
  vec4 u_lodDepth4[MAX_LEVELS / 4];
};
