#pragma once
// Included once by every GPU test program: before its tests run it opens an EGL context, prints
// GL_RENDERER once, and — when $TC_EXPECT_RENDERER is set (e.g. "llvmpipe" in CI, "H100" on the
// device) — fails the program unless GL_RENDERER contains it, so that a run on an unexpected
// renderer (a software fallback on the GPU machine, a GPU where goldens expect llvmpipe) cannot
// pass silently.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "app/render/EglContext.h"

namespace tc::test {

/// "" if renderer is acceptable under $TC_EXPECT_RENDERER, else the complaint.
inline std::string rendererMismatch(const std::string& renderer) {
  const char* want = std::getenv("TC_EXPECT_RENDERER");
  if (!want || !*want || renderer.find(want) != std::string::npos) return "";
  return "GL_RENDERER '" + renderer + "' does not contain TC_EXPECT_RENDERER '" + want + "'";
}

class RendererCheck final : public ::testing::Environment {
 public:
  void SetUp() override {
    const render::EglContext ctx;
    std::printf("GL_RENDERER: %s | %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str(), ctx.platform().c_str());
    std::fflush(stdout);
    const std::string bad = rendererMismatch(ctx.renderer());
    if (!bad.empty()) ADD_FAILURE() << bad;
  }
};

// One registration per test program (each includes this header from its one source file).
inline ::testing::Environment* const kRendererCheck = ::testing::AddGlobalTestEnvironment(new RendererCheck);

/// A test suite whose tests share one GL context, made before the first and destroyed after the
/// last. Base: ::testing::Test, or ::testing::TestWithParam<T> for a parameterised suite.
template <class Base = ::testing::Test>
class GlSuite : public Base {
 protected:
  static void SetUpTestSuite() { context() = std::make_unique<render::EglContext>(); }
  static void TearDownTestSuite() { context().reset(); }

 private:
  static std::unique_ptr<render::EglContext>& context() {
    static std::unique_ptr<render::EglContext> c;
    return c;
  }
};

}  // namespace tc::test
