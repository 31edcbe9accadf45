// Layer stacks (issue 13): several colour layers drawn at once, bottom first, each with its own
// opacity and on/off, mixed in linear light over the colour map. On the real ETOPO5 store with
// its real Blue Marble layer plus a SYNTHETIC imagery layer of another resolution (2048 x 1024,
// so each keeps its own pyramid, clipmap and l_tex): the GPU's mix at opacities 1 and 0.5 against
// the CPU's mix of the two layers' single-layer renders, pixel by pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "app/render/RenderOptions.h"
#include "app/render/StoreStack.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "tests/TestSupport.h"

using namespace tc;
namespace fs = std::filesystem;

namespace {

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linearToSrgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

/// ETOPO5's store (its files linked, not copied) with its Blue Marble layer and a SYNTHETIC one.
class LayerStack : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const std::string src = test::storeDir() + "/etopo5.tcs", dst = *dir_ / "e.tcs";
    fs::create_directories(dst + "/color");
    for (const fs::directory_entry& e : fs::directory_iterator(src))
      if (e.is_regular_file()) fs::create_symlink(e.path(), dst + "/" + e.path().filename().string());
    fs::create_directory_symlink(src + "/color/bluemarble.tcs", dst + "/color/bluemarble.tcs");
    const test::CmdResult r =
        test::runTerracast("build --color synthetic:imagery:2048x1024 --color-name synth -o e.tcs --quiet", dir_->path());
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string store() { return *dir_ / "e.tcs"; }

  /// A straight-down and an oblique view, unshaded, textured, with these layers.
  static std::vector<render::Frame> renderWith(const std::string& layers) {
    const clipmap::Store s = clipmap::Store::open(store());
    render::RenderOptions ro;
    ro.mode = render::ViewMode::Textured;
    ro.shade = false;
    ro.layers = render::parseLayers(layers);
    render::RayCaster caster(s, ro);
    std::vector<render::Frame> out;
    for (const geo::CameraPose& p : {geo::CameraPose{45, 10, 4000000, 0, -90, 0}, geo::CameraPose{30, -20, 2500000, 40, -30, 0}})
      out.push_back(caster.render(geo::makeCamera(s.manifest().georef(), p, 40, 160, 120)));
    return out;
  }

  static test::TempDir* dir_;
};
test::TempDir* LayerStack::dir_ = nullptr;

}  // namespace

TEST_F(LayerStack, DefaultStackIsEveryLayerCoarsestAtTheBottom) {
  const std::vector<render::LayerChoice> l = render::resolveLayers(render::RenderOptions{}, store());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name, "synth");  // 0.176 degrees a texel
  EXPECT_EQ(l[1].name, "bluemarble");  // 0.088 degrees
  EXPECT_EQ(l[0].opacity, 1.0);
  render::RenderOptions ro;
  ro.layers = render::parseLayers("bluemarble:0.25:off");
  const std::vector<render::LayerChoice> one = render::resolveLayers(ro, store());
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].opacity, 0.25);
  EXPECT_FALSE(one[0].visible);
  EXPECT_EQ(render::formatLayers(one), "bluemarble:0.25:off");
  ro.layers = render::parseLayers("bluemarble,nope");
  EXPECT_THROW(render::resolveLayers(ro, store()), Error);
}

TEST_F(LayerStack, TwoLayersAtOpacitiesOneAndHalfMixInLinearLight) {
  render::EglContext ctx;
  const std::vector<render::Frame> a = renderWith("bluemarble"), b = renderWith("synth"),
                                   mix = renderWith("bluemarble,synth:0.5");
  size_t hits = 0, off1 = 0, srgbOff3 = 0;
  int worst = 0;
  for (size_t v = 0; v < a.size(); ++v)
    for (size_t i = 0; i < size_t(a[v].width * a[v].height); ++i) {
      if (std::isnan(a[v].hit[4 * i])) continue;
      ASSERT_FALSE(std::isnan(mix[v].hit[4 * i]));  // the same rays, whatever the colour
      ++hits;
      bool srgbFar = false;
      for (int c = 0; c < 3; ++c) {
        const double la = srgbToLinear(a[v].rgba[4 * i + c] / 255.0), lb = srgbToLinear(b[v].rgba[4 * i + c] / 255.0);
        const double expected = 255.0 * linearToSrgb(0.5 * la + 0.5 * lb);
        const int d = int(std::lround(std::abs(expected - double(mix[v].rgba[4 * i + c]))));
        worst = std::max(worst, d);
        off1 += d > 1;
        // Mixed in sRGB (the wrong space) the pixel would read the mean of the 8-bit values.
        const double naive = 0.5 * (a[v].rgba[4 * i + c] + b[v].rgba[4 * i + c]);
        srgbFar = srgbFar || std::abs(naive - double(mix[v].rgba[4 * i + c])) > 3;
      }
      srgbOff3 += srgbFar;
    }
  EXPECT_GT(hits, 10000u);
  // Each of the three renders is quantised to 8 bits: the CPU's mix of two quantised inputs is
  // within a level or two of the GPU's mix of the unquantised ones.
  EXPECT_LE(worst, 2);
  EXPECT_LT(double(off1), 0.01 * double(3 * hits)) << off1 << " channels off by 2";
  // The test tells the spaces apart: a mix in sRGB would be more than 3 levels off here.
  EXPECT_GT(double(srgbOff3), 0.2 * double(hits)) << srgbOff3 << " of " << hits;
}

TEST_F(LayerStack, AnOffOrTransparentLayerIsNotDrawnAndOrderMatters) {
  render::EglContext ctx;
  const std::vector<render::Frame> a = renderWith("bluemarble"), off = renderWith("bluemarble,synth:off"),
                                   zero = renderWith("bluemarble,synth:0"), flip = renderWith("synth,bluemarble:0.25"),
                                   mix = renderWith("bluemarble,synth:0.25");
  for (size_t v = 0; v < a.size(); ++v) {
    EXPECT_EQ(off[v].rgba, a[v].rgba);
    EXPECT_EQ(zero[v].rgba, a[v].rgba);
    size_t differ = 0, hits = 0;
    for (size_t i = 0; i < size_t(mix[v].width * mix[v].height); ++i) {
      if (std::isnan(mix[v].hit[4 * i])) continue;
      ++hits;
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(flip[v].rgba[4 * i + c]) - int(mix[v].rgba[4 * i + c])));
      differ += d > 4;
    }
    EXPECT_GT(differ, hits / 2) << "a quarter of bluemarble over synth is not a quarter of synth over bluemarble";
  }
}

TEST_F(LayerStack, OpacityChangesKeepTheLayersOpen) {
  render::EglContext ctx;
  const clipmap::Store s = clipmap::Store::open(store());
  render::RenderOptions ro;
  ro.mode = render::ViewMode::Textured;
  ro.shade = false;
  render::RayCaster caster(s, ro);
  ASSERT_EQ(caster.colorLayers().size(), 2u);
  const geo::Camera cam = geo::makeCamera(s.manifest().georef(), {45, 10, 4000000, 0, -90, 0}, 40, 160, 120);
  const std::vector<uint8_t> both = caster.render(cam).rgba;
  const uint64_t uploaded = caster.bytesUploaded();
  ro.layers = render::parseLayers("synth,bluemarble:off");
  caster.setOptions(ro);
  EXPECT_FALSE(caster.colorLayers()[1].visible);
  const std::vector<uint8_t> synthOnly = caster.render(cam).rgba;
  EXPECT_EQ(caster.bytesUploaded(), uploaded);  // nothing reloaded
  EXPECT_NE(synthOnly, both);
  EXPECT_EQ(synthOnly, renderWith("synth")[0].rgba);
  EXPECT_GT(caster.colorGpuBytes(0), 0u);
  EXPECT_GT(caster.colorGpuBytes(1), caster.colorGpuBytes(0));  // Blue Marble has 4x the texels
}

TEST_F(LayerStack, StoresCastTogetherEachDrawTheLayersTheyHave) {
  // ETOPO5 (bluemarble, synth) with Olinda (landsat): one stack names layers of both; each
  // store draws its own, a store with none of them its colour map.
  render::EglContext ctx;
  const clipmap::Store world = clipmap::Store::open(store());
  const clipmap::Store olinda = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  render::RenderOptions ro;
  ro.mode = render::ViewMode::Textured;
  ro.width = 64;
  ro.height = 48;
  ro.layers = render::parseLayers("bluemarble,landsat:0.5");
  render::StoreStack stack({&world, &olinda}, ro);
  ASSERT_EQ(stack.caster(0).colorLayers().size(), 1u);
  EXPECT_EQ(stack.caster(0).colorLayers()[0].name, "bluemarble");
  ASSERT_EQ(stack.caster(1).colorLayers().size(), 1u);
  EXPECT_EQ(stack.caster(1).colorLayers()[0].opacity, 0.5);
  ro.layers = render::parseLayers("synth");
  render::StoreStack synthOnly({&world, &olinda}, ro);
  EXPECT_TRUE(synthOnly.caster(1).colorLayers().empty());
  EXPECT_EQ(synthOnly.caster(1).options().mode, render::ViewMode::Colormap);
  ro.layers = render::parseLayers("bluemarble,nope");
  try {
    render::StoreStack bad({&world, &olinda}, ro);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--layers: 'nope' is not a colour layer of any of the 2 stores"), std::string::npos)
        << e.what();
  }
}
