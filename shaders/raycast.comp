#version 450 core
// terracast: single-pass ray casting of a tile-clipmapped heightfield in a compute shader.
layout(local_size_x = 8, local_size_y = 8) in;

#include "ShaderEnums.h"
#include "params.glsl"
#include "tiles.glsl"
#include "lod.glsl"
#include "refine.glsl"
#include "traversal.glsl"
#include "globe.glsl"
#include "holes.glsl"
#include "colormap.glsl"
#include "colorlayer.glsl"
#include "shade.glsl"
#include "ocio_display.glsl"  // OCIO's display transform, made at run time (app/render/DisplayTransform)

vec3 display(vec3 linear) { return clamp(OCIODisplay(vec4(linear, 1.0)).rgb, 0.0, 1.0); }

layout(rgba32f, binding = 0) writeonly uniform image2D o_hit;   // col, row (rel.), height m, t
layout(rgba32f, binding = 1) writeonly uniform image2D o_info;  // level, steps, hit, other texel reads (traversal.glsl's lowFetches)
layout(rgba8, binding = 2) writeonly uniform image2D o_color;   // sRGB

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, u_imageSize))) return;
  // Image row 0 is the top of the picture.
  vec2 s = (2.0 * (vec2(px) + 0.5) / vec2(u_imageSize) - 1.0) * vec2(1.0, -1.0) * u_tanHalf;
  vec3 dLocal = normalize(u_fwd + s.x * u_right + s.y * u_up);
  Hit h;
  if (u_globe != 0) {
    h = castGlobe(u_globeFwd + s.x * u_globeRight + s.y * u_globeUp);
  } else {
    vec3 d = vec3(dLocal.x / u_metresPerCell.x, -dLocal.y / u_metresPerCell.y, dLocal.z);
    // The curved frame: z along the ray gains kappa t^2 (the surface's drop; 0 when flat).
    float kappa = u_curveE * dLocal.x * dLocal.x + u_curveN * dLocal.y * dLocal.y;
    h = castFlat(u_camFrac, d, kappa);
  }
  float nan = uintBitsToFloat(0x7fc00000u);
  if (h.hit) {
    imageStore(o_hit, px, vec4(h.p.xy, h.p.z / u_heightScale, h.t));
    imageStore(o_info, px, vec4(float(h.level), float(h.steps), 1.0, float(h.lowFetches)));
    vec3 c = u_mode == TC_MODE_STEPS ? stepsColour(h.steps) : shadeHit(h, px);
    // split: a two-pixel divider at the middle column.
    if (u_mode == TC_MODE_SPLIT && abs(px.x - u_imageSize.x / 2) < 1) c = vec3(1.0);
    imageStore(o_color, px, vec4(display(c), 1.0));
  } else {
    imageStore(o_hit, px, vec4(nan));
    imageStore(o_info, px, vec4(nan, float(h.steps), 0.0, float(h.lowFetches)));
    imageStore(o_color, px, vec4(display(u_mode == TC_MODE_STEPS ? stepsColour(h.steps) : sky(dLocal)), 1.0));
  }
}
