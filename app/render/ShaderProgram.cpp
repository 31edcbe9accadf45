#include "app/render/ShaderProgram.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "geo/Error.h"
#include "shaders/EmbeddedShaders.h"

namespace tc::render {

namespace {

/// $TC_SHADER_DIR/NAME where that variable names a directory holding NAME: shader work (and A/B
/// runs of shader variants on the GPU device) without rebuilding; empty otherwise.
std::string shaderOverride(const std::string& name) {
  const char* dir = std::getenv("TC_SHADER_DIR");
  if (!dir || !*dir) return "";
  std::ifstream f(std::string(dir) + "/" + name, std::ios::binary);
  if (!f) return "";
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

std::string expandShaderSource(const std::string& name, const ShaderSources& extra) {
  auto it = extra.find(name);
  const std::string over = it == extra.end() ? shaderOverride(name) : "";
  const char* src = it != extra.end() ? it->second.c_str()
                    : !over.empty()   ? over.c_str()
                                      : shaders::embeddedShader(name);
  if (!src) throw Error("shader '" + name + "' is not embedded in this build");
  std::istringstream in(src);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    const auto pos = line.find("#include \"");
    if (pos == 0) {
      const auto end = line.find('"', 10);
      out << expandShaderSource(line.substr(10, end - 10), extra) << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

GlProgram buildComputeProgram(const std::string& name, const ShaderSources& extra) {
  const std::string text = expandShaderSource(name, extra);
  const GLuint sh = glCreateShader(GL_COMPUTE_SHADER);
  const char* p = text.c_str();
  glShaderSource(sh, 1, &p, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(size_t(n) + 1);
    glGetShaderInfoLog(sh, n, nullptr, log.data());
    glDeleteShader(sh);
    throw Error("shader " + name + " does not compile:\n" + log.data());
  }
  GlProgram prog(glCreateProgram());
  glAttachShader(prog.get(), sh);
  glLinkProgram(prog.get());
  glDeleteShader(sh);
  glGetProgramiv(prog.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(prog.get(), GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(size_t(n) + 1);
    glGetProgramInfoLog(prog.get(), n, nullptr, log.data());
    throw Error("shader " + name + " does not link:\n" + log.data());
  }
  return prog;
}

}  // namespace tc::render
