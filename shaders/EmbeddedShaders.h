#pragma once
#include <string>
namespace tc::shaders {
/// Source of an embedded shader file by file name ("traversal.glsl"), or nullptr.
const char* embeddedShader(const std::string& name);
}  // namespace tc::shaders
