// `-o` writes what OIIO writes (issue 16): one render of the real Olinda store with its Landsat
// layer (CPU backend) as PNG, JPEG, TIFF and OpenEXR, each read back by OIIO: the TIFF holds the
// PNG's bytes, the JPEG is within its compression's error, the EXR is the PNG in linear light;
// a name OIIO-less (.bmp) is one line before anything is rendered.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/ImageSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

std::vector<float> readFloats(const std::string& path, int& w, int& h, int& nc) {
  OIIO::ImageBuf b(path);
  EXPECT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << path << ": " << b.geterror();
  w = b.spec().width;
  h = b.spec().height;
  nc = b.spec().nchannels;
  std::vector<float> px(size_t(w) * size_t(h) * size_t(nc));
  b.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, px.data());
  return px;
}

float srgbEncode(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f; }

}  // namespace

TEST(OutputFormats, OneRenderAsPngJpegTiffAndExr) {
  test::TempDir tmp;
  const std::string common =
      "render '" + test::storeDir() + "/olinda.tcs' --backend cpu --mode textured --size 200x150 --quiet -o ";
  for (const char* name : {"a.png", "a.jpg", "a.tif", "a.exr"}) {
    const test::CmdResult r = test::runTerracast(common + name, tmp.path());
    ASSERT_EQ(r.rc, 0) << name << ": " << r.err;
  }
  const test::Rgba8 png = test::readRgba8(tmp / "a.png");
  ASSERT_EQ(png.width, 200);
  int w = 0, h = 0, nc = 0;
  // TIFF: the same bytes, alpha included.
  const test::Rgba8 tif = test::readRgba8(tmp / "a.tif");
  EXPECT_EQ(tif.px, png.px);
  // JPEG: RGB, within the compression's error on average and nowhere far off.
  const std::vector<float> jpg = readFloats(tmp / "a.jpg", w, h, nc);
  ASSERT_EQ(nc, 3);
  ASSERT_EQ(w, png.width);
  double sum = 0;
  int far = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(double(jpg[size_t((y * w + x) * 3 + c)]) - png.at(x, y)[c] / 255.0);
        sum += d;
        far += d > 0.25;
      }
  EXPECT_LT(sum / (w * h * 3), 6.0 / 255);  // quality 92 over Landsat detail: 3.2 / 255 measured
  EXPECT_LT(far, w * h * 3 / 1000);
  // EXR: half-float RGBA in linear light, the PNG once the sRGB curve is applied again.
  const std::vector<float> exr = readFloats(tmp / "a.exr", w, h, nc);
  ASSERT_EQ(nc, 4);
  int off = 0, darker = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const float lin = exr[size_t((y * w + x) * 4 + c)], s = png.at(x, y)[c] / 255.f;
        off += std::abs(srgbEncode(lin) - s) > 0.6f / 255;
        darker += lin < s - 0.02f;  // linear light is below the encoded value in the mid-tones
      }
  EXPECT_EQ(off, 0);
  EXPECT_GT(darker, w * h);
  // A format -o does not write: one line, nothing rendered or written.
  const test::CmdResult bad = test::runTerracast(common + "a.bmp", tmp.path());
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("a.bmp: -o writes PNG, JPEG, TIFF or OpenEXR"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "a.bmp"));
}
