// Surface refinement (§3.6): the bicubic patch's continuity and the paper's box claim on many
// random neighbourhoods; linear refinement reproducing planar and bilinear heightfields (CPU
// reference and GPU); no holes where a smooth slope crosses tile and level borders; GPU against
// the CPU reference for each method on real stores: hit masks, positions and depths (where the
// refined depth lies measurably off the unrefined box hit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "app/reference/CpuRayCaster.h"
#include "app/reference/Refine.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;
using reference::Patch;

namespace {

/// Heights of a w x h grid (NaN outside).
reference::CellHeights gridHeights(const std::vector<double>& g, int64_t w, int64_t h) {
  return [&g, w, h](int64_t x, int64_t y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return std::numeric_limits<double>::quiet_NaN();
    return g[size_t(y * w + x)];
  };
}

struct Built {
  test::TempDir dir;
  std::unique_ptr<clipmap::Store> store;
};

/// A store of f(col, row) (heights in metres, 1 m cells, UTM 32N test grid).
std::unique_ptr<Built> build(int64_t w, int64_t h, int tile, const std::function<double(double, double)>& f) {
  auto b = std::make_unique<Built>();
  std::vector<float> v(size_t(w * h));
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) v[size_t(r * w + c)] = float(f(double(c), double(r)));
  test::MemorySource src(w, h, std::move(v), 1.0);
  clipmap::BuildOptions bo;
  bo.tileSize = tile;
  clipmap::buildStore(src, b->dir / "s.tcs", bo);
  b->store = std::make_unique<clipmap::Store>(clipmap::Store::open(b->dir / "s.tcs"));
  return b;
}

render::RefineMode toRender(reference::Refine r) { return render::RefineMode(int(r)); }

/// How far the GPU's hit depth t (metres) may be from the reference's: float32 rounding of the
/// camera-relative walk, a few parts in 1e6 of the distance, and a centimetre.
double depthTolerance(double t) { return 1e-5 * t + 0.01; }

}  // namespace

TEST(Refine, BicubicPatchesMeetWithEqualValueAndSlope) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 100);
  const int64_t W = 8, H = 8;
  double maxGap = 0, maxSlopeGap = 0, paperGap = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> g(size_t(W * H));
    for (double& v : g) v = u(rng);
    const reference::CellHeights hf = gridHeights(g, W, H);
    for (int64_t y = 1; y < H - 1; ++y)
      for (int64_t x = 1; x < W - 2; ++x) {
        // The vertical edge between (x, y) and (x + 1, y); the horizontal one below (x, y).
        const Patch a = reference::makePatch(hf, x, y, g[size_t(y * W + x)], -1e9);
        const Patch b = reference::makePatch(hf, x + 1, y, g[size_t(y * W + x + 1)], -1e9);
        const Patch c = reference::makePatch(hf, x, y + 1, g[size_t((y + 1) * W + x)], -1e9);
        const Patch pa = reference::makePaperPatch(hf, x, y, g[size_t(y * W + x)], -1e9);
        const Patch pb = reference::makePaperPatch(hf, x + 1, y, g[size_t(y * W + x + 1)], -1e9);
        for (int k = 0; k <= 16; ++k) {
          const double t = k / 16.0;
          maxGap = std::max(maxGap, std::abs(a.raw(1, t) - b.raw(0, t)));
          maxGap = std::max(maxGap, std::abs(a.raw(t, 1) - c.raw(t, 0)));
          maxSlopeGap = std::max(maxSlopeGap, std::abs(a.dds(1, t) - b.dds(0, t)));
          paperGap = std::max(paperGap, std::abs(pa.raw(1, t) - pb.raw(0, t)));
        }
      }
  }
  EXPECT_LT(maxGap, 1e-9);
  EXPECT_LT(maxSlopeGap, 1e-9);
  // The paper's literal per-cell tangents: neighbours disagree along their shared edge.
  std::printf("paper's per-cell tangents: largest gap between neighbouring patches %.2f (heights 0..100)\n", paperGap);
  EXPECT_GT(paperGap, 1.0);
}

TEST(Refine, BicubicPatchAgainstThePapersBoxClaim) {
  // The paper: the patch never leaves the cell's box [bottom, C]. Tested on random 3x3
  // neighbourhoods (uniform, and smooth terrain-like ones), 17 x 17 points per patch.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 100), n(-5, 5);
  int outside = 0, total = 0;
  double worstAbove = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<double> g(9);
    const bool smooth = trial % 2;
    const double gx = n(rng), gy = n(rng), base = u(rng);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) g[size_t(y * 3 + x)] = smooth ? base + gx * x + gy * y + 0.3 * n(rng) : u(rng);
    const reference::CellHeights hf = gridHeights(g, 3, 3);
    const double c = g[4], lo = *std::min_element(g.begin(), g.end()) - 1e-9;
    const Patch p = reference::makePatch(hf, 1, 1, c, lo);
    double above = 0;
    bool out = false;
    for (int j = 0; j <= 16; ++j)
      for (int i = 0; i <= 16; ++i) {
        const double z = p.raw(i / 16.0, j / 16.0);
        above = std::max(above, z - c);
        out = out || z > c + 1e-9 || z < lo;
        EXPECT_LE(p.at(i / 16.0, j / 16.0), c);  // clamped: inside the box
        EXPECT_GE(p.at(i / 16.0, j / 16.0), lo);
      }
    outside += out;
    worstAbove = std::max(worstAbove, above);
    ++total;
  }
  std::printf("box claim: %d of %d patches leave the cell's box unclamped (worst %.3f above the top, heights 0..100)\n",
              outside, total, worstAbove);
  // What the test found (documented in README/BENCHMARKS): the claim does not hold; clamping is needed.
  EXPECT_GT(outside, 0);
}

TEST(Refine, LinearReproducesPlanarAndBilinearHeightfields) {
  // Samples at cell centres: f(col + 0.5, row + 0.5). The bilinear interpolant of a plane or of a
  // bilinear function is the function itself, and the ray meets it where the linear method says.
  struct Field {
    const char* name;
    std::function<double(double, double)> f;
  };
  const Field fields[] = {
      {"plane", [](double x, double y) { return 50 + 0.3 * x - 0.2 * y; }},
      {"bilinear", [](double x, double y) { return 40 + 0.2 * x + 0.1 * y + 0.002 * x * y; }},
  };
  render::EglContext ctx;
  for (const Field& fd : fields) {
    SCOPED_TRACE(fd.name);
    auto b = build(128, 128, 32, [&](double c, double r) { return fd.f(c + 0.5, r + 0.5); });
    const reference::HeightPyramid pyr(*b->store);
    const geo::Georef g = b->store->manifest().georef();
    const geo::LatLon ll = g.gridToGeo({64, 64});
    const geo::Camera cam = geo::makeCamera(g, {ll.latDeg, ll.lonDeg, 150, 30, -50, 0}, 50, 48, 36);
    reference::CastOptions co;
    co.lod = reference::LodRule::Exact;
    co.refine = reference::Refine::Linear;
    render::RenderOptions ro;
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.lod = render::LodMode::Exact;
    ro.refine = render::RefineMode::Linear;
    render::RayCaster caster(*b->store, ro);
    const render::Frame fr = caster.render(cam);
    double worstCpu = 0, worstGpu = 0;
    int n = 0;
    for (int py = 0; py < cam.height; ++py)
      for (int px = 0; px < cam.width; ++px) {
        const glm::dvec3 o = cam.posGrid, d = cam.localToGridDir(cam.rayLocal(px + 0.5, py + 0.5));
        // The exact crossing, by bisection on z(t) - f(x(t), y(t)) over [0, 1000 m].
        auto gap = [&](double t) { return o.z + t * d.z - fd.f(o.x + t * d.x, o.y + t * d.y); };
        double t0 = 0, t1 = 1000;
        if (!(gap(t0) > 0 && gap(t1) < 0)) continue;
        for (int k = 0; k < 100; ++k) (gap(0.5 * (t0 + t1)) > 0 ? t0 : t1) = 0.5 * (t0 + t1);
        const double x = o.x + t0 * d.x, y = o.y + t0 * d.y;
        if (x < 2 || y < 2 || x > 126 || y > 126) continue;  // the outermost centres have no neighbours
        const double cells = glm::length(d);                 // 1 m cells: grid units per metre of t
        const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
        ASSERT_TRUE(c.hit) << px << "," << py;
        worstCpu = std::max(worstCpu, std::abs(c.t - t0) * cells);
        const size_t i = size_t(py * cam.width + px);
        ASSERT_FALSE(std::isnan(fr.hit[4 * i + 3])) << px << "," << py;
        worstGpu = std::max(worstGpu, std::abs(double(fr.hit[4 * i + 3]) - t0) * cells);
        ++n;
      }
    EXPECT_GT(n, 48 * 36 / 3);
    EXPECT_LE(worstCpu, 1e-3) << "cells";
    EXPECT_LE(worstGpu, 1e-3) << "cells";
    std::printf("%s: worst depth error CPU %.2e, GPU %.2e cells over %d rays\n", fd.name, worstCpu, worstGpu, n);
  }
}

TEST(Refine, NoHolesWhereASmoothSlopeCrossesTileAndLevelBorders) {
  render::EglContext ctx;
  // A smooth valley over 8 x 8 tiles of 32 and 4 levels, seen obliquely with the pixel rule:
  // the hit level changes across the view and the rays cross tile borders at every level. Every
  // ray meets the ground well inside the grid. (Grazing rays towards the grid's edge may rightly
  // pass over a refined coarse level, whose surface lies below the max boxes: not counted here.)
  auto b = build(256, 256, 32, [](double c, double r) { return 30 + 20 * std::sin(c / 40.0) + 0.15 * r; });
  const geo::Georef g = b->store->manifest().georef();
  const geo::LatLon ll = g.gridToGeo({60, 200});
  const geo::Camera cam = geo::makeCamera(g, {ll.latDeg, ll.lonDeg, 200, 30, -40, 0}, 50, 96, 64);
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.lod = render::LodMode::Pixel;  // about a pixel per cell: levels 0-3 across this view
  ro.refine = render::RefineMode::None;
  ro.refineSteps = 16;
  render::RayCaster plain(*b->store, ro);
  const render::Frame base = plain.render(cam);
  for (const render::RefineMode rm : {render::RefineMode::Linear, render::RefineMode::Bicubic}) {
    SCOPED_TRACE(render::toString(rm));
    ro.refine = rm;
    render::RayCaster caster(*b->store, ro);
    const render::Frame f = caster.render(cam);
    int ground = 0, holes = 0;
    std::set<int> levels;
    for (size_t i = 0; i < size_t(cam.width * cam.height); ++i) {
      if (std::isnan(base.hit[4 * i])) continue;
      // Rays that leave the grid within a cell (of the hit level) of its edge may rightly miss the
      // refined surface there.
      const float m = std::ldexp(1.f, int(base.info[4 * i]));
      if (base.hit[4 * i] < m || base.hit[4 * i + 1] < m || base.hit[4 * i] > 256 - m || base.hit[4 * i + 1] > 256 - m)
        continue;
      ++ground;
      holes += std::isnan(f.hit[4 * i]) ? 1 : 0;
      if (std::isnan(f.hit[4 * i]) && std::getenv("TC_DEBUG_HOLES"))
        std::printf("hole px %zu,%zu base hit %.1f,%.1f h %.1f level %.0f t %.0f\n", i % size_t(cam.width),
                    i / size_t(cam.width), base.hit[4 * i], base.hit[4 * i + 1], base.hit[4 * i + 2], base.info[4 * i],
                    base.hit[4 * i + 3]);
      if (!std::isnan(f.info[4 * i])) levels.insert(int(f.info[4 * i]));
    }
    EXPECT_GT(ground, 96 * 64 / 3);
    EXPECT_EQ(holes, 0);
    EXPECT_GE(levels.size(), 2u);  // the view does cross levels
  }
}

TEST(Refine, GpuAgreesWithTheCpuReferenceForEachMethod) {
  render::EglContext ctx;
  struct View {
    const char* store;
    geo::CameraPose pose;
    double scale;
  };
  const View views[] = {{"olinda", {-8.02, -34.90, 300, 45, -10, 0}, 5},
                        {"olinda", {-8.07, -34.87, 2500, 0, -35, 0}, 5},
                        {"etopo5", {18, 86, 900000, 0, -22, 0}, 20},
                        {"srtm3", {57.55, 11.70, 6000, 30, -30, 0}, 3}};
  for (const reference::Refine rf : {reference::Refine::Linear, reference::Refine::Bicubic})
    for (const reference::LodRule lod : {reference::LodRule::Exact, reference::LodRule::Paper})
      for (const View& v : views) {
        SCOPED_TRACE(std::string(reference::toString(rf)) + " " + v.store +
                     (lod == reference::LodRule::Exact ? " exact" : " paper"));
        const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + v.store + ".tcs");
        const reference::HeightPyramid pyr(store);
        const geo::Camera cam = geo::makeCamera(store.manifest().georef(), v.pose, 50, 64, 40);
        render::RenderOptions ro;
        ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
        ro.heightScale = v.scale;
        ro.lod = lod == reference::LodRule::Exact ? render::LodMode::Exact : render::LodMode::Paper;
        ro.refine = toRender(rf);
        ro.refineSteps = 16;  // the reference's
        render::RayCaster caster(store, ro);
        const render::Frame f = caster.render(cam);
        reference::CastOptions co;
        co.heightScale = v.scale;
        co.lod = lod;
        co.refine = rf;
        reference::CastOptions boxOnly = co;
        boxOnly.refine = reference::Refine::None;
        int rays = 0, agree = 0, both = 0, close = 0, depthClose = 0, refinedMoved = 0;
        double worst = 0;
        for (int py = 0; py < cam.height; ++py)
          for (int px = 0; px < cam.width; ++px) {
            const size_t i = size_t(py * cam.width + px);
            const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
            const bool gh = !std::isnan(f.hit[4 * i]);
            ++rays;
            agree += gh == c.hit;
            if (!gh || !c.hit) continue;
            ++both;
            const double cell = std::ldexp(1.0, std::max(int(f.info[4 * i]), c.level));
            close += std::abs(f.hit[4 * i] - c.col) <= cell && std::abs(f.hit[4 * i + 1] - c.row) <= cell;
            // Depth: the GPU's refined t against the reference's, within float error; and the
            // refinement must matter there: the reference's unrefined box hit lies measurably off.
            const double tol = depthTolerance(c.t);
            const double err = std::abs(double(f.hit[4 * i + 3]) - c.t);
            depthClose += err <= tol;
            worst = std::max(worst, err / tol);
            const reference::CastHit b = reference::castPixel(pyr, cam, px, py, boxOnly);
            refinedMoved += b.hit && std::abs(b.t - c.t) > 10 * tol;
          }
        EXPECT_GE(double(agree) / rays, 0.995) << agree << " of " << rays;
        EXPECT_GE(double(close) / std::max(both, 1), 0.99) << close << " of " << both;
        EXPECT_GE(double(depthClose) / std::max(both, 1), 0.99) << depthClose << " of " << both;
        EXPECT_GE(double(refinedMoved) / std::max(both, 1), 0.2) << refinedMoved << " of " << both;
        std::printf("%-8s %-7s %-6s depth within tolerance %.4f (worst %.1f x), refined off the box hit %.3f\n",
                    reference::toString(rf), v.store, lod == reference::LodRule::Exact ? "exact" : "paper",
                    double(depthClose) / std::max(both, 1), worst, double(refinedMoved) / std::max(both, 1));
      }
}
