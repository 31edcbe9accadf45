// `terracast bench cpu STORE --scene DIR`: the CPU backend's cast of one view (the median of
// --repeats casts, every core) beside the GL backend's (the median dispatch, the same options),
// and the same view written as a POV-Ray 3.7 scene (DIR/scene.pov, DIR/heights.pgm: level 0 as a
// 16-bit height field, the camera, a sun and no shadows, as terracast shades) so that
// scripts/bench_cpu_vs_povray.sh can time POV-Ray's height_field tracer on the same DEM, view and
// size in the same run (issue 15). The flat frame: a geographic store's cells are
// metresPerColumn x metresPerRow metres, as the flat frame casts them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "app/bench/BenchCommands.h"
#include "app/cli/Args.h"
#include "app/render/CameraGround.h"
#include "app/render/CpuCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "geo/Error.h"

namespace tc::bench {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

/// Level 0 as a binary 16-bit PGM (what POV-Ray's height_field reads): 0 = H_min, 65535 = H_max,
/// nodata as H_min.
void writeHeights(const clipmap::Store& store, const std::string& path) {
  const clipmap::Manifest& m = store.manifest();
  const clipmap::LevelInfo& li = m.levels[0];
  const std::vector<float> level = store.readLevel(0);
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << li.width << " " << li.height << "\n65535\n";
  const double range = m.hMaxM > m.hMinM ? m.hMaxM - m.hMinM : 1;
  std::vector<unsigned char> row(size_t(li.width) * 2);
  for (int64_t y = 0; y < li.height; ++y) {
    for (int64_t x = 0; x < li.width; ++x) {
      const float h = level[size_t(y) * size_t(li.width) + size_t(x)];
      const double v = std::isnan(h) ? 0 : std::clamp((double(h) - m.hMinM) / range, 0.0, 1.0) * 65535.0;
      const auto q = uint16_t(std::lround(v));
      row[size_t(2 * x)] = uint8_t(q >> 8);  // big-endian
      row[size_t(2 * x + 1)] = uint8_t(q & 0xff);
    }
    out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size()));
  }
  if (!out) throw Error(path + ": cannot write the height field");
}

/// The view as a POV-Ray scene. POV-Ray's frame is left-handed, y up: a point (east, north, up)
/// of terracast's flat frame is <east, up, north> there, which keeps the picture unmirrored.
void writeScene(const clipmap::Store& store, const geo::Camera& cam, const render::RenderOptions& ro,
                const std::string& path) {
  const clipmap::Manifest& m = store.manifest();
  const double mx = cam.metresPerColumn, my = cam.metresPerRow;
  const double W = double(m.width), H = double(m.height);
  // Grid point (col, row, z) -> flat frame metres (col mx, -row my, z).
  const glm::dvec3 e{cam.posGrid.x * mx, -cam.posGrid.y * my, cam.posGrid.z};
  auto pov = [](glm::dvec3 v) {
    char b[160];
    std::snprintf(b, sizeof b, "<%.9g, %.9g, %.9g>", v.x, v.z, v.y);
    return std::string(b);
  };
  const double ty = cam.tanHalfFovY(), tx = ty * cam.aspect();
  const double az = ro.sunAzimuthDeg * M_PI / 180, el = ro.sunElevationDeg * M_PI / 180;
  const glm::dvec3 sun{std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
  // Sea level in the height field's unit height (blue below it, as the default colour map).
  const double sea = m.hMaxM > m.hMinM ? std::clamp((0 - m.hMinM) / (m.hMaxM - m.hMinM), 0.0, 1.0) : 0.0;
  std::ofstream out(path);
  out << "// terracast bench cpu: " << store.path() << ", " << cam.width << "x" << cam.height << "\n"
      << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
      << "background { rgb <0.60, 0.72, 0.85> }\n"
      << "camera { perspective location " << pov(e) << "\n  direction " << pov(cam.forward) << "\n  right "
      << pov(2 * tx * cam.right) << "\n  up " << pov(2 * ty * cam.up) << " }\n"
      << "light_source { " << pov(e + 1e9 * sun) << " rgb 1 parallel point_at " << pov(e)
      << " shadowless }\n"
      // POV-Ray puts pixel (i, j) of a W x H field at x = i / (W - 1), z = 1 - j / (H - 1) of the
      // unit square (the image's top row at +z: north); terracast's level-0 sample (col, row) is
      // the cell centre (col + 0.5, row + 0.5), at north = -(row + 0.5) metresPerRow.
      << "height_field { pgm \"heights.pgm\" smooth\n"
      << "  pigment { gradient y color_map { [0 rgb <0.30, 0.55, 0.75>] [" << sea << " rgb <0.30, 0.55, 0.75>] ["
      << std::min(1.0, sea + 1e-4)
      << " rgb <0.15, 0.35, 0.12>] [0.5 rgb <0.55, 0.45, 0.30>] [1 rgb <0.95, 0.95, 0.95>] } }\n"
      << "  finish { ambient " << ro.ambient << " diffuse " << 1 - ro.ambient << " }\n"
      << "  scale <" << (W - 1) * mx << ", " << std::max(m.hMaxM - m.hMinM, 1.0) * ro.heightScale << ", "
      << (H - 1) * my << ">\n"
      << "  translate <" << 0.5 * mx << ", " << m.hMinM * ro.heightScale << ", " << -(H - 0.5) * my << "> }\n";
  if (!out) throw Error(path + ": cannot write the scene");
}

int runBenchCpu(const cli::Args& a) {
  if (a.positional.size() != 1) throw Error("usage: terracast bench cpu STORE [--camera POSE] [--scene DIR]");
  render::RenderOptions ro = cli::renderOptionsFrom(a);
  const int repeats = a.integer("--repeats", 5, 1, 1000, "casts");
  const int threads = a.integer("--threads", 0, 1, 4096, "threads");
  const auto scene = a.get("--scene");
  if (scene) {
    // POV-Ray traces the store's flat frame: both backends cast that frame then.
    if (a.get("--earth") && ro.earth != render::EarthModel::Flat)
      throw Error("--scene: the POV-Ray scene is the store's flat frame; pass --earth flat or leave --earth out");
    ro.earth = render::EarthModel::Flat;
  }
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const geo::Georef g = store.georef();
  geo::CameraPose pose = render::overviewPose(store, ro);
  if (auto c = a.get("--camera")) {
    try {
      pose = geo::parseCameraPose(*c);
    } catch (const std::invalid_argument& e) {
      throw Error(std::string("--camera: ") + e.what());
    }
  }
  const geo::Camera cam = geo::makeCamera(g, pose, ro.fovDeg, ro.width, ro.height);
  if (scene) {
    std::filesystem::create_directories(*scene);
    writeHeights(store, *scene + "/heights.pgm");
    writeScene(store, cam, ro, *scene + "/scene.pov");
  }
  render::CpuCaster cpu(store, ro, threads);
  std::vector<double> cpuMs;
  render::Frame f;
  for (int k = 0; k < repeats; ++k) {
    f = cpu.render(cam);
    cpuMs.push_back(f.wallMs);
  }
  double hits = 0, steps = 0;
  const size_t n = size_t(f.width) * size_t(f.height);
  for (size_t i = 0; i < n; ++i) {
    hits += f.info[4 * i + 2];
    steps += f.info[4 * i + 1];
  }
  std::printf("store %s, %dx%d, --camera %g,%g,%g,%g,%g,%g, earth %s, %s; %.1f %% hit, %.2f steps/ray\n",
              store.path().c_str(), ro.width, ro.height, pose.latDeg, pose.lonDeg, pose.altM, pose.headingDeg,
              pose.pitchDeg, pose.rollDeg, render::toString(cpu.frameModel(cam)), render::accuracyText(ro).c_str(),
              100 * hits / double(n), steps / double(n));
  std::printf("| backend | median cast ms (%d casts) |\n|---|---:|\n", repeats);
  std::printf("| cpu (%s) | %.2f |\n", cpu.describe().c_str(), median(cpuMs));
  std::optional<render::EglContext> ctx;
  try {
    ctx.emplace();
  } catch (const std::exception&) {
    std::printf("| gl | no GL 4.5 device here |\n");
  }
  if (ctx) {
    render::RayCaster gl(store, ro);
    gl.render(cam);  // resident, and the first-use costs out of the timing
    std::vector<double> glMs;
    for (const auto& [gpuMs, wallMs] : gl.timeDispatches(cam, repeats)) glMs.push_back(wallMs);
    std::printf("| gl (%s) | %.2f |\n", ctx->renderer().c_str(), median(glMs));
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

cli::CommandDecl benchCpuCommand() {
  return {"cpu",
          "the CPU backend's cast of a view beside the GL backend's, and the view as a POV-Ray scene "
          "(scripts/bench_cpu_vs_povray.sh times POV-Ray on it)",
          "STORE",
          "the tile store (cast with --earth; flat with --scene)",
          1,
          1,
          {{"--camera", "LAT,LON,ALT,HEADING,PITCH[,ROLL]", "deg, m", "the overview", "the view"},
           {"--repeats", "N", "casts", "5", "casts per backend (the median is reported)"},
           {"--threads", "N", "threads", "all cores", "the CPU backend's threads"},
           {"--scene", "DIR", "", "",
            "write DIR/scene.pov and DIR/heights.pgm (level 0) for POV-Ray: the store's flat frame, which both "
            "backends then cast"}},
          render::kCli,
          runBenchCpu,
          "Example: terracast bench cpu build/test-stores/srtm3.tcs --size 640x360 --camera 57.3,11.2,3000,45,-20 "
          "--scene /tmp/pov",
          {},
          "streaming"};  // every level in memory, on both backends
}

}  // namespace tc::bench
