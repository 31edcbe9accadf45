#pragma once
// Options shared by `render` and `bench`: shading, LOD and the clipmap's memory settings.

#include <set>
#include <string>

#include "app/cli/Args.h"
#include "app/render/RayCaster.h"

namespace tc::cli {

/// The option names renderOptionsFrom reads (valued).
const std::set<std::string>& renderOptionNames();
/// Throws tc::Error for a bad value.
render::RenderOptions renderOptionsFrom(const Args& a);

}  // namespace tc::cli
