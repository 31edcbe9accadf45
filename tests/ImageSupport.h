#pragma once
// Reading back what `terracast render` wrote, for tests that check pixels: an 8-bit RGBA PNG and
// the EXR's named channels (OpenImageIO). Failures are test failures, with the file named.

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <map>
#include <string>
#include <vector>

namespace tc::test {

struct Rgba8 {
  int width = 0, height = 0;
  std::vector<unsigned char> px;  ///< 4 per pixel, row 0 at the top
  const unsigned char* at(int x, int y) const { return &px[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

inline Rgba8 readRgba8(const std::string& path) {
  Rgba8 img;
  OIIO::ImageBuf b(path);
  if (!b.read(0, 0, true, OIIO::TypeDesc::UINT8)) {
    ADD_FAILURE() << path << ": " << b.geterror();
    return img;
  }
  img.width = b.spec().width;
  img.height = b.spec().height;
  img.px.resize(size_t(img.width) * size_t(img.height) * 4, 255);
  // A PNG without alpha reads as 3 channels: fill RGBA explicitly.
  b.get_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, std::min(4, b.spec().nchannels)), OIIO::TypeDesc::UINT8,
               img.px.data(), 4);
  return img;
}

struct ExrChannels {
  int width = 0, height = 0;
  std::map<std::string, std::vector<float>> channel;  ///< by name, one float per pixel
  float at(const std::string& name, int x, int y) const {
    return channel.at(name)[size_t(y) * size_t(width) + size_t(x)];
  }
};

/// The channels of an EXR by name (OpenEXR keeps them sorted by name, not in written order).
inline ExrChannels readExr(const std::string& path) {
  ExrChannels e;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    ADD_FAILURE() << path << ": " << OIIO::geterror();
    return e;
  }
  const OIIO::ImageSpec& s = in->spec();
  e.width = s.width;
  e.height = s.height;
  const size_t n = size_t(s.width) * size_t(s.height), nc = size_t(s.nchannels);
  std::vector<float> raw(n * nc);
  if (!in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, raw.data())) {
    ADD_FAILURE() << path << ": " << in->geterror();
    return e;
  }
  for (size_t c = 0; c < nc; ++c) {
    std::vector<float>& v = e.channel[s.channelnames[c]];
    v.resize(n);
    for (size_t i = 0; i < n; ++i) v[i] = raw[i * nc + c];
  }
  return e;
}

}  // namespace tc::test
