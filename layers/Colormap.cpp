#include "layers/Colormap.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "geo/Error.h"
#include "geo/InputFile.h"
#include "layers/X11Colours.h"

namespace tc::layers {

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

float linearToSrgb(float v) {
  v = v < 0 ? 0 : (v > 1 ? 1 : v);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

Rgb hsvToRgb(const Rgb& hsv) {
  const float h = std::fmod(std::fmod(hsv[0], 360.f) + 360.f, 360.f) / 60.f, s = hsv[1], v = hsv[2];
  const int i = std::isfinite(h) ? std::min(int(h), 5) : 0;  // int(NaN) is undefined; NaN hue: red's sector
  const float f = h - float(i), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

namespace {

Rgb toLinear(ColorModel m, const Rgb& c) {
  switch (m) {
    case ColorModel::LinearRgb:
      return c;
    case ColorModel::SrgbRgb:
      return {srgbToLinear(c[0]), srgbToLinear(c[1]), srgbToLinear(c[2])};
    case ColorModel::Hsv: {
      const Rgb r = hsvToRgb(c);
      return {srgbToLinear(r[0]), srgbToLinear(r[1]), srgbToLinear(r[2])};
    }
  }
  return c;
}

struct Ctx {
  const std::string& path;
  int line;
  [[noreturn]] void fail(const std::string& what) const {
    throw fileError(path, "line " + std::to_string(line) + ": " + what);
  }
};

double number(const Ctx& c, const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) c.fail(std::string("'") + s + "' is not a " + what);
  return v;
}

// One colour from tokens[i...]: r/g/b, h-s-v, gray, #rrggbb, a name, or "r g b" (three
// numbers). Advances i. Values come back in the table's model (RGB 0..1 or HSV).
Rgb parseColour(const Ctx& c, const std::vector<std::string>& tok, size_t& i, ColorModel model) {
  if (i >= tok.size()) c.fail("a colour is missing");
  std::string s = tok[i++];
  std::string lower = s;
  for (char& ch : lower) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  auto rgb255 = [&](double r, double g, double b) {
    for (double v : {r, g, b})
      if (v < 0 || v > 255) c.fail("colour component " + std::to_string(v) + " is outside 0..255");
    return Rgb{float(r / 255), float(g / 255), float(b / 255)};
  };
  auto toModel = [&](Rgb srgb) -> Rgb {
    if (model != ColorModel::Hsv) return srgb;
    // An RGB colour in an HSV table: convert (the table interpolates in HSV).
    const float mx = std::max({srgb[0], srgb[1], srgb[2]}), mn = std::min({srgb[0], srgb[1], srgb[2]});
    float h = 0;
    if (mx > mn) {
      if (mx == srgb[0])
        h = 60 * std::fmod((srgb[1] - srgb[2]) / (mx - mn), 6.f);
      else if (mx == srgb[1])
        h = 60 * ((srgb[2] - srgb[0]) / (mx - mn) + 2);
      else
        h = 60 * ((srgb[0] - srgb[1]) / (mx - mn) + 4);
    }
    return {h < 0 ? h + 360 : h, mx > 0 ? (mx - mn) / mx : 0, mx};
  };
  if ((lower[0] == 'p' || lower[0] == 'P') && lower.size() > 1 && std::isdigit(static_cast<unsigned char>(lower[1])))
    c.fail("pattern fills are not supported ('" + s + "')");
  if (s.find('/') != std::string::npos) {
    std::vector<std::string> p;
    std::stringstream ss(s);
    for (std::string part; std::getline(ss, part, '/');) p.push_back(part);
    if (p.size() == 4) c.fail("CMYK colours are not supported ('" + s + "')");
    if (p.size() != 3) c.fail("'" + s + "' is not r/g/b");
    return toModel(rgb255(number(c, p[0], "number"), number(c, p[1], "number"), number(c, p[2], "number")));
  }
  if (s.size() > 2 && s.find('-', 1) != std::string::npos && std::isdigit(static_cast<unsigned char>(s[0]))) {
    std::vector<std::string> p;
    std::stringstream ss(s);
    for (std::string part; std::getline(ss, part, '-');) p.push_back(part);
    if (p.size() != 3) c.fail("'" + s + "' is not h-s-v");
    // Checked and the hue wrapped to [0, 360) while doubles (1e95 does not fit a float).
    const double h = number(c, p[0], "hue"), sat = number(c, p[1], "saturation"), val = number(c, p[2], "value");
    if (sat < 0 || sat > 1 || val < 0 || val > 1) c.fail("'" + s + "': saturation and value are 0..1");
    const Rgb hsv{float(std::fmod(std::fmod(h, 360.0) + 360.0, 360.0)), float(sat), float(val)};
    if (model == ColorModel::Hsv) return hsv;
    return hsvToRgb(hsv);
  }
  if (s[0] == '#') {
    if (s.size() != 7) c.fail("'" + s + "' is not #rrggbb");
    const long v = std::strtol(s.c_str() + 1, nullptr, 16);
    return toModel(rgb255(double((v >> 16) & 255), double((v >> 8) & 255), double(v & 255)));
  }
  if (std::isalpha(static_cast<unsigned char>(s[0]))) {
    // Names as X11 spells them (grayN / greyN included), any case, spaces ignored.
    const auto x11 = x11Colour(lower);
    if (!x11) c.fail("unknown colour name '" + s + "' (not an X11 colour)");
    return toModel(rgb255((*x11)[0], (*x11)[1], (*x11)[2]));
  }
  // A plain number: a grey level 0..255.
  const double a = number(c, s, "colour");
  return toModel(rgb255(a, a, a));
}

bool plainNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

/// A colour written as three numbers becomes one r/g/b (or h/s/v) token.
std::string joined(const std::vector<std::string>& t, size_t i) { return t[i] + "/" + t[i + 1] + "/" + t[i + 2]; }

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> t;
  std::stringstream ss(line);
  for (std::string w; ss >> w;) t.push_back(w);
  return t;
}

}  // namespace

Rgb Colormap::linearAt(double z) const {
  if (slices.empty()) return {0.5f, 0.5f, 0.5f};
  if (z < slices.front().z0) return below;
  if (z > slices.back().z1) return above;
  // The last slice whose z0 <= z (z0 <= z < z1; the top slice includes its z1).
  auto it = std::upper_bound(slices.begin(), slices.end(), z, [](double v, const ColorSlice& s) { return v < s.z0; });
  const ColorSlice& s = *(it == slices.begin() ? it : it - 1);
  const double f = s.z1 > s.z0 ? std::clamp((z - s.z0) / (s.z1 - s.z0), 0.0, 1.0) : 0.0;
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[size_t(k)] = float(double(s.c0[size_t(k)]) + f * double(s.c1[size_t(k)] - s.c0[size_t(k)]));
  return toLinear(model, c);
}

Colormap Colormap::fitted(std::optional<std::pair<double, double>> userRange, double dataMin, double dataMax) const {
  Colormap out = *this;
  out.normalised = false;
  if (slices.empty()) return out;
  const double zlo = slices.front().z0, zhi = slices.back().z1;
  std::pair<double, double> r;
  if (normalised) {
    r = userRange ? *userRange : std::pair{dataMin, dataMax};  // as GMT's grdimage stretches a master table
  } else if (userRange) {
    r = *userRange;
  } else {
    return out;
  }
  if (!(r.second > r.first)) r.second = r.first + 1;
  std::function<double(double)> map;
  if (hardHinge && zlo < 0 && zhi > 0) {
    // Each side of the hinge on its own; a range on one side of 0 uses that half of the table.
    if (r.first < 0 && r.second > 0) {
      map = [=](double z) { return z < 0 ? z / -zlo * -r.first : z / zhi * r.second; };
    } else if (r.first >= 0) {
      out.slices.erase(
          std::remove_if(out.slices.begin(), out.slices.end(), [](const ColorSlice& s) { return s.z1 <= 0; }),
          out.slices.end());
      map = [=](double z) { return r.first + std::max(z, 0.0) / zhi * (r.second - r.first); };
    } else {
      out.slices.erase(
          std::remove_if(out.slices.begin(), out.slices.end(), [](const ColorSlice& s) { return s.z0 >= 0; }),
          out.slices.end());
      map = [=](double z) { return r.second - std::min(z, 0.0) / zlo * (r.second - r.first); };
    }
  } else {
    map = [=](double z) { return r.first + (z - zlo) / (zhi - zlo) * (r.second - r.first); };
  }
  for (ColorSlice& s : out.slices) {
    s.z0 = map(s.z0);
    s.z1 = map(s.z1);
  }
  return out;
}

Colormap builtinTopoColormap(double hMaxM) {
  // sRGB 8-bit stops after the usual hypsometric tints (cf. GMT's "globe"/"etopo1" tables).
  struct S {
    float h;
    int r, g, b;
  };
  static const S stops[] = {
      {-11000, 10, 0, 60},   {-8000, 20, 20, 110},  {-6000, 30, 50, 150},  {-4000, 40, 90, 185},  {-2000, 60, 130, 210},
      {-500, 100, 175, 230}, {-50, 150, 210, 240},  {0, 170, 225, 245},    {0.01f, 40, 110, 50},  {100, 70, 140, 60},
      {300, 120, 165, 80},   {600, 190, 190, 110},  {1200, 200, 160, 90},  {2000, 160, 115, 70},  {3000, 130, 100, 85},
      {4000, 150, 145, 140}, {5000, 220, 220, 220}, {6500, 255, 255, 255}, {9000, 255, 255, 255},
  };
  // Land tints span the data: a DSM whose highest point is below the table's snow line gets the
  // whole land ramp over its own range (as GMT's makecpt -T would); the sea stays absolute.
  const double landScale = hMaxM > 0 && hMaxM < 6500 ? std::max(hMaxM / 6500.0, 0.005) : 1.0;
  Colormap m;
  m.name = "default";
  m.model = ColorModel::LinearRgb;
  auto lin = [](const S& s) {
    return Rgb{srgbToLinear(float(s.r) / 255.f), srgbToLinear(float(s.g) / 255.f), srgbToLinear(float(s.b) / 255.f)};
  };
  auto height = [&](const S& s) { return s.h > 0.01f ? double(s.h) * landScale : double(s.h); };
  const size_t n = sizeof stops / sizeof stops[0];
  for (size_t i = 0; i + 1 < n; ++i)
    m.slices.push_back({height(stops[i]), height(stops[i + 1]), lin(stops[i]), lin(stops[i + 1])});
  // At exactly 0 m the sea's colour: the slice [0, 0.01) starts with it.
  m.below = lin(stops[0]);
  m.above = lin(stops[n - 1]);
  m.hardHinge = true;
  return m;
}

Colormap loadCpt(const std::string& path) {
  // The largest tables in cpt-city are a few hundred KiB.
  std::istringstream in(readInputFile(path, "colour table", uint64_t(16) << 20));
  return parseCpt(in, path);
}

Colormap parseCpt(std::istream& in, const std::string& path) {
  Colormap m;
  m.name = std::filesystem::path(path).stem().string();
  m.model = ColorModel::SrgbRgb;
  std::optional<Rgb> back, fore;
  std::vector<std::pair<double, Rgb>> keys;  // categorical "key colour" lines
  std::string line;
  Ctx c{path, 0};
  while (std::getline(in, line)) {
    ++c.line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const size_t semi = line.find(';'); semi != std::string::npos) line.resize(semi);  // a label
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      std::string u = line.substr(first + 1);
      for (char& ch : u) ch = char(std::toupper(static_cast<unsigned char>(ch)));
      u.erase(std::remove_if(u.begin(), u.end(), [](char ch) { return ch == ' ' || ch == '\t'; }), u.end());
      if (u.rfind("COLOR_MODEL=", 0) == 0) {
        const std::string v = u.substr(12);
        if (v == "RGB" || v == "+RGB")
          m.model = ColorModel::SrgbRgb;
        else if (v == "HSV" || v == "+HSV")
          m.model = ColorModel::Hsv;
        else
          c.fail("COLOR_MODEL " + v + " is not supported (RGB or HSV)");
      } else if (u == "HARD_HINGE") {
        m.hardHinge = true;
      } else if (u.rfind("RANGE=", 0) == 0) {
        m.range = parseRange(u.substr(6), path + ": line " + std::to_string(c.line) + ": RANGE");
      }
      continue;
    }
    const std::vector<std::string> t = tokens(line);
    if (t.empty()) continue;  // only other white space (form feed, vertical tab)
    auto colour = [&](std::vector<std::string> one) {
      size_t i = 0;
      return parseColour(c, one, i, m.model);
    };
    if (t[0] == "B" || t[0] == "F" || t[0] == "N") {
      if (t.size() != 2 && t.size() != 4) c.fail("expected '" + t[0] + " colour'");
      const Rgb col = colour({t.size() == 4 ? joined(t, 1) : t[1]});
      if (t[0] == "B") back = col;
      if (t[0] == "F") fore = col;
      continue;  // N (no data) does not arise: nodata cells are never hit
    }
    const double z0 = number(c, t[0], "height");
    if (t.size() == 2) {  // "key colour": categorical
      keys.push_back({z0, colour({t[1]})});
      continue;
    }
    // "z0 colour z1 colour", each colour one token or three numbers.
    size_t k0 = 1, n0 = 1;
    if (t.size() == 8 || (t.size() == 6 && plainNumber(t[1]) && plainNumber(t[2]) && plainNumber(t[3]))) n0 = 3;
    const size_t kz1 = k0 + n0;
    if (kz1 >= t.size()) c.fail("expected 'z0 colour z1 colour'");
    const size_t n1 = t.size() - kz1 - 1;
    if (n1 != 1 && n1 != 3) c.fail("expected 'z0 colour z1 colour'");
    const Rgb c0 = colour({n0 == 3 ? joined(t, k0) : t[k0]});
    const double z1 = number(c, t[kz1], "height");
    const Rgb c1 = colour({n1 == 3 ? joined(t, kz1 + 1) : t[kz1 + 1]});
    if (!(z1 > z0)) c.fail("the slice's upper height is not above its lower one");
    m.slices.push_back({z0, z1, c0, c1});
  }
  if (!keys.empty()) {
    if (!m.slices.empty()) throw fileError(path, "mixes categorical keys with slices");
    std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t k = 0; k < keys.size(); ++k) {
      const double z1 = k + 1 < keys.size() ? keys[k + 1].first : keys[k].first + 1;
      m.slices.push_back({keys[k].first, z1, keys[k].second, keys[k].second});
    }
  }
  if (m.slices.empty()) throw fileError(path, "no colour slices");
  std::sort(m.slices.begin(), m.slices.end(), [](const ColorSlice& a, const ColorSlice& b) { return a.z0 < b.z0; });
  for (size_t k = 1; k < m.slices.size(); ++k)
    if (m.slices[k].z0 < m.slices[k - 1].z1 - 1e-9 * std::max(1.0, std::abs(m.slices[k].z0)))
      throw fileError(path, "slices overlap at " + std::to_string(m.slices[k].z0));
  const double zlo = m.slices.front().z0, zhi = m.slices.back().z1;
  m.normalised = keys.empty() && zlo >= -1 && zhi <= 1 && (zlo == 0 || zlo == -1) && zhi == 1;
  m.below = toLinear(m.model, back.value_or(m.slices.front().c0));
  m.above = toLinear(m.model, fore.value_or(m.slices.back().c1));
  return m;
}

std::pair<double, double> parseRange(const std::string& s, const std::string& what) {
  const size_t slash = s.find('/', s[0] == '-' ? 1 : 0);
  char* e1 = nullptr;
  char* e2 = nullptr;
  if (slash != std::string::npos) {
    const std::string a = s.substr(0, slash), b = s.substr(slash + 1);
    const double lo = std::strtod(a.c_str(), &e1), hi = std::strtod(b.c_str(), &e2);
    if (!a.empty() && !b.empty() && *e1 == '\0' && *e2 == '\0' && std::isfinite(lo) && std::isfinite(hi)) {
      if (!(hi > lo)) throw Error(what + ": '" + s + "' needs LO < HI");
      return {lo, hi};
    }
  }
  throw Error(what + ": '" + s + "' is not LO/HI");
}

Colormap resolveColormap(const std::string& nameOrPath, double hMaxM) {
  if (nameOrPath.empty() || nameOrPath == "default") return builtinTopoColormap(hMaxM);
  namespace fs = std::filesystem;
  // Anything at the path, a dangling link or a link loop included, is the table meant: loadCpt
  // then says what is wrong with it (fs::exists throws on a loop).
  auto present = [](const fs::path& p) {
    std::error_code ec;
    return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
  };
  if (present(nameOrPath)) return loadCpt(nameOrPath);
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("TERRACAST_CPT_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.emplace_back(d);
  }
  dirs.emplace_back(TC_SOURCE_DIR "/data/cpt");
  dirs.emplace_back("/usr/share/gmt/cpt");
  const std::string file =
      nameOrPath.size() > 4 && nameOrPath.substr(nameOrPath.size() - 4) == ".cpt" ? nameOrPath : nameOrPath + ".cpt";
  for (const fs::path& d : dirs)
    for (const fs::path& p : {d / file, d / "gmt" / file})
      if (present(p)) return loadCpt(p.string());
  throw Error("--colormap: no colour table '" + nameOrPath +
              "' (not a file; not found in $TERRACAST_CPT_PATH, data/cpt or /usr/share/gmt/cpt)");
}

}  // namespace tc::layers
