#pragma once
#include <map>
#include <string>

#include "app/render/GlObjects.h"

namespace tc::render {
/// Sources made at run time (e.g. OCIO's display transform), found by #include before the
/// embedded files.
using ShaderSources = std::map<std::string, std::string>;
/// The embedded shader `name` with its #include "..." lines expanded. Throws tc::Error.
std::string expandShaderSource(const std::string& name, const ShaderSources& extra = {});
/// Compiles and links one compute shader; throws tc::Error with the driver's log.
GlProgram buildComputeProgram(const std::string& name, const ShaderSources& extra = {});
}  // namespace tc::render
