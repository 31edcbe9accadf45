#version 450 core
// Several stores on one globe (app/render/StoreStack): one store's frame into the stack's, per
// pixel the nearer hit (shaders/holes.glsl made each store's hits leave the finer stores' ground
// to them). The first store copies its frame (sky included); the others replace a pixel where
// they hit nearer, or hit where nothing did.
layout(local_size_x = 8, local_size_y = 8) in;

layout(rgba32f, binding = 0) readonly uniform image2D i_hit;    // the store's: col, row, height, t (NaN: miss)
layout(rgba8, binding = 1) readonly uniform image2D i_color;
layout(rgba32f, binding = 2) uniform image2D o_depth;           // the stack's: t (NaN: miss), owner, 0, 0
layout(rgba8, binding = 3) writeonly uniform image2D o_color;

layout(location = 0) uniform int u_store;  // the store's index in the stack
layout(location = 1) uniform int u_first;  // 1: copy

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, imageSize(o_depth)))) return;
  float t = imageLoad(i_hit, px).w;
  bool hit = !isnan(t);
  float nan = uintBitsToFloat(0x7fc00000u);
  if (u_first != 0) {
    imageStore(o_depth, px, vec4(hit ? t : nan, hit ? float(u_store) : -1.0, 0.0, 0.0));
    imageStore(o_color, px, imageLoad(i_color, px));
    return;
  }
  if (!hit) return;
  float d = imageLoad(o_depth, px).x;
  if (!isnan(d) && !(t < d)) return;
  imageStore(o_depth, px, vec4(t, float(u_store), 0.0, 0.0));
  imageStore(o_color, px, imageLoad(i_color, px));
}
