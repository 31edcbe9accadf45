// The enumerations shared by C++ (app/render/RenderOptions.h, layers/Colormap.h) and GLSL
// (embedded with the shaders; raycast.comp #includes it after #version): one definition, no
// magic numbers on either side. Plain #defines, so the file is valid C++ and GLSL 4.50 alike.
#ifndef TC_SHADER_ENUMS_H
#define TC_SHADER_ENUMS_H

// LodMode: where a ray stops descending (§3.4).
#define TC_LOD_PAPER 0
#define TC_LOD_PIXEL 1
#define TC_LOD_EXACT 2

// Traversal: the max-pyramid walk (§3.3-3.4), or baseline (a) of bench sweep (issue 14): level 0
// marched in uniform steps of half a cell with early exit (relief mapping; no pyramid, no LOD).
#define TC_TRAVERSAL_PYRAMID 0
#define TC_TRAVERSAL_MARCH 1

// LodTest: how the pyramid walk measures a cell against the LOD rule's threshold (issue 14):
// faces, the paper's (the largest projected face of the level-0 box at p), or depth: descend
// while the camera-space depth of p is under a per-level distance computed once a frame, from
// an upper bound of that face area at that depth (never coarser than faces; flat/curved frames).
#define TC_LOD_TEST_FACES 0
#define TC_LOD_TEST_DEPTH 1

// ViewMode: what a hit pixel shows.
#define TC_MODE_COLORMAP 0
#define TC_MODE_TEXTURED 1
#define TC_MODE_SPLIT 2
#define TC_MODE_L_LOW 3
#define TC_MODE_L_OPT 4
#define TC_MODE_L_TEX 5
#define TC_MODE_STEPS 6

// RefineMode: surface refinement (§3.6).
#define TC_REFINE_NONE 0
#define TC_REFINE_LINEAR 1
#define TC_REFINE_BICUBIC 2
#define TC_REFINE_AUTO 3  // from --max-error, per hit: linear where the cell covers more than it, else none

// layers::ColorModel: the space a colour table is interpolated in.
#define TC_CMAP_LINEAR_RGB 0
#define TC_CMAP_SRGB_RGB 1
#define TC_CMAP_HSV 2

#endif
