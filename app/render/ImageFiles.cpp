#include "app/render/ImageFiles.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <cpl_vsi.h>
#include <gdal.h>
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


void writeDisplayImage(const std::string& path, const Frame& f) {
  const std::string e = lowerExtension(path);
  const size_t n = size_t(f.width) * size_t(f.height);
  if (e == ".png") return writePng(path, f);
  if (e == ".jpg" || e == ".jpeg") {
    std::vector<uint8_t> rgb(n * 3);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) rgb[3 * i + size_t(c)] = f.rgba[4 * i + size_t(c)];
    OIIO::ImageSpec spec(f.width, f.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("CompressionQuality", 92);
    return writeImage(path, spec, OIIO::TypeDesc::UINT8, rgb.data());
  }
  if (e == ".tif" || e == ".tiff") {
    // Through GDAL's GTiff into memory: OIIO 2.4's TIFF writer makes a broken file through an
    // IOProxy (no ImageLength), and its own file writes do not report a full disk.
    GDALAllRegister();
    GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", f.width, f.height, 4, GDT_Byte, nullptr);
    if (!mem) throw fileError(path, std::string("GDAL cannot make the image (") + CPLGetLastErrorMsg() + ")");
    int bands[4] = {1, 2, 3, 4};
    CPLErr err = GDALDatasetRasterIO(mem, GF_Write, 0, 0, f.width, f.height, const_cast<uint8_t*>(f.rgba.data()),
                                     f.width, f.height, GDT_Byte, 4, bands, 4, 4 * f.width, 1);
    const std::string vsi = "/vsimem/tc_display_" + std::to_string(uintptr_t(&f)) + ".tif";
    const char* opts[] = {"PHOTOMETRIC=RGB", "ALPHA=NON-PREMULTIPLIED", "COMPRESS=DEFLATE", nullptr};
    GDALDatasetH tif = err == CE_None ? GDALCreateCopy(GDALGetDriverByName("GTiff"), vsi.c_str(), mem, FALSE,
                                                       const_cast<char**>(opts), nullptr, nullptr)
                                      : nullptr;
    GDALClose(mem);
    if (!tif) throw fileError(path, std::string("cannot encode the image: ") + CPLGetLastErrorMsg());
    GDALClose(tif);
    vsi_l_offset bytes = 0;
    GByte* buf = VSIGetMemFileBuffer(vsi.c_str(), &bytes, FALSE);
    try {
      if (!buf || bytes == 0) throw fileError(path, "GDAL wrote no TIFF");
      geo::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buf), size_t(bytes)));
    } catch (...) {
      VSIUnlink(vsi.c_str());
      throw;
    }
    VSIUnlink(vsi.c_str());
    return;
  }
  if (e == ".exr") {
    // The display's sRGB curve undone (IEC 61966-2-1), alpha as is: linear light, as EXR is.
    float lut[256];
    for (int i = 0; i < 256; ++i) {
      const float v = float(i) / 255.f;
      lut[i] = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    }
    std::vector<float> px(n * 4);
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) px[4 * i + size_t(c)] = lut[f.rgba[4 * i + size_t(c)]];
      px[4 * i + 3] = float(f.rgba[4 * i + 3]) / 255.f;
    }
    OIIO::ImageSpec spec(f.width, f.height, 4, OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("compression", "zip");
    return writeImage(path, spec, OIIO::TypeDesc::FLOAT, px.data());
  }
  throw fileError(path, std::string("-o writes ") + kDisplayImageNames + "; give one of those names");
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
