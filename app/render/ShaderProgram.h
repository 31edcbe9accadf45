#pragma once
#include <string>

#include "app/render/GlObjects.h"

namespace tc::render {
/// The embedded shader `name` with its #include "..." lines expanded. Throws tc::Error.
std::string expandShaderSource(const std::string& name);
/// Compiles and links one compute shader; throws tc::Error with the driver's log.
GlProgram buildComputeProgram(const std::string& name);
}  // namespace tc::render
