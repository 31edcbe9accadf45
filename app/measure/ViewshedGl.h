#pragma once
// The viewshed on the GPU (issue 16): shaders/viewshed.comp casts every target's sight line over
// the same patches as the CPU (app/measure/Viewshed.h), through a headless EGL context; the CRS
// stays on the host, which hands the shader each cell's local frame.

#include <string>

#include "app/measure/Viewshed.h"

namespace tc::measure {

/// The viewshed of `spec` on the GPU; `renderer` (if given) gets GL_RENDERER. Throws tc::Error
/// when there is no GL 4.5 device or the shader fails.
Viewshed viewshedGl(const GroundModel& ground, const ViewshedSpec& spec, std::string* renderer = nullptr);

}  // namespace tc::measure
