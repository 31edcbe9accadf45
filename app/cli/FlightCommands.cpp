// `terracast render STORE... --flight F -o frames/frame_%05d.png|flight.mp4`: a flight's frames as
// images or one video through ffmpeg (one store live, as a viewer streams it; several stores on
// one globe, each frame settled).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
#include "app/render/CpuCaster.h"
#include "app/render/EglContext.h"
#include "app/render/FrameFurniture.h"
#include "app/render/ImageFiles.h"
#include "app/render/RayCaster.h"
#include "app/render/StoreStack.h"
#include "app/render/VideoFile.h"
#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/Flight.h"

namespace tc::cli {

namespace {

/// Where a flight's frames go: -o DIR (DIR/frame_00000.png, ...) or -o PATTERN.png with exactly
/// one %d or %0Nd, the frame number (zero-padded to N digits). The pattern is parsed here and
/// never handed to printf: %s or %n there read or write memory, %% made every frame one file.
struct FramePattern {
  std::string prefix, suffix;
  size_t digits = 0;
  std::string path(int i) const {
    std::string n = std::to_string(i);
    if (n.size() < digits) n.insert(0, digits - n.size(), '0');
    return prefix + n + suffix;
  }
};

FramePattern parseFramePattern(const std::string& o) {
  const size_t p = o.find('%');
  if (p == std::string::npos) return {o + "/frame_", ".png", 5};
  const auto bad = [&](const std::string& why) {
    return Error("-o: '" + o + "' " + why + "; give a directory or an image name with one %d or %0Nd (frames/f_%05d.png)");
  };
  size_t q = p + 1, digits = 0;
  if (q < o.size() && o[q] == '0') {
    size_t k = q + 1;
    while (k < o.size() && std::isdigit(static_cast<unsigned char>(o[k]))) ++k;
    if (k == q + 1 || k - q - 1 > 2) throw bad("has a '%0' without a width of 1 to 99 digits");
    digits = size_t(std::stoi(o.substr(q + 1, k - q - 1)));
    q = k;
  }
  if (q >= o.size() || o[q] != 'd') throw bad("has a '%' that is not %d or %0Nd");
  FramePattern f{o.substr(0, p), o.substr(q + 1), digits};
  if (f.suffix.find('%') != std::string::npos) throw bad("has more than one '%'");
  if (!render::isDisplayImageName(f.suffix)) throw bad(std::string("does not end in ") + render::kDisplayImageNames);
  return f;
}

/// Where the frames go, in order: image files by the pattern, or one video (render::VideoFile)
/// that appears only when the last frame is in. Ctrl-C (or SIGTERM, SIGHUP) stops after the
/// frame being written: the images so far stay, a video is not written.
class FrameSink {
 public:
  FrameSink(const std::string& o, int w, int h, double step) : out_(o) {
    if (render::isOtherVideoName(o))
      throw fileError(o, "is a kind of video terracast does not write: name it " + std::string(render::kVideoNames) +
                             " (or convert the .mp4 with ffmpeg)");
    if (render::isVideoName(o)) {
      if (!(step >= 1e-3))
        throw Error("--step: a video shows a frame every step: at most 1000 frames a second (--step 0.001 or more)");
      video_ = std::make_unique<render::VideoFile>(o, w, h, 1.0 / step);
    } else {
      frames_ = parseFramePattern(o);
      if (o.find('%') == std::string::npos) {
        std::error_code ec;
        std::filesystem::create_directories(o, ec);
        if (ec) throw fileError(o, "cannot create the frames' directory: " + ec.message());
      }
      geo::checkCanWrite(frames_.path(0), "-o");  // before anything is rendered
    }
    cancel_ = catchBuildSignals();
  }
  void add(const render::Frame& f) {
    if (video_)
      video_->add(f);
    else
      render::writeDisplayImage(frames_.path(n_), f);
    ++n_;
    if (cancel_->load()) {
      if (video_) throw fileError(out_, "interrupted after " + std::to_string(n_) + " frames: no video written");
      throw Error("interrupted after " + std::to_string(n_) + " frames (written up to " + frames_.path(n_ - 1) + ")");
    }
  }
  void finish() {
    if (video_) video_->finish();
  }

 private:
  std::string out_;
  FramePattern frames_;
  std::unique_ptr<render::VideoFile> video_;
  const std::atomic<bool>* cancel_ = nullptr;
  int n_ = 0;
};

}  // namespace

int runRenderFlight(const Args& a, bool cpuBackend) {
  if (a.positional.empty() || !a.get("-o"))
    throw Error("usage: terracast render STORE... --flight F.csv -o DIR|PATTERN.png|VIDEO.mp4 [--step S]");
  const geo::Flight flight = geo::Flight::load(*a.get("--flight"));
  const double step = flightStep(a, 1.0 / 30.0);
  const int n = flightFrameCount(flight, step);  // before anything is written
  render::RenderOptions ro = renderOptionsFrom(a);
  ro.streaming = true;
  const int w = ro.width, h = ro.height;
  const double fov = ro.fovDeg;
  const std::string pattern = *a.get("-o");
  render::placemarksOf(ro);  // a bad placemark file before anything is started
  std::vector<clipmap::Store> stores;
  for (const std::string& p : a.positional) stores.push_back(clipmap::Store::open(p));
  FrameSink sink(pattern, w, h, step);  // ffmpeg started, or the frames' directory made
  if (cpuBackend) {
    // Every frame cast by the CPU backend, every level in memory (nothing streams).
    if (stores.size() > 1) throw Error("--backend cpu: one store (several stores are cast by the GL backend)");
    const geo::Georef g = stores[0].georef();
    const render::RenderOptions co = render::cpuBackendOptions(ro);
    render::CpuCaster caster(stores[0], co, a.integer("--threads", 0, 1, 4096, "threads"));
    for (int i = 0; i < n; ++i) {
      const geo::CameraPose pose = flight.at(flight.startTime() + i * step);
      render::Frame f = caster.render(geo::makeCamera(g, pose, fov, w, h));
      render::drawFurniture(f, {&stores[0]}, pose, co);
      sink.add(f);
    }
    sink.finish();
    if (!a.has("--quiet")) std::printf("%d frames written (%s), %s\n", n, pattern.c_str(), caster.describe().c_str());
    return 0;
  }
  render::EglContext ctx;
  if (stores.size() > 1) {
    // Several stores on one globe (render::StoreStack): each frame as a still of the stack from
    // the flight's pose, every store's wanted tiles resident first (a frame is complete, not a
    // live frame that is still streaming).
    std::vector<const clipmap::Store*> ptrs;
    for (const clipmap::Store& st : stores) ptrs.push_back(&st);
    render::StoreStack stack(ptrs, ro);
    for (int i = 0; i < n; ++i) {
      const geo::CameraPose pose = flight.at(flight.startTime() + i * step);
      render::Frame f = stack.render(pose);
      render::drawFurniture(f, ptrs, pose, ro, stack.sceneHeights());
      sink.add(f);
    }
    sink.finish();
    if (!a.has("--quiet"))
      std::printf("%d frames written (%s), %zu stores, each frame settled\n", n, pattern.c_str(), stores.size());
    return 0;
  }
  const clipmap::Store& store = stores[0];
  const geo::Georef g = store.georef();
  render::RayCaster caster(store, ro);
  for (int i = 0; i < n; ++i) {
    const geo::CameraPose pose = flight.at(flight.startTime() + i * step);
    const geo::Camera cam = geo::makeCamera(g, pose, fov, w, h);
    caster.step(cam);  // residency for this frame, as in a live flight
    render::Frame f = caster.render(cam);
    render::drawFurniture(f, {&store}, pose, ro);
    sink.add(f);
  }
  sink.finish();
  if (!a.has("--quiet")) std::printf("%d frames written (%s)\n", n, pattern.c_str());
  return 0;
}

}  // namespace tc::cli
