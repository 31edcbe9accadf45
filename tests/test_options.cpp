// The options model walked row by row through the real binary: every option round-trips
// command line -> sidecar JSON -> `render --from-json` (run from another directory) -> the same
// PNG, byte for byte; every option given bad values on the command line and in the JSON gives
// one error line naming it, exit 1, and no image. Adding an option without a row here fails.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "app/cli/CommandLine.h"
#include "app/render/RenderOptions.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using tc::render::OptionSpec;
using tc::render::OptionType;

namespace {

struct CmdResult {
  int rc = -1;
  std::string err;
};

/// The command line in-process (the binary's main is runCommandLine), stderr captured: a process
/// per case would cost ~0.7 s of dynamic linking each.
CmdResult cli(std::vector<std::string> args, const std::string& cwd) {
  args.insert(args.begin(), "terracast");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  const fs::path before = fs::current_path();
  fs::current_path(cwd);
  const std::string errFile = cwd + "/stderr.txt";
  std::fflush(stderr);
  const int saved = ::dup(2), fd = ::open(errFile.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  ::dup2(fd, 2);
  CmdResult r;
  r.rc = tc::cli::runCommandLine(int(argv.size()), argv.data());
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(fd);
  ::close(saved);
  fs::current_path(before);
  std::ifstream f(errFile);
  r.err.assign(std::istreambuf_iterator<char>(f), {});
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

/// A valid value other than the default for every option, on the Olinda store (colour layer
/// "landsat"). An option missing here fails the walk.
std::map<std::string, std::string> goodValues(const std::string& ocioConfig) {
  return {{"fov", "35"},
          {"size", "100x60"},
          {"max-error", "2.5"},
          {"traversal", "march"},
          {"lod-test", "depth"},
          {"lod", "pixel"},
          {"lod-bias", "1.5"},
          {"height-scale", "3"},
          {"step-cap", "40"},
          {"refine", "bicubic"},
          {"refine-steps", "8"},
          {"earth", "globe"},  // on the SRTM3 store: the globe takes a geographic one
          {"active", "2"},
          {"mode", "textured"},
          {"colormap", TC_SOURCE_DIR "/data/cpt/gmt/globe.cpt"},
          {"colormap-range", "-50/120"},
          {"sun", "200,25"},
          {"ambient", "0.55"},
          {"shade", "off"},
          {"layers", "landsat"},
          {"furniture", "legend,north"},
          {"placemark", "57.7,11.97,Gothenburg;57.6,11.8,Kattegat"},
          {"placemarks", TC_SOURCE_DIR "/assets/places/placemarks.geojson"},
          {"coords", "mgrs"},
          {"ocio-config", ocioConfig},
          {"display", "sRGB"},
          {"view", "Standard"},
          {"ocio-input", "lin_srgb"},
          {"stream", "on"},
          {"active-area", "3"},
          {"clip-area", "4"},
          {"ram-budget", "512"},
          {"vram-budget", "256"},
          {"upload-budget", "4"},
          {"workers", "3"},
          {"upload-threads", "2"}};
}

/// Bad values by the option's type (the command line's text), plus the options whose meaning
/// only the store or a file can refuse.
std::vector<std::string> badValues(const OptionSpec& s) {
  switch (s.type) {
    case OptionType::Real:
      return {"nan", "inf", "-inf", "-1e300", "1e300", "", "abc", "1,5"};
    case OptionType::Int:
      return {"nan", "inf", "-1", "1e12", "", "1.5", "two"};
    case OptionType::Choice:
      return {"", "nope", "1"};
    case OptionType::OnOff:
      return {"", "maybe", "1"};
    case OptionType::Size:
      return {"", "0x10", "16385x10", "nanx10", "640", "-5x-5", "axb"};
    case OptionType::Sun:
      return {"", "nan,10", "10,91", "10", "inf,0", "1,2,3"};
    case OptionType::Range:
      return {"", "5/1", "nan/1", "1", "a/b"};
    case OptionType::Flag:
      return {};
    case OptionType::Text:
      break;
  }
  static const std::map<std::string, std::vector<std::string>> text = {{"colormap", {"", "no-such-table"}},
                                                                       {"layers", {"nope", "nope,nope", "a:2", "a:x", ":0.5", "a,b,c,d,e"}},
                                                                       {"furniture", {"compass", "legend,compass"}},
                                                                       {"placemark", {"57.7", "91,0,x", "1,x,y"}},
                                                                       {"placemarks", {"/no/such.geojson"}},
                                                                       {"ocio-config", {"/no/such.ocio"}},
                                                                       {"display", {"nope"}},
                                                                       {"view", {"nope"}},
                                                                       {"ocio-input", {"nope"}}};
  return text.at(s.name);
}

/// Bad JSON values: wrong types, out of range, null.
std::vector<nlohmann::json> badJson(const OptionSpec& s) {
  using J = nlohmann::json;
  switch (s.type) {
    case OptionType::Real:
      return {J(nullptr), J("1"), J(true), J(1e300), J(-1e300), J::array({1})};
    case OptionType::Int:
      return {J(nullptr), J("1"), J(true), J(1.5), J(1e12), J(-1)};
    case OptionType::OnOff:
    case OptionType::Flag:
      return {J(nullptr), J("maybe"), J(1)};
    default:
      break;
  }
  std::vector<J> v = {J(nullptr), J(5), J::object()};
  for (const std::string& t : badValues(s)) v.emplace_back(t);
  return v;
}

class Options : public ::testing::Test {
 protected:
  void SetUp() override {
    store = tc::test::storeDir() + "/olinda.tcs";
    ASSERT_TRUE(fs::exists(store + "/color/landsat.tcs")) << "run the stores fixture";
    // A minimal OCIO config: one linear space, an sRGB display with a Standard view (2.2 gamma).
    std::ofstream(tmp / "test.ocio") << "ocio_profile_version: 2\nroles:\n  default: linear\n  scene_linear: linear\n"
                                        "displays:\n  sRGB:\n    - !<View> {name: Standard, colorspace: srgb}\n"
                                        "colorspaces:\n  - !<ColorSpace>\n    name: linear\n  - !<ColorSpace>\n"
                                        "    name: srgb\n    from_scene_reference: !<ExponentTransform> "
                                        "{value: 2.2, direction: inverse}\n";
    fs::create_directories(tmp / "elsewhere");
  }
  std::vector<std::string> base(std::vector<std::string> more) const {
    std::vector<std::string> v = {"render", store, "--camera", "-8.01,-34.87,900,20,-35", "--size", "96x64", "--quiet"};
    v.insert(v.end(), more.begin(), more.end());
    return v;
  }
  tc::test::TempDir tmp;
  std::string store;
};

TEST_F(Options, EveryOptionRoundTripsThroughTheSidecarByteForByte) {
  const auto good = goodValues(tmp / "test.ocio");
  int walked = 0;
  for (const OptionSpec& s : tc::render::optionTable()) {
    if (!(s.scope & tc::render::kCli)) continue;
    ASSERT_TRUE(good.count(s.name)) << "no good value for --" << s.name << " in tests/test_options.cpp";
    const std::string v = good.at(s.name);
    const std::string png = tmp / (std::string(s.name) + ".png");
    std::vector<std::string> args = {"--sidecar", "-o", png, std::string("--") + s.name};
    if (s.type != OptionType::Flag) args.push_back(v);
    if (std::string(s.name) == "clip-area")
      args.insert(args.end(), {"--active-area", "3"});  // it holds the active area
    std::vector<std::string> cmd = base(args);
    std::string used = store;
    if (std::string(s.name) == "earth") {  // Olinda is UTM: the globe is SRTM3's (geographic)
      used = tc::test::storeDir() + "/srtm3.tcs";
      cmd[1] = used;
      cmd[3] = "57.6,11.6,3000,20,-35";
    }
    CmdResult r = cli(cmd, tmp.path());
    ASSERT_EQ(r.rc, 0) << s.name << ": " << r.err;
    // The sidecar holds the value as given (canonical form), under the option's JSON key.
    const nlohmann::json j = nlohmann::json::parse(slurp(png + ".json"));
    ASSERT_TRUE(j["options"].contains(s.jsonKey())) << s.name;
    tc::render::RenderOptions ro;
    tc::render::setOption(ro, s.name, v);
    EXPECT_EQ(tc::render::optionValue(ro, s.name), v) << s.name << ": canonical text differs from the value given";
    EXPECT_EQ(j["store"].get<std::string>(), fs::canonical(used).string());
    // From another directory: the same bytes.
    const std::string again = tmp / "elsewhere/again.png";
    r = cli({"render", "--from-json", png + ".json", "--quiet", "-o", again}, tmp / "elsewhere");
    ASSERT_EQ(r.rc, 0) << s.name << ": " << r.err;
    EXPECT_EQ(slurp(png), slurp(again)) << s.name << ": --from-json did not reproduce the image byte for byte";
    ++walked;
  }
  EXPECT_GE(walked, 25);
}

TEST_F(Options, EveryOptionNamesItsBadValueOnTheCommandLine) {
  int cases = 0;
  for (const OptionSpec& s : tc::render::optionTable()) {
    if (!(s.scope & tc::render::kCli)) continue;
    for (const std::string& v : badValues(s)) {
      const std::string png = tmp / "bad.png";
      const CmdResult r = cli(base({std::string("--") + s.name, v, "-o", png}), tmp.path());
      EXPECT_EQ(r.rc, 1) << "--" << s.name << "=" << v << ": " << r.err;
      EXPECT_EQ(lines(r.err), 1) << "--" << s.name << "=" << v << ": " << r.err;
      const bool named = r.err.find(std::string("--") + s.name) != std::string::npos;
      const bool valueNamed = !v.empty() && r.err.find(v) != std::string::npos;
      EXPECT_TRUE(named || valueNamed) << "--" << s.name << "=" << v << ": " << r.err;
      EXPECT_FALSE(fs::exists(png)) << "--" << s.name << "=" << v << " rendered anyway";
      ++cases;
    }
  }
  EXPECT_GE(cases, 120);
}

TEST_F(Options, EveryOptionNamesItsBadValueInTheSidecar) {
  const std::string png = tmp / "good.png";
  ASSERT_EQ(cli(base({"--sidecar", "-o", png}), tmp.path()).rc, 0);
  const nlohmann::json good = nlohmann::json::parse(slurp(png + ".json"));
  int cases = 0;
  for (const OptionSpec& s : tc::render::optionTable()) {
    if (!(s.scope & tc::render::kJson)) continue;
    for (const nlohmann::json& v : badJson(s)) {
      nlohmann::json j = good;
      j["options"][s.jsonKey()] = v;
      const std::string side = tmp / "bad.json", out = tmp / "elsewhere/bad.png";
      std::ofstream(side) << j.dump(2);
      const CmdResult r = cli({"render", "--from-json", side, "-o", out}, tmp / "elsewhere");
      EXPECT_EQ(r.rc, 1) << s.name << " = " << v.dump() << ": " << r.err;
      EXPECT_EQ(lines(r.err), 1) << s.name << " = " << v.dump() << ": " << r.err;
      const bool named =
          r.err.find(std::string("--") + s.name) != std::string::npos ||
          (v.is_string() && !v.get<std::string>().empty() && r.err.find(v.get<std::string>()) != std::string::npos);
      EXPECT_TRUE(named) << s.name << " = " << v.dump() << ": " << r.err;
      EXPECT_FALSE(fs::exists(out)) << s.name << " = " << v.dump() << " rendered anyway";
      ++cases;
    }
  }
  EXPECT_GE(cases, 120);
  // Not JSON (a NaN token), an unknown key (with the nearest), a camera out of range.
  std::ofstream(tmp / "nan.json") << "{\"format\": \"terracast-screenshot-1\", \"lod_bias\": NaN}";
  CmdResult r = cli({"render", "--from-json", "nan.json", "-o", "x.png"}, tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("nan.json: not JSON"), std::string::npos) << r.err;
  nlohmann::json typo = good;
  typo["options"]["lod_bais"] = 1;
  std::ofstream(tmp / "typo.json") << typo.dump();
  r = cli({"render", "--from-json", "typo.json", "-o", "x.png"}, tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown option \"lod_bais\"; did you mean \"lod_bias\"?"), std::string::npos) << r.err;
  nlohmann::json cam = good;
  cam["camera"]["lat"] = 95;
  std::ofstream(tmp / "cam.json") << cam.dump();
  r = cli({"render", "--from-json", "cam.json", "-o", "x.png"}, tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("cam.json: camera \"lat\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "x.png"));
}

TEST_F(Options, HelpListsEveryCommandAndEveryOptionWithItsDefault) {
  const std::string out = tmp / "help.txt";
  ASSERT_EQ(std::system(("'" TC_TERRACAST "' --help > '" + out + "'").c_str()), 0);
  const std::string top = slurp(out);
  for (const char* c : {"build", "info", "render", "view", "bench"}) EXPECT_NE(top.find(c), std::string::npos) << c;
  ASSERT_EQ(std::system(("'" TC_TERRACAST "' --version > '" + out + "'").c_str()), 0);
  EXPECT_EQ(slurp(out).rfind("terracast 0.", 0), 0u) << slurp(out);
  const tc::render::RenderOptions defaults;
  for (const char* cmd : {"render", "view", "bench"}) {
    ASSERT_EQ(std::system(("'" TC_TERRACAST "' " + std::string(cmd) + " --help > '" + out + "'").c_str()), 0) << cmd;
    const std::string h = slurp(out);
    for (const OptionSpec& s : tc::render::optionTable()) {
      if (!(s.scope & tc::render::kCli)) continue;
      EXPECT_NE(h.find(std::string("--") + s.name), std::string::npos) << cmd << " --help lacks --" << s.name;
      if (s.type == OptionType::Flag) continue;
      const std::string d = s.get(defaults);
      EXPECT_NE(h.find("default: " + (d.empty() ? std::string("\"\"") : d)), std::string::npos)
          << cmd << " --help lacks the default of --" << s.name;
      if (*s.unit) {
        EXPECT_NE(h.find(std::string("(") + s.unit), std::string::npos) << cmd << " " << s.name;
      }
    }
  }
  for (const char* cmd : {"build", "info"})
    EXPECT_EQ(std::system(("'" TC_TERRACAST "' " + std::string(cmd) + " --help > /dev/null").c_str()), 0) << cmd;
  // bench's subcommands: each its own help with its options, units and defaults.
  ASSERT_EQ(std::system(("'" TC_TERRACAST "' bench --help > '" + out + "'").c_str()), 0);
  for (const char* sub : {"views", "shading", "refine"}) EXPECT_NE(slurp(out).find(sub), std::string::npos) << sub;
  const std::pair<const char*, std::vector<const char*>> subs[] = {
      {"views", {"--size WxH", "(px; default: 1920x1080)", "(dispatches; default: 200)", "--views FILE"}},
      {"shading", {"--sizes WxH,...", "default: 1024x768,1280x1024,1920x1080", "(dispatches; default: 100)"}},
      {"refine", {"--quality-size WxH", "(px; default: 160x120)", "(rounds; default: 5)", "--csv FILE"}}};
  for (const auto& [sub, wants] : subs) {
    ASSERT_EQ(std::system(("'" TC_TERRACAST "' bench " + std::string(sub) + " --help > '" + out + "'").c_str()), 0)
        << sub;
    const std::string h = slurp(out);
    EXPECT_NE(h.find(std::string("terracast bench ") + sub), std::string::npos) << h;
    for (const char* w : wants) EXPECT_NE(h.find(w), std::string::npos) << sub << " --help lacks " << w << ":\n" << h;
  }
  // An unknown option suggests the nearest; an unknown command too.
  CmdResult r = cli(base({"--lod-bais", "1", "-o", "x.png"}), tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown option --lod-bais; did you mean --lod-bias?"), std::string::npos) << r.err;
  r = cli({"rendr"}, tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("did you mean render?"), std::string::npos) << r.err;
}

}  // namespace

// The line render and the HUD print says what the frame was cast with: the knob, and every
// expert switch that overrides it.
TEST(AccuracyText, NamesTheKnobAndEveryOverride) {
  namespace render = tc::render;
  render::RenderOptions o;
  EXPECT_EQ(render::accuracyText(o), "lod auto, refine auto, max-error 1 px");
  o.lodTest = render::LodTest::Depth;
  EXPECT_EQ(render::accuracyText(o), "lod auto (test depth), refine auto, max-error 1 px");
  o.lod = render::LodMode::Paper;
  o.lodBias = -1;
  o.refine = render::RefineMode::Bicubic;
  o.refineSteps = 8;
  EXPECT_EQ(render::accuracyText(o), "lod paper bias -1 (test depth), refine bicubic 8 steps");
  o.lod = render::LodMode::Exact;
  EXPECT_EQ(render::accuracyText(o), "lod exact bias -1, refine bicubic 8 steps");
}
