#include "app/render/RenderOptions.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "app/render/OptionText.h"
#include "clipmap/ColorLayer.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "geo/Number.h"
#include "layers/Colormap.h"

namespace tc::render {

using namespace detail;
using T = OptionType;
constexpr unsigned kAll = kCli | kJson | kScript;

std::string detail::fmt(double v) {
  const bool plain = v == 0 || (std::abs(v) >= 1e-5 && std::abs(v) < 1e15);  // no exponent wanted
  for (int prec = 1; prec <= 17; ++prec) {
    char s[40];
    std::snprintf(s, sizeof s, "%.*g", prec, v);
    if (std::strtod(s, nullptr) == v && (!plain || !std::strchr(s, 'e'))) return s;
  }
  for (int prec = 0; prec <= 20; ++prec) {  // e.g. 50 at precision 1 is "5e+01": fixed notation
    char s[64];
    std::snprintf(s, sizeof s, "%.*f", prec, v);
    if (std::strtod(s, nullptr) == v) return s;
  }
  return "nan";
}

bool detail::parseNumber(const std::string& s, double& out) {
  const std::optional<double> v = geo::parseFinite(s);  // the one strict parser (geo/Number.h)
  if (v) out = *v;
  return v.has_value();
}

namespace {

int coresBy(int div, int lo, int hi) { return std::clamp(int(std::thread::hardware_concurrency()) / div, lo, hi); }

Error bad(const OptionSpec& s, const std::string& value) {
  return Error(std::string("--") + s.name + ": '" + value + "' is not " + s.validRange());
}

}  // namespace

RenderOptions::RenderOptions() {
  // Reader threads: a quarter of the cores, 2 to 4 (reads are short; more only contend).
  clip.workers = coresBy(4, 2, 4);
  uploadThreads = coresBy(4, 1, 4);
}

std::string OptionSpec::jsonKey() const {
  std::string k = name;
  std::replace(k.begin(), k.end(), '-', '_');
  return k;
}

std::string OptionSpec::validRange() const {
  const std::string u = *unit ? std::string(" ") + unit : "";
  switch (type) {
    case T::Real:
      return "a number in " + fmt(min) + ".." + fmt(max) + u;
    case T::Int:
      return "an integer in " + fmt(min) + ".." + fmt(max) + u;
    case T::Choice: {
      std::string c = "one of ";
      for (size_t i = 0; i < choices.size(); ++i) c += (i ? ", " : "") + std::string(choices[i]);
      return c;
    }
    case T::OnOff:
    case T::Flag:
      return "on or off";
    case T::Text:
      return nonEmpty ? "a non-empty name or path (one line)" : "a name or path (one line)";
    case T::Size:
      return "WIDTHxHEIGHT, each an integer in " + fmt(min) + ".." + fmt(max);
    case T::Sun:
      return "AZIMUTH,ELEVATION in degrees (azimuth " + fmt(min) + ".." + fmt(max) + ", elevation -90..90)";
    case T::Range:
      return "LO/HI in metres with LO < HI (each within +-" + fmt(kMaxRangeM) + "), or auto";
  }
  return "valid";
}

void OptionSpec::apply(RenderOptions& o, const std::string& v) const {
  if (!checkValue(*this, v)) throw bad(*this, v);
  set(o, v);
}

const std::vector<OptionSpec>& optionTable() {
  static const std::vector<OptionSpec> table = makeTable();
  return table;
}

const OptionSpec* findOption(std::string_view name) {
  while (!name.empty() && name.front() == '-') name.remove_prefix(1);
  for (const OptionSpec& s : optionTable()) {
    const std::string k = s.jsonKey();
    if (name == s.name || name == k) return &s;
  }
  return nullptr;
}

namespace {
size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string nearestName(std::string_view name, const std::vector<std::string>& candidates) {
  while (!name.empty() && name.front() == '-') name.remove_prefix(1);
  std::string best;
  size_t bestD = std::max<size_t>(2, name.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::string_view cv = c;
    while (!cv.empty() && cv.front() == '-') cv.remove_prefix(1);
    const bool prefix = name.size() >= 3 && cv.substr(0, name.size()) == name;
    // The distance is at least the difference of the lengths: a word far longer than every name
    // (a hostile script line) costs no quadratic comparison.
    const size_t lengthGap = name.size() > cv.size() ? name.size() - cv.size() : cv.size() - name.size();
    if (!prefix && lengthGap >= bestD) continue;
    const size_t d = editDistance(name, cv);
    if (d < bestD || (prefix && bestD > 1)) {
      bestD = prefix ? 1 : d;
      best = c;
    }
  }
  return best;
}

std::string nearestOption(std::string_view name, unsigned scope) {
  std::vector<std::string> names;
  for (const OptionSpec& s : optionTable())
    if (s.scope & scope) names.push_back(s.name);
  return nearestName(name, names);
}

void setOption(RenderOptions& o, std::string_view name, const std::string& value) {
  const OptionSpec* s = findOption(name);
  if (!s) {
    const std::string near = nearestOption(name, kAll);
    throw Error("unknown option '" + std::string(name) + "'" + (near.empty() ? "" : "; did you mean " + near + "?"));
  }
  s->apply(o, value);
}

std::string optionValue(const RenderOptions& o, std::string_view name) {
  const OptionSpec* s = findOption(name);
  if (!s) throw Error("unknown option '" + std::string(name) + "'");
  return s->get(o);
}

void validate(const RenderOptions& o) {
  if (o.clip.clipTiles < o.clip.activeTiles)
    throw Error("--clip-area: '" + std::to_string(o.clip.clipTiles) + "' is smaller than --active-area (" +
                std::to_string(o.clip.activeTiles) + "); the clip area holds the active area");
}

std::vector<LayerChoice> parseLayers(const std::string& text) {
  std::vector<LayerChoice> out;
  if (text.empty()) return out;
  const char* const fix = " (write NAME[:OPACITY][:off],... bottom first, e.g. bluemarble,city:0.5)";
  size_t at = 0;
  while (true) {
    const size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    LayerChoice c;
    size_t colon = part.find(':');
    c.name = part.substr(0, colon);
    if (c.name.empty()) throw Error("--layers: '" + text + "' has a layer without a name" + fix);
    for (const LayerChoice& o : out)
      if (o.name == c.name) throw Error("--layers: '" + c.name + "' is listed twice in '" + text + "'");
    bool haveOpacity = false;
    while (colon != std::string::npos) {
      const size_t next = part.find(':', colon + 1);
      const std::string f = part.substr(colon + 1, next == std::string::npos ? std::string::npos : next - colon - 1);
      double v = 0;
      if (f == "off" || f == "on") {
        c.visible = f == "on";
      } else if (!haveOpacity && detail::parseNumber(f, v) && v >= 0 && v <= 1) {
        c.opacity = v;
        haveOpacity = true;
      } else {
        throw Error("--layers: '" + f + "' in '" + part + "' is neither an opacity in 0..1 nor on/off" + fix);
      }
      colon = next;
    }
    out.push_back(c);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (int(out.size()) > kMaxDrawnLayers)
    throw Error("--layers: '" + text + "' names " + std::to_string(out.size()) + " layers; at most " +
                std::to_string(kMaxDrawnLayers) + " are drawn at once");
  return out;
}

std::string formatLayers(const std::vector<LayerChoice>& layers) {
  std::string s;
  for (const LayerChoice& c : layers) {
    if (!s.empty()) s += ",";
    s += c.name;
    if (c.opacity != 1) s += ":" + detail::fmt(c.opacity);
    if (!c.visible) s += ":off";
  }
  return s;
}

namespace {

/// Every layer --layers names is one of `names` (the store's own), or one error listing them.
void checkLayerNames(const RenderOptions& o, const std::string& storePath, const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& l : names) list += (list.empty() ? "" : ", ") + l;
  for (const LayerChoice& c : o.layers)
    if (std::find(names.begin(), names.end(), c.name) == names.end())
      throw Error("--layers: '" + c.name + "' is not a colour layer of " + storePath +
                  (names.empty() ? " (it has none)" : " (it has " + list + ")"));
}

}  // namespace

std::vector<LayerChoice> resolveLayers(const RenderOptions& o, const std::string& storePath) {
  const std::vector<std::string> names = clipmap::listColorLayers(storePath);
  checkLayerNames(o, storePath, names);
  if (!o.layers.empty()) return o.layers;
  // Every layer, coarsest at the bottom: by the ground size of a texel (the layers share the
  // heights' CRS, so their grid steps compare), then by name; overlays (vector layers) above all
  // imagery.
  std::vector<std::pair<std::pair<bool, double>, std::string>> bySize;
  for (const std::string& n : names) {
    double texel = 0;
    bool overlay = false;
    if (names.size() > 1) {
      const clipmap::Manifest m =
          clipmap::Store::open(clipmap::colorLayerDir(storePath, n), clipmap::Texel::Rgba8Srgb).manifest();
      texel = std::abs(m.transform.dx * m.transform.dy);
      overlay = m.overlay;
    }
    bySize.push_back({{overlay, -texel}, n});
  }
  std::sort(bySize.begin(), bySize.end());
  if (int(bySize.size()) > kMaxDrawnLayers) bySize.erase(bySize.begin(), bySize.end() - kMaxDrawnLayers);
  std::vector<LayerChoice> out;
  for (const auto& [size, n] : bySize) out.push_back({n});
  return out;
}

void validateFor(const RenderOptions& o, const std::string& storePath) {
  validate(o);
  // Names only: the default stack is every layer, so it is empty exactly when the store has none,
  // and no layer's manifest needs opening to say so.
  const std::vector<std::string> names = clipmap::listColorLayers(storePath);
  checkLayerNames(o, storePath, names);
  if (needsColorLayer(o.mode) && names.empty())
    throw Error("--mode " + std::string(toString(o.mode)) + ": " + storePath +
                " has no colour layer (add one: terracast build --color IMG -o STORE)");
}

void validateForStores(const RenderOptions& o, const std::vector<std::string>& storePaths) {
  if (storePaths.size() == 1) return validateFor(o, storePaths[0]);
  validate(o);
  std::vector<std::string> all;
  for (const std::string& p : storePaths)
    for (const std::string& n : clipmap::listColorLayers(p))
      if (std::find(all.begin(), all.end(), n) == all.end()) all.push_back(n);
  std::string list;
  for (const std::string& l : all) list += (list.empty() ? "" : ", ") + l;
  for (const LayerChoice& c : o.layers)
    if (std::find(all.begin(), all.end(), c.name) == all.end())
      throw Error("--layers: '" + c.name + "' is not a colour layer of any of the " + std::to_string(storePaths.size()) +
                  " stores" + (all.empty() ? " (they have none)" : " (they have " + list + ")"));
  if (needsColorLayer(o.mode) && all.empty())
    throw Error("--mode " + std::string(toString(o.mode)) +
                ": none of the stores has a colour layer (add one: terracast build --color IMG -o STORE)");
}

RenderOptions optionsForStore(const RenderOptions& o, const std::string& storePath) {
  return optionsForStore(o, clipmap::listColorLayers(storePath));
}

RenderOptions optionsForStore(const RenderOptions& o, const std::vector<std::string>& names) {
  RenderOptions r = o;
  if (!needsColorLayer(o.mode)) return r;
  r.layers.clear();
  for (const LayerChoice& c : o.layers)
    if (std::find(names.begin(), names.end(), c.name) != names.end()) r.layers.push_back(c);
  if (names.empty() || (!o.layers.empty() && r.layers.empty())) r.mode = ViewMode::Colormap;
  return r;
}

LodMode effectiveLod(const RenderOptions& o) {
  if (o.lod != LodMode::Auto) return o.lod;
  return o.maxErrorPx > 0 ? LodMode::Pixel : LodMode::Exact;
}

double effectiveLodBias(const RenderOptions& o) {
  return o.lod == LodMode::Auto && o.maxErrorPx > 0 ? o.lodBias + std::log2(o.maxErrorPx) : o.lodBias;
}

std::string accuracyText(const RenderOptions& o) {
  std::string s = std::string("lod ") + toString(o.lod);
  if (o.lodBias != 0) s += " bias " + detail::fmt(o.lodBias);
  if (o.lodTest != LodTest::Faces && o.lod != LodMode::Exact) s += std::string(" (test ") + toString(o.lodTest) + ")";
  s += std::string(", refine ") + toString(o.refine);
  if (o.refine == RefineMode::Bicubic) s += " " + (o.refineSteps > 0 ? std::to_string(o.refineSteps) : "auto") + " steps";
  if (o.lod == LodMode::Auto || o.refine == RefineMode::Auto || (o.refine == RefineMode::Bicubic && o.refineSteps == 0))
    s += ", max-error " + detail::fmt(o.maxErrorPx) + " px";
  return s;
}

LodMode parseLodMode(const std::string& s) {
  const int i = indexOf(kLodNames, s);
  if (i < 0) throw bad(*findOption("lod"), s);
  return LodMode(i);
}

ViewMode parseViewMode(const std::string& s) {
  const int i = indexOf(kModeNames, s);
  if (i < 0) throw bad(*findOption("mode"), s);
  return ViewMode(i);
}

RefineMode parseRefineMode(const std::string& s) {
  const int i = indexOf(kRefineNames, s);
  if (i < 0) throw bad(*findOption("refine"), s);
  return RefineMode(i);
}

EarthModel parseEarthModel(const std::string& s) {
  const int i = indexOf(kEarthNames, s);
  if (i < 0) throw bad(*findOption("earth"), s);
  return EarthModel(i);
}

const char* toString(LodMode m) { return kLodNames[std::clamp(int(m), 0, 3)]; }
const char* toString(ViewMode m) { return kModeNames[std::clamp(int(m), 0, 6)]; }
const char* toString(Traversal t) { return kTraversalNames[std::clamp(int(t), 0, 1)]; }
const char* toString(LodTest t) { return kLodTestNames[std::clamp(int(t), 0, 1)]; }
const char* toString(RefineMode m) { return kRefineNames[std::clamp(int(m), 0, 3)]; }
const char* toString(EarthModel m) { return kEarthNames[std::clamp(int(m), 0, 2)]; }

bool needsColorLayer(ViewMode m) { return m == ViewMode::Textured || m == ViewMode::Split || m == ViewMode::LTex; }

}  // namespace tc::render
