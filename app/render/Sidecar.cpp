#include "app/render/Sidecar.h"


#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/InputFile.h"

namespace tc::render {

namespace {

using OptionType = tc::render::OptionType;
constexpr const char* kFormat = "terracast-screenshot-1";
constexpr uint64_t kMaxBytes = 1 << 20;

/// The JSON value as the option's text (what the command line would carry), or "" with ok=false
/// for a value of the wrong JSON type.
std::string asText(const OptionSpec& s, const nlohmann::json& v, bool& ok) {
  ok = true;
  switch (s.type) {
    case OptionType::Real:
    case OptionType::Int:
      if (v.is_number_integer()) return std::to_string(v.get<long long>());
      if (v.is_number()) {
        char b[40];
        std::snprintf(b, sizeof b, "%.17g", v.get<double>());
        return b;
      }
      break;
    case OptionType::OnOff:
    case OptionType::Flag:
      if (v.is_boolean()) return v.get<bool>() ? "on" : "off";
      if (v.is_string()) return v.get<std::string>();
      break;
    default:
      if (v.is_string()) return v.get<std::string>();
      break;
  }
  ok = false;
  return v.dump();
}

}  // namespace

nlohmann::json optionsToJson(const RenderOptions& o) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionSpec& s : optionTable()) {
    if (!(s.scope & kJson)) continue;
    const std::string v = s.get(o);
    switch (s.type) {
      case OptionType::Real:
        j[s.jsonKey()] = std::strtod(v.c_str(), nullptr);
        break;
      case OptionType::Int:
        j[s.jsonKey()] = std::strtoll(v.c_str(), nullptr, 10);
        break;
      case OptionType::OnOff:
      case OptionType::Flag:
        j[s.jsonKey()] = v == "on";
        break;
      default:
        j[s.jsonKey()] = v;
    }
  }
  return j;
}

void optionsFromJson(RenderOptions& o, const nlohmann::json& obj, const std::string& context) {
  if (!obj.is_object()) throw Error(context + "\"options\" is not an object");
  for (const auto& [key, value] : obj.items()) {
    const OptionSpec* s = findOption(key);
    if (!s || !(s->scope & kJson) || key != s->jsonKey()) {
      std::vector<std::string> keys;
      for (const OptionSpec& t : optionTable())
        if (t.scope & kJson) keys.push_back(t.jsonKey());
      const std::string near = nearestName(key, keys);
      throw Error(context + "unknown option \"" + key + "\"" +
                  (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }
    bool ok = true;
    const std::string text = asText(*s, value, ok);
    try {
      if (!ok) throw Error(std::string("--") + s->name + ": '" + text + "' is not " + s->validRange());
      s->apply(o, text);
    } catch (const Error& e) {
      throw Error(context + e.what());
    }
  }
  try {
    validate(o);
  } catch (const Error& e) {
    throw Error(context + e.what());
  }
}

void writeSidecar(const std::string& path, const std::string& store, const geo::CameraPose& p, const RenderOptions& o) {
  writeSidecar(path, std::vector<std::string>{store}, p, o);
}

void writeSidecar(const std::string& path, const std::vector<std::string>& stores, const geo::CameraPose& p,
                  const RenderOptions& o) {
  std::error_code ec;
  auto absPath = [&](const std::string& store) {
    const std::string abs = std::filesystem::absolute(store, ec).lexically_normal().string();
    return ec ? store : abs;
  };
  nlohmann::json j;
  j["format"] = kFormat;
  j["store"] = absPath(stores.at(0));
  if (stores.size() > 1) {
    nlohmann::json more = nlohmann::json::array();
    for (size_t i = 1; i < stores.size(); ++i) more.push_back(absPath(stores[i]));
    j["more_stores"] = more;
  }
  j["camera"] = {{"lat", p.latDeg},         {"lon", p.lonDeg},     {"alt", p.altM},
                 {"heading", p.headingDeg}, {"pitch", p.pitchDeg}, {"roll", p.rollDeg}};
  // Paths an option names are made absolute too, so the sidecar works from any directory.
  RenderOptions opts = o;
  auto absolute = [&](std::string& file) {
    if (!file.empty() && std::filesystem::is_regular_file(file, ec))
      file = std::filesystem::absolute(file, ec).lexically_normal().string();
  };
  absolute(opts.colormap);
  absolute(opts.display.config);
  j["options"] = optionsToJson(opts);
  geo::writeFileAtomically(path, j.dump(2) + "\n");
}

Sidecar readSidecar(const std::string& path) {
  const std::string text = readInputFile(path, "screenshot sidecar", kMaxBytes);
  std::istringstream in(text);
  return parseSidecar(in, path);
}

Sidecar parseSidecar(std::istream& f, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (const size_t k = what.find("] "); k != std::string::npos) what = what.substr(k + 2);
    throw fileError(path, "not JSON: " + what);
  }
  const std::string ctx = path + ": ";
  if (!j.is_object()) throw fileError(path, "not a screenshot sidecar (a JSON object)");
  if (!j.contains("format") || j["format"] != kFormat)
    throw fileError(path, std::string("not a screenshot sidecar (\"format\" is not \"") + kFormat + "\")");
  if (!j.contains("store") || !j["store"].is_string() || j["store"].get<std::string>().empty())
    throw fileError(path, "no \"store\" path");
  Sidecar s;
  s.store = j["store"].get<std::string>();
  if (j.contains("more_stores")) {
    const nlohmann::json& m = j["more_stores"];
    if (!m.is_array() || m.size() > 64) throw fileError(path, "\"more_stores\" is not an array of at most 64 paths");
    for (const nlohmann::json& e : m) {
      if (!e.is_string() || e.get<std::string>().empty()) throw fileError(path, "\"more_stores\" holds a non-path");
      s.more.push_back(e.get<std::string>());
    }
  }
  if (!j.contains("camera") || !j["camera"].is_object()) throw fileError(path, "no \"camera\" object");
  const nlohmann::json& c = j["camera"];
  auto field = [&](const char* k, double lo, double hi) {
    if (!c.contains(k) || !c[k].is_number()) throw fileError(path, std::string("camera \"") + k + "\" is not a number");
    const double v = c[k].get<double>();
    if (!(std::isfinite(v) && v >= lo && v <= hi))
      throw fileError(path, std::string("camera \"") + k + "\": " + c[k].dump() + " is not in " + std::to_string(lo) +
                                ".." + std::to_string(hi));
    return v;
  };
  s.pose = {field("lat", -90, 90),       field("lon", -1e3, 1e3), field("alt", -1e5, 1e9),
            field("heading", -1e4, 1e4), field("pitch", -90, 90), field("roll", -1e4, 1e4)};
  for (const auto& [k, v] : c.items())
    if (k != "lat" && k != "lon" && k != "alt" && k != "heading" && k != "pitch" && k != "roll")
      throw fileError(path, "unknown camera field \"" + k + "\"");
  // A sidecar from before --earth existed was rendered flat: it still is (auto would put a
  // geographic store on the globe).
  if (!j.contains("options") || !j["options"].is_object() || !j["options"].contains("earth"))
    s.options.earth = EarthModel::Flat;
  if (j.contains("options")) optionsFromJson(s.options, j["options"], ctx);
  for (const auto& [k, v] : j.items())
    if (k != "format" && k != "store" && k != "more_stores" && k != "camera" && k != "options")
      throw fileError(path, "unknown field \"" + k + "\"");
  return s;
}

}  // namespace tc::render
