#include "app/viewer/Sidecar.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "geo/Error.h"

namespace tc::viewer {

namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

void writeSidecar(const std::string& path, const std::string& store, const geo::CameraPose& p, double fov, int width,
                  int height, const render::RenderOptions& o) {
  std::ostringstream j;
  j << "{\n  \"store\": " << quoted(store) << ",\n"
    << "  \"lat\": " << num(p.latDeg) << ", \"lon\": " << num(p.lonDeg) << ", \"alt\": " << num(p.altM)
    << ", \"heading\": " << num(p.headingDeg) << ", \"pitch\": " << num(p.pitchDeg) << ", \"roll\": " << num(p.rollDeg)
    << ",\n  \"fov\": " << num(fov) << ", \"width\": " << width << ", \"height\": " << height << ",\n"
    << "  \"mode\": " << quoted(render::toString(o.mode)) << ", \"lod\": " << quoted(render::toString(o.lod))
    << ", \"lod_bias\": " << num(o.lodBias) << ", \"height_scale\": " << num(o.heightScale) << ",\n"
    << "  \"refine\": " << quoted(render::toString(o.refine)) << ", \"refine_steps\": " << o.refineSteps
    << ", \"colormap\": " << quoted(o.colormap) << ", \"color_layer\": " << quoted(o.colorLayer) << ",\n"
    << "  \"shade\": " << (o.shade ? 1 : 0) << ", \"sun_azimuth\": " << num(o.sunAzimuthDeg)
    << ", \"sun_elevation\": " << num(o.sunElevationDeg) << ", \"ambient\": " << num(o.ambient) << "\n}\n";
  const std::string tmp = path + ".partial";
  {
    std::ofstream f(tmp);
    f << j.str();
    if (!f) throw fileError(path, "cannot write the sidecar");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw fileError(path, "cannot write the sidecar: " + ec.message());
}

Sidecar readSidecar(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw fileError(path, "cannot open the sidecar");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  // A flat JSON object of numbers and strings (what writeSidecar writes).
  std::map<std::string, std::string> kv;
  size_t i = 0;
  while ((i = t.find('"', i)) != std::string::npos) {
    const size_t k1 = t.find('"', i + 1);
    if (k1 == std::string::npos) break;
    const std::string key = t.substr(i + 1, k1 - i - 1);
    size_t c = t.find_first_not_of(" \t\n", k1 + 1);
    if (c == std::string::npos || t[c] != ':') throw fileError(path, "malformed JSON near '" + key + "'");
    c = t.find_first_not_of(" \t\n", c + 1);
    if (c == std::string::npos) throw fileError(path, "malformed JSON near '" + key + "'");
    std::string value;
    if (t[c] == '"') {
      size_t e = c + 1;
      for (; e < t.size() && t[e] != '"'; ++e) {
        if (t[e] == '\\' && e + 1 < t.size()) ++e;
        value += t[e];
      }
      i = e + 1;
    } else {
      const size_t e = t.find_first_of(",}\n", c);
      value = t.substr(c, e - c);
      i = e;
    }
    kv[key] = value;
  }
  auto str = [&](const char* k) {
    auto it = kv.find(k);
    if (it == kv.end()) throw fileError(path, std::string("no \"") + k + "\" field");
    return it->second;
  };
  auto number = [&](const char* k) {
    const std::string v = str(k);
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end) throw fileError(path, std::string("\"") + k + "\" is not a number");
    return d;
  };
  Sidecar s;
  s.store = str("store");
  s.pose = {number("lat"), number("lon"), number("alt"), number("heading"), number("pitch"), number("roll")};
  s.fov = number("fov");
  s.width = int(number("width"));
  s.height = int(number("height"));
  render::RenderOptions& o = s.options;
  o.mode = render::parseViewMode(str("mode"));
  o.lod = render::parseLodMode(str("lod"));
  o.lodBias = number("lod_bias");
  o.heightScale = number("height_scale");
  o.refine = render::parseRefineMode(str("refine"));
  o.refineSteps = int(number("refine_steps"));
  o.colormap = str("colormap");
  o.colorLayer = str("color_layer");
  o.shade = number("shade") != 0;
  o.sunAzimuthDeg = number("sun_azimuth");
  o.sunElevationDeg = number("sun_elevation");
  o.ambient = number("ambient");
  return s;
}

}  // namespace tc::viewer
