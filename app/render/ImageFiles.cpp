#include "app/render/ImageFiles.h"

#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "geo/AtomicFile.h"
#include "geo/Error.h"

namespace tc::render {

namespace {

/// Encodes the image in memory (OIIO's IOVecOutput) and writes the bytes through an AtomicFile:
/// OIIO's own file writes do not report a full disk (a truncated PNG came out with exit 0), ours
/// check every write, fsync and rename (issue 11).
void writeImage(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw fileError(path, "no image writer for this file type (" + OIIO::geterror() + ")");
  if (!out->supports("ioproxy"))
    throw fileError(path, std::string(out->format_name()) + " writer cannot write to memory");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  bool ok = out->set_ioproxy(&proxy) && out->open(path, spec) && out->write_image(type, data);
  std::string err = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) throw fileError(path, "cannot encode the image: " + (err.empty() ? out->geterror() : err));
  geo::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

void writePng(const std::string& path, const Frame& f) {
  OIIO::ImageSpec spec(f.width, f.height, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  writeImage(path, spec, OIIO::TypeDesc::UINT8, f.rgba.data());
}

void writeExr(const std::string& path, const Frame& f, const geo::Georef& georef) {
  writeExr(path, f, std::vector<geo::Georef>{georef});
}

void writeExr(const std::string& path, const Frame& f, const std::vector<geo::Georef>& georefs) {
  const bool several = !f.store.empty();
  const int nc = several ? 9 : 8;
  OIIO::ImageSpec spec(f.width, f.height, nc, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"lat", "lon", "height", "col", "row", "distance", "level", "steps"};
  if (several) spec.channelnames.push_back("store");
  spec.attribute("compression", "zip");
  const size_t n = size_t(f.width) * size_t(f.height);
  std::vector<float> px(n * nc);
  const float nan = std::nanf("");
  for (size_t i = 0; i < n; ++i) {
    float* o = &px[i * nc];
    const float* h = &f.hit[4 * i];
    const float* in = &f.info[4 * i];
    const size_t s = several ? f.store[i] : 0;
    if (in[2] > 0.5f && s < georefs.size()) {
      const geo::LatLon ll = georefs[s].gridToGeo({double(h[0]), double(h[1])});
      o[0] = float(ll.latDeg);
      o[1] = float(ll.lonDeg);
      o[2] = h[2];
      o[3] = h[0];
      o[4] = h[1];
      o[5] = h[3];
      o[6] = in[0];
    } else {
      for (int c = 0; c < 7; ++c) o[c] = nan;
    }
    o[7] = in[1];
    if (several) o[8] = s < georefs.size() ? float(s) : nan;
  }
  writeImage(path, spec, OIIO::TypeDesc::FLOAT, px.data());
}

}  // namespace tc::render
