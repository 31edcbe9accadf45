// The shader parameter block (issue 10): app/render/ShaderParams.h against what the driver
// says shaders/params.glsl's `Params` looks like (every member's offset and the block's size),
// the block uploaded only when its bytes change, and a streamed view settling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "app/render/DisplayTransform.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "app/render/ShaderParams.h"
#include "app/render/ShaderProgram.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

using namespace tc;
using render::LayerParams;
using render::LevelParams;
using render::ShaderParams;

namespace {

GLint uniformOffset(GLuint prog, const std::string& name) {
  const GLuint i = glGetProgramResourceIndex(prog, GL_UNIFORM, name.c_str());
  if (i == GL_INVALID_INDEX) return -1;
  const GLenum prop = GL_OFFSET;
  GLint off = -1;
  glGetProgramResourceiv(prog, GL_UNIFORM, i, 1, &prop, 1, nullptr, &off);
  return off;
}

std::vector<std::pair<std::string, size_t>> layerMembers(const std::string& name, size_t base) {
  std::vector<std::pair<std::string, size_t>> v = {{name + ".grid", base + offsetof(LayerParams, grid)},
                                                   {name + ".tile", base + offsetof(LayerParams, tile)},
                                                   {name + ".levels", base + offsetof(LayerParams, levels)},
                                                   {name + ".allResident", base + offsetof(LayerParams, allResident)}};
  for (int l = 0; l < render::kMaxLevels; ++l) {
    const size_t lb = base + offsetof(LayerParams, level) + size_t(l) * sizeof(LevelParams);
    const std::string ln = name + ".level[" + std::to_string(l) + "]";
    v.push_back({ln + ".size", lb + offsetof(LevelParams, size)});
    v.push_back({ln + ".area", lb + offsetof(LevelParams, area)});
    v.push_back({ln + ".slotBase", lb + offsetof(LevelParams, slotBase)});
  }
  return v;
}

}  // namespace

TEST(ShaderParams, EveryMemberSitsWhereTheDriverPutsIt) {
  render::EglContext ctx;
  const render::DisplayTransform display({});
  const render::GlProgram prog = render::buildComputeProgram("raycast.comp", {{"ocio_display.glsl", display.glsl()}});
  const GLuint block = glGetUniformBlockIndex(prog.get(), "Params");
  ASSERT_NE(block, GL_INVALID_INDEX);
  GLint bytes = 0;
  glGetActiveUniformBlockiv(prog.get(), block, GL_UNIFORM_BLOCK_DATA_SIZE, &bytes);
  EXPECT_EQ(size_t(bytes), sizeof(ShaderParams));
  GLint members = 0;
  glGetActiveUniformBlockiv(prog.get(), block, GL_UNIFORM_BLOCK_ACTIVE_UNIFORMS, &members);
#define TC_MEMBER(m) {"u_" #m, offsetof(ShaderParams, m)}
  std::vector<std::pair<std::string, size_t>> expected = {
      TC_MEMBER(camFrac),     TC_MEMBER(heightScale),
      TC_MEMBER(right),       TC_MEMBER(lodBias),
      TC_MEMBER(up),          TC_MEMBER(ambient),
      TC_MEMBER(fwd),         TC_MEMBER(colorCount),
      TC_MEMBER(camStepX),    TC_MEMBER(pixelAngle),
      TC_MEMBER(camStepY),    TC_MEMBER(stepCap),
      TC_MEMBER(camStepZ),    TC_MEMBER(lodMode),
      TC_MEMBER(sunDir),      TC_MEMBER(mode),
      TC_MEMBER(cmapBelow),   TC_MEMBER(cmapCount),
      TC_MEMBER(cmapAbove),   TC_MEMBER(cmapModel),
      TC_MEMBER(camBase),     TC_MEMBER(tanHalf),
      TC_MEMBER(metresPerCell), TC_MEMBER(imageSize),
      TC_MEMBER(boxZ),        TC_MEMBER(refine),
      TC_MEMBER(refineSteps), TC_MEMBER(shade),
      TC_MEMBER(wrapCols),    TC_MEMBER(maxErrorPx),
      TC_MEMBER(refineArea),
      TC_MEMBER(globeRight),  TC_MEMBER(globe),
      TC_MEMBER(globeUp),     TC_MEMBER(curveE),
      TC_MEMBER(globeFwd),    TC_MEMBER(curveN),
      TC_MEMBER(traversal),   TC_MEMBER(lodTest),
      {"u_lodThreshold4[0]", offsetof(ShaderParams, lodThreshold)},
      {"u_lodDepth4[0]", offsetof(ShaderParams, lodDepth)}};
#undef TC_MEMBER
  for (auto& m : layerMembers("u_heightLayer", offsetof(ShaderParams, heightLayer))) expected.push_back(m);
  for (int k = 0; k < render::kMaxColorLayers; ++k) {
    const std::string n = "u_color[" + std::to_string(k) + "]";
    const size_t b = offsetof(ShaderParams, color) + size_t(k) * sizeof(render::ColorLayerParams);
    for (auto& m : layerMembers(n + ".pyramid", b + offsetof(render::ColorLayerParams, pyramid))) expected.push_back(m);
    expected.push_back({n + ".affine", b + offsetof(render::ColorLayerParams, affine)});
    expected.push_back({n + ".texelMetres", b + offsetof(render::ColorLayerParams, texelMetres)});
    expected.push_back({n + ".opacity", b + offsetof(render::ColorLayerParams, opacity)});
    expected.push_back({n + ".wrap", b + offsetof(render::ColorLayerParams, wrap)});
  }
  // Every member of the block is listed here (the arrays u_lodThreshold4 and u_lodDepth4 are one uniform each).
  EXPECT_EQ(size_t(members), expected.size());
  for (const auto& [name, offset] : expected) EXPECT_EQ(uniformOffset(prog.get(), name), GLint(offset)) << name;
}

TEST(ShaderParams, UploadedOnlyWhenTheyChange) {
  render::EglContext ctx;
  const clipmap::Store store = clipmap::Store::open(std::string(TC_STORE_DIR) + "/olinda.tcs");
  const geo::Georef g = store.manifest().georef();
  render::RenderOptions ro;
  ro.width = 64;
  ro.height = 48;
  render::RayCaster caster(store, ro);
  const geo::Camera cam = geo::makeCamera(g, {-8.05, -34.88, 2500, 20, -35, 0}, 50, 64, 48);
  caster.render(cam);
  EXPECT_EQ(caster.params().uploads(), 1);
  caster.render(cam);
  caster.timeDispatches(cam, 3);
  EXPECT_EQ(caster.params().uploads(), 1);  // the same camera and options: the same bytes
  EXPECT_EQ(caster.params().skipped(), 2);
  caster.render(geo::makeCamera(g, {-8.05, -34.88, 2400, 20, -35, 0}, 50, 64, 48));
  EXPECT_EQ(caster.params().uploads(), 2);
  ro.mode = render::ViewMode::Steps;
  caster.setOptions(ro);
  caster.render(cam);
  EXPECT_EQ(caster.params().uploads(), 3);
}

TEST(ShaderParams, StreamedViewSettles) {
  render::EglContext ctx;
  const clipmap::Store store = clipmap::Store::open(std::string(TC_STORE_DIR) + "/olinda.tcs");
  render::RenderOptions ro;
  ro.streaming = true;
  ro.mode = render::ViewMode::Textured;  // both layers stream
  ro.clip.activeTiles = 3;
  ro.clip.clipTiles = 5;
  render::RayCaster caster(store, ro);
  const geo::Camera cam = geo::makeCamera(store.manifest().georef(), {-8.05, -34.88, 2500, 20, -35, 0}, 50, 64, 48);
  const int frames = caster.settle(cam, 2000);
  EXPECT_GE(frames, 4);
  EXPECT_LT(frames, 2000);
  const render::FrameTiming ft = caster.step(cam);
  EXPECT_EQ(ft.residency.pending, 0u);
  EXPECT_EQ(ft.residency.tilesUploaded, 0);
  EXPECT_GT(caster.colorCache()->tilesResident(), 0u);
}

// NVIDIA's GLSL compiler rejects a write to one component of a vector by an index that is not a
// constant ("can't find __setVectorIndex function in stdlib"): the program does not link there,
// while Mesa takes it. Every shader source is scanned for such a write to a declared vector.
// (Plain string scanning: std::regex trips GCC 12's -Wmaybe-uninitialized in sanitizer builds.)
namespace {

bool identChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string withoutComments(const std::string& src) {
  std::string out;
  for (size_t i = 0; i < src.size(); ++i) {
    if (src.compare(i, 2, "//") == 0) {
      while (i < src.size() && src[i] != '\n') ++i;
      if (i < src.size()) out += '\n';
    } else {
      out += src[i];
    }
  }
  return out;
}

size_t skipSpace(const std::string& s, size_t i) {
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return i;
}

/// The names declared as vectors (vec2..4, dvec, ivec, uvec, bvec; not arrays of them).
std::set<std::string> vectorNames(const std::string& src) {
  std::set<std::string> names;
  for (size_t i = 0; (i = src.find("vec", i)) != std::string::npos; i += 3) {
    size_t start = i;
    if (start > 0 && std::string("dibu").find(src[start - 1]) != std::string::npos) --start;
    if ((start > 0 && identChar(src[start - 1])) || i + 4 > src.size() || src[i + 3] < '2' || src[i + 3] > '4' ||
        (i + 4 < src.size() && identChar(src[i + 4])))
      continue;
    // The declarators: name [= ...] [, name [= ...]] up to ; { or ).
    size_t j = i + 4;
    for (;;) {
      j = skipSpace(src, j);
      size_t k = j;
      while (k < src.size() && identChar(src[k])) ++k;
      if (k == j) break;
      const std::string name = src.substr(j, k - j);
      k = skipSpace(src, k);
      if (k < src.size() && src[k] != '[' && src[k] != '(') names.insert(name);
      int depth = 0;  // on to the next top-level comma
      while (k < src.size() && !(depth == 0 && (src[k] == ',' || src[k] == ';' || src[k] == '{' || src[k] == ')'))) {
        if (src[k] == '(') ++depth;
        if (src[k] == ')') --depth;
        ++k;
      }
      if (k >= src.size() || src[k] != ',') break;
      j = k + 1;
    }
  }
  return names;
}

/// The first "name[index] =" (or +=, -=, *=, /=) with a non-constant index, or "".
std::string variableIndexWrite(const std::string& src, const std::string& name) {
  for (size_t i = 0; (i = src.find(name, i)) != std::string::npos; i += name.size()) {
    if ((i > 0 && identChar(src[i - 1])) || (i + name.size() < src.size() && identChar(src[i + name.size()]))) continue;
    size_t j = skipSpace(src, i + name.size());
    if (j >= src.size() || src[j] != '[') continue;
    const size_t close = src.find(']', j);
    if (close == std::string::npos) continue;
    const std::string index = src.substr(j + 1, close - j - 1);
    size_t k = skipSpace(src, close + 1);
    if (k < src.size() && std::string("+-*/").find(src[k]) != std::string::npos) ++k;
    const bool assign = k + 1 < src.size() && src[k] == '=' && src[k + 1] != '=';
    const bool variable = std::any_of(index.begin(), index.end(),
                                      [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; });
    if (assign && variable) return index;
  }
  return "";
}

}  // namespace

TEST(ShaderLint, NoVectorComponentWrittenByAVariableIndex) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(TC_SOURCE_DIR) / "shaders")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".glsl" && ext != ".comp") continue;
    ++files;
    std::ifstream in(entry.path());
    const std::string src =
        withoutComments(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
    for (const std::string& v : vectorNames(src)) {
      const std::string index = variableIndexWrite(src, v);
      EXPECT_EQ(index, "") << entry.path().filename().string() << ": vector " << v << " written at index [" << index
                           << "]: build the vector whole or use a constant index (NVIDIA does not link it)";
    }
  }
  EXPECT_GE(files, 10);
}

TEST(ShaderSources, ADirectoryInTheEnvironmentOverridesByName) {
  // $TC_SHADER_DIR (shader variants without a rebuild): a file there replaces the embedded one
  // of its name, includes resolve through it too, and a name it lacks stays embedded.
  const std::string embedded = render::expandShaderSource("lod.glsl", {});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tc-shaders-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "refine.glsl") << "// a variant\n#include \"lod.glsl\"\n";
  ::setenv("TC_SHADER_DIR", dir.c_str(), 1);
  const std::string over = render::expandShaderSource("refine.glsl", {});
  const std::string lod = render::expandShaderSource("lod.glsl", {});
  const std::string given = render::expandShaderSource("refine.glsl", {{"refine.glsl", "// given"}});
  ::unsetenv("TC_SHADER_DIR");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(over, "// a variant\n" + embedded + "\n");  // an include ends with its own line end
  EXPECT_EQ(lod, embedded);
  EXPECT_EQ(given, "// given\n");  // sources passed in win over both
  EXPECT_NE(render::expandShaderSource("refine.glsl", {}), over);
}
