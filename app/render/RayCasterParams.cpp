// What the ray-cast shader reads besides the tiles: the colour map's slices (an SSBO, uploaded
// when the map changes) and the parameter block (shaders/params.glsl), filled here from the
// camera, the options and the layers for every cast and uploaded only when its bytes changed.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>

#include "app/render/FrameParams.h"
#include "app/render/RayCaster.h"
#include "app/render/GlobeFrame.h"
#include "clipmap/ColorLayer.h"
#include "geo/Error.h"
#include "layers/Colormap.h"

namespace tc::render {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
glm::vec3 toFloat(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }
}  // namespace

void RayCaster::uploadColormap() {
  const layers::Colormap cm = frameColormap(store_.manifest(), opt_, sceneHeights_);
  std::vector<float> data;  // std430: vec4 z, vec4 c0, vec4 c1 per slice
  for (const layers::ColorSlice& sl : cm.slices)
    data.insert(data.end(),
                {float(sl.z0), float(sl.z1), 0, 0, sl.c0[0], sl.c0[1], sl.c0[2], 0, sl.c1[0], sl.c1[1], sl.c1[2], 0});
  if (cmapBuffer_) glDeleteBuffers(1, &cmapBuffer_);
  glCreateBuffers(1, &cmapBuffer_);
  glNamedBufferStorage(cmapBuffer_, GLsizeiptr(std::max<size_t>(data.size(), 12) * sizeof(float)),
                       data.empty() ? nullptr : data.data(), 0);
  cmapCount_ = int(cm.slices.size());
  cmapModel_ = int(cm.model);
  cmapBelow_ = cm.below;
  cmapAbove_ = cm.above;
}

FrameModel RayCaster::frameModel(const geo::Camera& cam) const {
  const clipmap::Manifest& m = store_.manifest();
  return render::frameModel(opt_.earth, m.georef(), m.hMinM * opt_.heightScale, m.hMaxM * opt_.heightScale, cam,
                            opt_.maxErrorPx);
}

ShaderParams frameParams(const clipmap::Manifest& m, const RenderOptions& opt, const geo::Camera& cam, FrameModel model,
                         const std::optional<std::pair<double, double>>& sceneHeights, int stepCap) {
  ShaderParams p;
  p.heightScale = float(opt.heightScale);
  // Several stores: the box reaches down to the lowest of them, so that a ray coming from a
  // coarser store's lower ground into this one's footprint under its lowest cell meets the
  // side of its edge cells (else it passes under this store to wherever the hole ends).
  const double bottomM = sceneHeights ? std::min(m.hMinM, sceneHeights->first) : m.hMinM;
  p.boxZ = {float(bottomM * opt.heightScale), float(m.hMaxM * opt.heightScale)};
  p.wrapCols = int(m.georef().wrapColumns());
  if (model == FrameModel::Globe && opt.traversal == Traversal::March)
    throw Error("--traversal march: the flat or curved frame only, not the globe (give --earth flat)");
  p.traversal = int(opt.traversal);
  if (model == FrameModel::Globe && opt.lodTest == LodTest::Depth)
    throw Error("--lod-test depth: the flat or curved frame only, not the globe (give --earth flat)");
  p.lodTest = int(opt.lodTest);
  if (model == FrameModel::Globe && opt.refine == RefineMode::Bicubic)
    throw Error(
        "--refine bicubic: the flat or curved frame only; the globe refines linear (give --refine linear or "
        "auto, or --earth flat)");
  if (model == FrameModel::Globe) {
    const GlobeFrame g = globeFrame(m.georef(), cam);
    p.globe = 1;
    p.globeRight = toFloat(g.rightEcef);
    p.globeUp = toFloat(g.upEcef);
    p.globeFwd = toFloat(g.forwardEcef);
  } else if (model == FrameModel::Curved) {
    const glm::dvec2 k = curvatureCoefficients(m.georef());
    p.curveE = float(k.x);
    p.curveN = float(k.y);
  }
  // Host doubles, GPU floats relative to the camera's integer cell (DESIGN.md).
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  p.camBase = {int(bx), int(by)};
  p.camFrac = {float(cam.posGrid.x - bx), float(cam.posGrid.y - by), float(cam.posGrid.z)};
  p.right = toFloat(cam.right);
  p.up = toFloat(cam.up);
  p.fwd = toFloat(cam.forward);
  p.tanHalf = {float(cam.tanHalfFovY() * cam.aspect()), float(cam.tanHalfFovY())};
  p.metresPerCell = {float(cam.metresPerColumn), float(cam.metresPerRow)};
  p.imageSize = {cam.width, cam.height};
  const LodMode rule = effectiveLod(opt);
  const double bias = effectiveLodBias(opt);
  p.lodMode = int(rule);
  p.lodBias = float(bias);
  // March: a ray may take 2 samples a cell across the whole grid.
  p.stepCap = opt.traversal == Traversal::March && opt.stepCap <= 0 ? int(4 * std::max(m.width, m.height)) : stepCap;
  // §3.4 descent thresholds on the projected face area A (normalised screen units): descend
  // from level l iff l > l_opt, i.e. A > 2^(bias - l) / (n m) for the paper's rule and
  // A > 4^(bias - l) / (W H) for the pixel rule.
  for (int l = 0; l < m.levelCount(); ++l) {
    const double e = bias - double(l);
    p.lodThreshold[l] = rule == LodMode::Pixel ? float(std::exp2(2.0 * e) / (double(cam.width) * double(cam.height)))
                                               : float(std::exp2(e) / (double(m.tileW) * double(m.tileH)));
  }
  // --lod-test depth: a face of area F (metres^2) at depth z inside the view projects to at most
  // F |n.c| / (z^3 tx ty) <= F s / (z^2 tx ty) normalised-device units (|c| <= z s, s = the
  // frustum corner's sqrt(1 + tx^2 + ty^2); to first order in the face's size), a quarter of
  // that in screen units. The box's largest face: one cell by one cell, or a cell by one unit of
  // z. So A > T_l wherever z < D_l = sqrt(F s / (4 tx ty T_l)) (5 % of margin); descending there
  // is never coarser than the faces test.
  {
    const double tx = double(p.tanHalf.x), ty = double(p.tanHalf.y), s = std::sqrt(1 + tx * tx + ty * ty);
    const double mx = cam.metresPerColumn, my = cam.metresPerRow, F = std::max({mx * my, mx, my});
    for (int l = 0; l < m.levelCount(); ++l)
      p.lodDepth[l] = float(1.05 * std::sqrt(F * s / (4 * tx * ty * double(p.lodThreshold[l]))));
  }
  auto camStep = [&](glm::dvec3 v) {  // a local-frame step expressed in (right, up, forward)
    return glm::vec3(float(glm::dot(v, cam.right)), float(glm::dot(v, cam.up)), float(glm::dot(v, cam.forward)));
  };
  p.camStepX = camStep({cam.metresPerColumn, 0, 0});
  p.camStepY = camStep({0, -cam.metresPerRow, 0});
  p.camStepZ = camStep({0, 0, 1});
  p.shade = opt.shade ? 1 : 0;
  p.mode = int(opt.mode);
  p.refine = int(opt.refine);
  p.refineSteps = std::max(0, opt.refineSteps);  // 0: from the cell's size on screen per hit (lod.glsl's refineChoice)
  // --refine auto: refine a hit cell covering more than max-error pixels, i.e. whose level-0
  // cell's projected face area (normalised screen units, as the LOD rule measures it) times
  // 4^l exceeds max-error^2 / (W H).
  p.maxErrorPx = float(opt.maxErrorPx);
  p.refineArea = float(opt.maxErrorPx * opt.maxErrorPx / (double(cam.width) * double(cam.height)));
  const double az = opt.sunAzimuthDeg * kDegToRad, el = opt.sunElevationDeg * kDegToRad;
  p.sunDir = {float(std::sin(az) * std::cos(el)), float(std::cos(az) * std::cos(el)), float(std::sin(el))};
  p.ambient = float(opt.ambient);
  return p;
}

layers::Colormap frameColormap(const clipmap::Manifest& m, const RenderOptions& opt,
                               const std::optional<std::pair<double, double>>& sceneHeights) {
  const double lo = sceneHeights ? sceneHeights->first : m.hMinM, hi = sceneHeights ? sceneHeights->second : m.hMaxM;
  return layers::resolveColormap(opt.colormap, hi).fitted(opt.colormapRange, lo, hi);
}

ShaderParams RayCaster::shaderParams(const geo::Camera& cam) const {
  ShaderParams p = frameParams(store_.manifest(), opt_, cam, frameModel(cam), sceneHeights_, stepCap());
  heights_->fillParams(p.heightLayer);
  p.cmapCount = cmapCount_;
  p.cmapModel = cmapModel_;
  p.cmapBelow = {cmapBelow_[0], cmapBelow_[1], cmapBelow_[2]};
  p.cmapAbove = {cmapAbove_[0], cmapAbove_[1], cmapAbove_[2]};
  colorParams(cam, p);
  return p;
}

void RayCaster::colorParams(const geo::Camera& cam, ShaderParams& p) const {
  p.colorCount = int32_t(colors_.size());
  p.pixelAngle = pixelAngle(cam);
  for (size_t k = 0; k < colors_.size(); ++k) {
    p.color[k] = colorLayerParams(colors_[k].align, layerChoices_[k], cam);
    colors_[k].gpu->fillParams(p.color[k].pyramid);
  }
}

ColorAlignment colorAlignment(const clipmap::Manifest& hm, const clipmap::Manifest& cm) {
  ColorAlignment a;
  a.ax = hm.transform.dx / cm.transform.dx;
  a.bx = (hm.transform.x0 - cm.transform.x0) / cm.transform.dx;
  a.ay = hm.transform.dy / cm.transform.dy;
  a.by = (hm.transform.y0 - cm.transform.y0) / cm.transform.dy;
  a.wrapX = cm.crs.kind == geo::CrsKind::Geographic && std::abs(double(cm.width) * cm.transform.dx - 360.0) < 1e-6;
  a.texelMetres = hm.georef().metresPerColumn() / a.ax;
  return a;
}

ColorLayerParams colorLayerParams(const ColorAlignment& a, const LayerChoice& choice, const geo::Camera& cam) {
  ColorLayerParams c;
  // Relative to the camera's integer cell, in double on the host (as the heights).
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  c.affine = {float(a.ax), float(a.ax * bx + a.bx), float(a.ay), float(a.ay * by + a.by)};
  c.wrap = a.wrapX ? 1 : 0;
  c.texelMetres = float(a.texelMetres);
  c.opacity = choice.visible ? float(std::clamp(choice.opacity, 0.0, 1.0)) : 0.0f;
  return c;
}

std::vector<LayerChoice> drawnColorLayers(const RenderOptions& opt, const std::string& storePath) {
  std::vector<LayerChoice> layers = resolveLayers(opt, storePath);
  if (layers.empty())
    throw Error(storePath + ": --mode " + toString(opt.mode) +
                " needs a colour layer, and this store has none (add one: terracast build --color IMG -o STORE)");
  return layers;
}

clipmap::Store openColorLayerStore(const std::string& storePath, const std::string& name) {
  const std::string dir = clipmap::colorLayerDir(storePath, name);
  std::error_code ec;
  if (std::filesystem::symlink_status(dir, ec).type() == std::filesystem::file_type::not_found)
    throw Error(storePath + ": no colour layer '" + name + "'");
  return clipmap::Store::open(dir, clipmap::Texel::Rgba8Srgb);
}

float pixelAngle(const geo::Camera& cam) { return float(2.0 * cam.tanHalfFovY() / double(cam.height)); }

}  // namespace tc::render
