// The viewer's script language (viewer::runCommand) on a viewer model over a small store, with no
// GL context (the model has no caster: what renders or probes answers "nothing under that
// pixel"). Each line of the input is one command; record, play and screenshot are skipped (they
// write or read files the input would name). After every line the camera must be finite.
#include <cmath>
#include <cstring>
#include <sstream>

#include "app/render/RenderOptions.h"
#include "app/viewer/Script.h"
#include "app/viewer/ViewerModel.h"
#include "clipmap/Store.h"
#include "tests/fuzz/FuzzStore.h"
#include "tests/fuzz/FuzzTarget.h"

namespace {

const tc::clipmap::Store& store() {
  static const tc::clipmap::Store s = [] {
    std::string level(8 * 8 * 4, '\0');
    for (size_t i = 0; i < 64; ++i) {
      const float h = float(i) * 10.0f;
      std::memcpy(level.data() + 4 * i, &h, 4);
    }
    return tc::clipmap::Store::open(tc::fuzz::writeStore(8, 8, 8, 8, {level}, true));
  }();
  return s;
}

bool finite(const tc::geo::CameraPose& p) {
  return std::isfinite(p.latDeg) && std::isfinite(p.lonDeg) && std::isfinite(p.altM) && std::isfinite(p.headingDeg) &&
         std::isfinite(p.pitchDeg) && std::isfinite(p.rollDeg);
}

}  // namespace

TC_FUZZ_TARGET(script) {
  static const tc::render::RenderOptions base = [] {
    tc::render::RenderOptions o;
    o.width = 64;
    o.height = 48;
    return o;
  }();
  tc::viewer::ViewerModel model(store(), base);
  model.overview();
  std::istringstream in(tc::fuzz::text(data, size));
  std::ostringstream out;
  int lines = 0;
  for (std::string line; std::getline(in, line) && lines < 64; ++lines) {
    std::istringstream w(line);
    std::string cmd;
    w >> cmd;
    if (cmd == "record" || cmd == "play" || cmd == "screenshot") continue;
    tc::viewer::ScriptRequests req;
    tc::fuzz::guarded([&] { tc::viewer::runCommand(model, line, req, out); });
    model.advance(1.0);
    tc::fuzz::check(finite(model.pose()), "the camera is not finite after a script line");
    if (out.tellp() > 1 << 16) out.str("");
  }
  for (int i = 0; i < 10 && model.animating(); ++i) model.advance(1.0);
  tc::fuzz::check(finite(model.pose()), "the camera is not finite after the script");
  return 0;
}
