#include "app/viewer/Script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <ostream>
#include <sstream>

#include "app/render/ImageFiles.h"
#include "app/render/RenderOptions.h"
#include "app/viewer/ViewerModel.h"
#include "geo/Error.h"
#include "geo/InputFile.h"
#include "geo/Goto.h"
#include "geo/Number.h"

namespace tc::viewer {

namespace {

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// One numeric argument: strict (geo::parseNumber: the whole word a finite number) and in its
/// range, else "CMD: ARG 'WORD' is not a number in LO..HI UNIT".
struct NumberArg {
  const char* name;
  geo::NumberRange range;

  double parse(const std::string& cmd, const std::string& word) const {
    return geo::parseNumber(cmd + ": " + name, word, range);
  }
};

/// The numbers a command takes: exactly `args.size()` words, or between `required` and that.
std::vector<double> numbers(const std::string& cmd, const std::string& rest, const std::vector<NumberArg>& args,
                            size_t required) {
  const std::vector<std::string> w = words(rest);
  if (w.size() < required || w.size() > args.size()) {
    std::string usage;
    for (size_t i = 0; i < args.size(); ++i)
      usage += (i ? " " : "") + std::string(i < required ? "" : "[") + args[i].name + (i < required ? "" : "]");
    throw Error(cmd + ": expected " + usage);
  }
  std::vector<double> v;
  for (size_t i = 0; i < w.size(); ++i) v.push_back(args[i].parse(cmd, w[i]));
  return v;
}

const NumberArg kRange{"RANGE", geo::kGotoRange};

/// "POSITION [@ RANGE]" -> the position's text and the range in metres.
std::pair<std::string, double> positionAndRange(const std::string& cmd, const std::string& rest) {
  const size_t at = rest.find('@');
  if (at == std::string::npos) return {trim(rest), ViewerModel::kGotoRangeM};
  return {trim(rest.substr(0, at)), kRange.parse(cmd, trim(rest.substr(at + 1)))};
}

bool onOff(const std::string& cmd, const std::string& rest) {
  if (rest.empty() || rest == "on") return true;
  if (rest == "off") return false;
  throw Error(cmd + ": '" + rest + "' is not on or off");
}

std::string pngName(const std::string& cmd, const std::string& rest) {
  if (rest.empty()) throw Error(cmd + ": expected FILE.png");
  if (!render::isDisplayImageName(rest))
    throw Error(cmd + ": '" + rest + "' is not an image name (" + render::kDisplayImageNames + ")");
  return rest;
}

struct Context {
  ViewerModel& m;
  ScriptRequests& req;
  std::ostream& out;
};
using Handler = std::function<void(Context&, const std::string& cmd, const std::string& rest)>;

void setCommand(Context& c, const std::string& cmd, const std::string& rest) {
  const size_t sp = rest.find_first_of(" \t");
  const std::string name = rest.substr(0, sp), value = sp == std::string::npos ? "" : trim(rest.substr(sp));
  if (name.empty()) throw Error(cmd + ": expected OPTION VALUE (e.g. set lod-bias 1.5)");
  c.m.setOption(name, value);
}

void getCommand(Context& c, const std::string& cmd, const std::string& rest) {
  if (rest.empty() || rest.find_first_of(" \t") != std::string::npos) throw Error(cmd + ": expected OPTION");
  const std::string value = c.m.option(rest);
  c.out << render::findOption(rest)->name << "=" << value << "\n";
}

void navigationCommand(Context& c, const std::string& cmd, const std::string& rest) {
  if (cmd == "fly") {  // the keys' motion, 60 steps a second
    const auto v =
        numbers(cmd, rest,
                {{"FORWARD", {-10, 10}}, {"RIGHT", {-10, 10}}, {"UP", {-10, 10}}, {"SECONDS", {0, 600, "s"}}}, 4);
    long frames = 0;  // as many as a 60-Hz clock counts to SECONDS
    for (double t = 0; t < v[3]; t += 1.0 / 60.0) ++frames;
    c.m.flySteps(frames, 1.0 / 60.0, v[0], v[1], v[2], 1.0);
  } else if (cmd == "zoom") {  // the wheel at a pixel (default the centre)
    const render::RenderOptions& o = c.m.options();
    const auto v = numbers(
        cmd, rest, {{"FACTOR", {1e-6, 100}}, {"PX", {0, double(o.width - 1), "px"}}, {"PY", {0, double(o.height - 1), "px"}}},
        1);
    if (v.size() == 2) throw Error(cmd + ": expected FACTOR [PX PY]");
    if (!c.m.zoomTowards(v.size() > 1 ? v[1] : o.width / 2.0, v.size() > 1 ? v[2] : o.height / 2.0, v[0]))
      throw Error(cmd + ": nothing under that pixel");
  } else {  // orbit about the point under the centre (the left drag)
    const auto v = numbers(cmd, rest, {{"DYAW", {-360, 360, "deg"}}, {"DPITCH", {-360, 360, "deg"}}}, 2);
    if (!c.m.pickPivot(c.m.options().width / 2, c.m.options().height / 2))
      throw Error(cmd + ": nothing under the centre");
    c.m.orbit(v[0], v[1]);
  }
}

void placeCommand(Context& c, const std::string& cmd, const std::string& rest) {
  if (cmd == "camera") {
    std::string lifted;
    try {
      lifted = c.m.placeCamera(geo::parseCameraPose(rest));
    } catch (const std::exception& e) {  // a bad pose, or one beyond a UTM store's frame
      throw Error(cmd + ": " + e.what());
    }
    if (!lifted.empty()) c.out << cmd << ": " << lifted << "\n";
    return;
  }
  const auto [where, range] = positionAndRange(cmd, rest);
  c.m.gotoText(where, range, cmd == "flyto");
}

void fileCommand(Context& c, const std::string& cmd, const std::string& rest) {
  if (cmd == "screenshot") {
    const std::string png = pngName(cmd, rest);
    c.m.screenshot(png);
    c.out << "screenshot " << png << " (+ .json: terracast render " << c.m.store().path() << " --from-json " << png
          << ".json -o ...)\n";
  } else if (cmd == "windowshot") {
    c.req.windowshot = pngName(cmd, rest);
    c.req.frames = 1;
  } else if (cmd == "record") {
    if (!c.m.toggleRecording(rest.empty() ? "terracast-flight.csv" : rest))
      c.out << "flight recorded to " << c.m.recordPath() << " (terracast render STORE --flight " << c.m.recordPath()
            << " ... or view --play)\n";
  } else {  // play
    if (rest.empty()) throw Error(cmd + ": expected FILE.csv");
    c.m.play(rest);
  }
}

/// measure [POSITION | pick [PX PY] | undo | clear]: the measuring tool's path, then its summary.
void measureCommand(Context& c, const std::string& cmd, const std::string& rest) {
  const std::vector<std::string> w = words(rest);
  if (w.empty()) {
  } else if (w[0] == "clear" || w[0] == "undo") {
    if (w.size() > 1) throw Error(cmd + " " + w[0] + ": takes no arguments");
    w[0] == "clear" ? c.m.measureClear() : c.m.measureUndo();
  } else if (w[0] == "pick") {
    const render::RenderOptions& o = c.m.options();
    const std::string px = rest.substr(rest.find("pick") + 4);
    const auto v = numbers(cmd + " pick", px,
                           {{"PX", {0, double(o.width - 1), "px"}}, {"PY", {0, double(o.height - 1), "px"}}}, 0);
    if (v.size() == 1) throw Error(cmd + " pick: expected [PX PY]");
    if (!c.m.measurePick(v.empty() ? o.width / 2.0 : v[0], v.empty() ? o.height / 2.0 : v[1]))
      throw Error(cmd + " pick: no ground under that pixel");
  } else {
    geo::LatLon ll;
    try {
      ll = geo::parseGoto(rest);  // decimal, DMS, UTM or MGRS, as goto
    } catch (const Error& e) {
      const std::string why = e.what(), prefix = "--goto: ";
      throw Error(cmd + ": " + (why.rfind(prefix, 0) == 0 ? why.substr(prefix.size()) : why));
    }
    c.m.measureAdd(ll);
  }
  c.out << c.m.measureSummary() << "\n";
}

const std::vector<std::pair<std::string, Handler>>& handlers() {
  static const std::vector<std::pair<std::string, Handler>> h = {
      {"goto", placeCommand},
      {"flyto", placeCommand},
      {"camera", placeCommand},
      {"home",
       [](Context& c, const std::string& cmd, const std::string& r) {
         if (!r.empty()) throw Error(cmd + ": takes no arguments (the overview, as the viewer starts)");
         c.m.home(false);
       }},
      {"fly", navigationCommand},
      {"zoom", navigationCommand},
      {"orbit", navigationCommand},
      {"set", setCommand},
      {"get", getCommand},
      {"mode", [](Context& c, const std::string&, const std::string& r) { c.m.setOption("mode", r); }},
      {"refine", [](Context& c, const std::string&, const std::string& r) { c.m.setOption("refine", r); }},
      {"lod", [](Context& c, const std::string&, const std::string& r) { c.m.setOption("lod", r); }},
      {"frames",
       [](Context& c, const std::string& cmd, const std::string& r) {
         c.req.frames = int(numbers(cmd, r, {{"N", {1, 1e6, "", true}}}, 1)[0]);
       }},
      {"wait",
       [](Context& c, const std::string& cmd, const std::string& r) {
         const std::vector<double> v = numbers(cmd, r, {{"MAXFRAMES", {1, 1e6, "", true}}}, 0);
         c.req.waitFrames = v.empty() ? kWaitFramesDefault : int(v[0]);
       }},
      {"measure", measureCommand},
      {"screenshot", fileCommand},
      {"windowshot", fileCommand},
      {"record", fileCommand},
      {"play", fileCommand},
      {"hud", [](Context& c, const std::string& cmd, const std::string& r) { c.req.hud = onOff(cmd, r); }},
      {"help", [](Context& c, const std::string& cmd, const std::string& r) { c.req.help = onOff(cmd, r); }},
      {"quit", [](Context& c, const std::string&, const std::string&) { c.req.quit = true; }},
  };
  return h;
}

}  // namespace

const std::vector<std::string>& commandNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, h] : handlers()) n.push_back(name);
    return n;
  }();
  return names;
}

void runCommand(ViewerModel& model, const std::string& line, ScriptRequests& requests, std::ostream& out) {
  std::istringstream in(line);
  std::string cmd;
  in >> cmd;
  std::string rest;
  std::getline(in >> std::ws, rest);
  rest = trim(rest);
  if (cmd.empty() || cmd[0] == '#') return;
  Context c{model, requests, out};
  for (const auto& [name, handler] : handlers())
    if (name == cmd) return handler(c, cmd, rest);
  std::string all;
  for (const std::string& n : commandNames()) all += (all.empty() ? "" : ", ") + n;
  const std::string near = render::nearestName(cmd, commandNames());
  throw Error("unknown command '" + cmd + "'" + (near.empty() ? "" : "; did you mean " + near + "?") + " (" + all +
              ")");
}

Script Script::load(const std::string& path) {
  std::istringstream f(readInputFile(path, "script", uint64_t(16) << 20));
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  return Script(path, std::move(lines));
}

void Script::run(ViewerModel& model, ScriptRequests& requests, std::ostream& out, std::ostream& err) {
  while (requests.frames == 0 && requests.waitFrames == 0 && !requests.quit && next_ < lines_.size()) {
    try {
      runCommand(model, lines_[next_], requests, out);
    } catch (const std::exception& e) {
      err << "terracast view: " << name_ << ": line " << next_ + 1 << ": " << e.what() << std::endl;
      failed_ = true;
    }
    ++next_;
  }
}

void Script::lastLineFailed(const std::string& message, std::ostream& err) {
  err << "terracast view: " << name_ << ": line " << next_ << ": " << message << std::endl;
  failed_ = true;
}

}  // namespace tc::viewer
