// `-o` writes what OIIO writes (issue 16): one render of the real Olinda store with its Landsat
// layer (CPU backend) as PNG, JPEG, TIFF and OpenEXR, each read back by OIIO: the TIFF holds the
// PNG's bytes, the JPEG is within its compression's error, the EXR is the PNG in linear light;
// a name OIIO-less (.bmp) is one line before anything is rendered.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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

namespace {

/// Every frame of a video decoded by ffmpeg to 8-bit RGB (BT.709, limited range: as the video
/// is tagged), `w` x `h` each; empty when ffmpeg cannot read it.
std::vector<std::vector<unsigned char>> decodeVideo(const std::string& path, const std::string& dir, int w, int h) {
  const std::string raw = dir + "/decoded.rgb";
  const std::string cmd = "ffmpeg -v error -y -i '" + path +
                          "' -vf scale=in_color_matrix=bt709:in_range=tv,format=rgb24 -f rawvideo '" + raw + "'";
  if (std::system(cmd.c_str()) != 0) return {};
  std::ifstream in(raw, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t frame = size_t(w) * size_t(h) * 3;
  std::vector<std::vector<unsigned char>> frames;
  for (size_t o = 0; o + frame <= bytes.size(); o += frame)
    frames.emplace_back(bytes.begin() + ptrdiff_t(o), bytes.begin() + ptrdiff_t(o + frame));
  return frames;
}

/// Names in a directory (the temporaries a video leaves are dot files).
std::vector<std::string> namesIn(const std::string& dir) {
  std::vector<std::string> n;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

std::string commandOutput(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[256];
  for (size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  if (p) ::pclose(p);
  return out;
}

const char* kFlight = "t,lat,lon,alt,heading,pitch,roll\n0,57.70,11.90,800,270,-20,0\n2,57.70,11.80,800,270,-20,0\n";

}  // namespace

// A flight as a video (issue 16): the same frames as the PNG pattern gives, encoded by ffmpeg
// (H.264 in MP4, VP9 in WebM): as many frames as the flight has, at 1/--step frames a second,
// the odd size padded to an even one, and each frame the PNG's within the codec's error with no
// colour shift (the BT.709 matrix it is tagged with: a BT.601 encode shifted green by 4 / 255).
TEST(OutputFormats, FlightAsVideo) {
  test::TempDir tmp;
  { std::ofstream(tmp / "f.csv") << kFlight; }
  const std::string common =
      "render '" + test::storeDir() + "/srtm3.tcs' --backend cpu --flight f.csv --step 0.2 --size 161x91 --quiet -o ";
  ASSERT_EQ(test::runTerracast(common + "'p_%03d.png'", tmp.path()).rc, 0);
  for (const char* video : {"v.mp4", "v.webm"}) {
    const test::CmdResult r = test::runTerracast(common + video, tmp.path());
    ASSERT_EQ(r.rc, 0) << video << ": " << r.err;
    const int w = 162, h = 92;  // padded to even sizes for 4:2:0
    const auto frames = decodeVideo(tmp / video, tmp.path(), w, h);
    ASSERT_EQ(frames.size(), 11u) << video;  // 0 .. 2 s every 0.2 s
    double bias[3] = {0, 0, 0}, err = 0;
    size_t n = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      std::string name = std::to_string(k);
      name = "p_" + std::string(3 - name.size(), '0') + name + ".png";
      const test::Rgba8 png = test::readRgba8(tmp / name);
      ASSERT_EQ(png.width, 161);
      for (int y = 0; y < 91; ++y)
        for (int x = 0; x < 161; ++x, ++n)
          for (int c = 0; c < 3; ++c) {
            const double d = double(png.at(x, y)[c]) - double(frames[k][(size_t(y) * w + size_t(x)) * 3 + size_t(c)]);
            bias[c] += d;
            err += std::abs(d);
          }
    }
    EXPECT_LT(err / double(3 * n), 6.0) << video;  // 3.9 / 255 measured for H.264 (CRF 18) at this small size
    for (double b : bias) EXPECT_LT(std::abs(b / double(n)), 2.0) << video;
  }
  const std::string rate = commandOutput(
      "ffprobe -v error -select_streams v -show_entries stream=r_frame_rate -of csv=p=0 '" + tmp / "v.mp4" + "'");
  EXPECT_EQ(rate.substr(0, 4), "5/1\n");
}

// No ffmpeg, or an ffmpeg that fails: one line naming the video and what to do, exit 1, and
// nothing left in the directory (no video, no temporary).
TEST(OutputFormats, VideoWithoutAWorkingFfmpeg) {
  test::TempDir tmp;
  { std::ofstream(tmp / "f.csv") << kFlight; }
  const std::string common =
      "render '" + test::storeDir() + "/srtm3.tcs' --backend cpu --flight f.csv --step 0.5 --size 64x36 -o v.mp4";
  ::setenv("TC_FFMPEG", "/nonexistent/ffmpeg", 1);
  const test::CmdResult none = test::runTerracast(common, tmp.path());
  ::setenv("TC_FFMPEG", "/bin/false", 1);
  const test::CmdResult fails = test::runTerracast(common, tmp.path());
  ::unsetenv("TC_FFMPEG");
  EXPECT_EQ(none.rc, 1);
  EXPECT_NE(none.err.find("v.mp4: writing a video needs ffmpeg, which is not installed"), std::string::npos)
      << none.err;
  EXPECT_NE(none.err.find("apt-get install ffmpeg"), std::string::npos) << none.err;
  EXPECT_EQ(fails.rc, 1);
  // When ffmpeg's exit is seen depends on the pipe: at a frame ("stopped after N frames") or at
  // the end ("failed"); either way its status.
  EXPECT_NE(fails.err.find("v.mp4: ffmpeg "), std::string::npos) << fails.err;
  EXPECT_NE(fails.err.find("(exit 1)"), std::string::npos) << fails.err;
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"f.csv", "stderr.txt"}));
  // A video of a still: pointed to --flight.
  const test::CmdResult still =
      test::runTerracast("render '" + test::storeDir() + "/srtm3.tcs' --backend cpu -o s.mp4", tmp.path());
  EXPECT_EQ(still.rc, 1);
  EXPECT_NE(still.err.find("(a video is made of a flight: --flight F.csv)"), std::string::npos) << still.err;
  // A kind of video ffmpeg could write but terracast does not: one line, not a frames directory.
  for (const char* name : {"v.avi", "v.M4V", "v.ogv"}) {
    const test::CmdResult other = test::runTerracast(
        "render '" + test::storeDir() + "/srtm3.tcs' --backend cpu --flight f.csv --step 0.5 --size 64x36 -o " + name,
        tmp.path());
    EXPECT_EQ(other.rc, 1) << name;
    EXPECT_NE(other.err.find(std::string(name) + ": is a kind of video terracast does not write: name it .mp4, "),
              std::string::npos)
        << other.err;
  }
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"f.csv", "stderr.txt"}));
}
