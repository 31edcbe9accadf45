#include "app/render/RayCaster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <glm/geometric.hpp>

#include "app/render/GlTileSink.h"
#include "clipmap/ColorLayer.h"
#include "app/render/ShaderProgram.h"
#include "geo/Error.h"
#include "layers/Colormap.h"

namespace tc::render {

namespace {
constexpr int kMaxLevels = 32;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

GLint loc(GLuint prog, const char* name) { return glGetUniformLocation(prog, name); }
}  // namespace

RayCaster::RayCaster(const clipmap::Store& store, const RenderOptions& options) : store_(store), opt_(options) {
  const clipmap::Manifest& m = store.manifest();
  if (m.levelCount() > kMaxLevels) throw Error(store.path() + ": more than 32 levels");
  display_ = std::make_unique<DisplayTransform>(opt_.display);
  program_ = buildComputeProgram("raycast.comp", {{"ocio_display.glsl", display_->glsl()}});
  uploadColormap();
  GLuint q = 0;
  glCreateQueries(GL_TIME_ELAPSED, 1, &q);
  timer_ = GlQuery(q);
  tileMap_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(tileMap_.get(), 1, GL_R8UI, m.levels[0].tilesX, m.levels[0].tilesY);
  // An integer texture with a linear filter is incomplete and texelFetch then reads 0.
  glTextureParameteri(tileMap_.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(tileMap_.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  if (opt_.streaming) {
    // The active areas' slots are fixed for the session; allocate them, then let the cache fill them.
    const int slots = clipmap::planResidency(m, opt_.clip.activeTiles, 0, 0).slotCount;
    GLint maxLayers = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    if (slots > maxLayers)
      throw Error(store.path() + ": the active areas need " + std::to_string(slots) + " array layers, this GPU has " +
                  std::to_string(maxLayers) + "; use a smaller --active-area");
    heights_ = createTexture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(heights_.get(), 1, GL_R32F, m.tileW, m.tileH, slots);
    glTextureParameteri(heights_.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(heights_.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    const uint64_t perFrame = std::max<uint64_t>(opt_.clip.uploadBytesPerFrame, m.tileBytes());
    const int ring = int(std::max<uint64_t>(16, 3 * perFrame / m.tileBytes()));
    sink_ = std::make_unique<GlTileSink>(heights_.get(), tileMap_.get(), m.tileW, m.tileH, m.levels[0].tilesX,
                                         m.levels[0].tilesY, ring, std::max(1, opt_.uploadThreads));
    cache_ = std::make_unique<clipmap::ClipmapCache>(store, opt_.clip, *sink_);
    plan_ = cache_->plan();
    glCreateBuffers(1, &centrePbo_);
    glNamedBufferStorage(centrePbo_, 16, nullptr, GL_MAP_READ_BIT | GL_CLIENT_STORAGE_BIT);
  }
  if (opt_.mode == ViewMode::Textured || opt_.mode == ViewMode::Split || opt_.mode == ViewMode::LTex) openColorLayer();
}

void RayCaster::openColorLayer() {
  const clipmap::Manifest& hm = store_.manifest();
  std::string name = opt_.colorLayer;
  if (name.empty()) {
    const std::vector<std::string> layers = clipmap::listColorLayers(store_.path());
    if (layers.empty())
      throw Error(store_.path() + ": --mode " + toString(opt_.mode) +
                  " needs a colour layer, and this store has none (add one: terracast build --color IMG -o STORE)");
    name = layers.front();
  }
  const std::string dir = clipmap::colorLayerDir(store_.path(), name);
  if (!std::filesystem::exists(dir)) throw Error(store_.path() + ": no colour layer '" + name + "'");
  colorStore_ = std::make_unique<clipmap::Store>(clipmap::Store::open(dir));
  const clipmap::Manifest& cm = colorStore_->manifest();
  if (cm.texel != clipmap::Texel::Rgba8Srgb) throw Error(dir + ": not a colour layer");
  // Aligned by world coordinates (same CRS): colour texel = a * height cell + b, per axis.
  colAx_ = hm.transform.dx / cm.transform.dx;
  colBx_ = (hm.transform.x0 - cm.transform.x0) / cm.transform.dx;
  colAy_ = hm.transform.dy / cm.transform.dy;
  colBy_ = (hm.transform.y0 - cm.transform.y0) / cm.transform.dy;
  colorWrap_ = cm.crs.kind == geo::CrsKind::Geographic && std::abs(double(cm.width) * cm.transform.dx - 360.0) < 1e-6;
  colorTexelMetres_ = hm.georef().metresPerColumn() / colAx_;
  // Static renders keep the whole layer resident; streaming ones give it active/clip areas.
  clipmap::ClipmapConfig cfg = opt_.clip;
  if (!opt_.streaming) {
    cfg.activeTiles = cfg.clipTiles = std::max(cm.levels[0].tilesX, cm.levels[0].tilesY);
    cfg.uploadBytesPerFrame = uint64_t(1) << 40;
    cfg.ramBudgetBytes = cfg.vramBudgetBytes = 0;
  }
  const int slots = clipmap::planResidency(cm, cfg.activeTiles, 0, 0).slotCount;
  GLint maxLayers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  if (slots > maxLayers)
    throw Error(dir + ": the colour layer needs " + std::to_string(slots) + " array layers, this GPU has " +
                std::to_string(maxLayers) + "; render it with --stream");
  colorTex_ = createTexture(GL_TEXTURE_2D_ARRAY);
  glTextureStorage3D(colorTex_.get(), 1, GL_SRGB8_ALPHA8, cm.tileW, cm.tileH, slots);
  glTextureParameteri(colorTex_.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(colorTex_.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  colorTileMap_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(colorTileMap_.get(), 1, GL_R8UI, cm.levels[0].tilesX, cm.levels[0].tilesY);
  glTextureParameteri(colorTileMap_.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(colorTileMap_.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  const uint64_t perFrame =
      std::min<uint64_t>(std::max<uint64_t>(cfg.uploadBytesPerFrame, cm.tileBytes()), uint64_t(slots) * cm.tileBytes());
  const int ring = int(std::max<uint64_t>(16, 3 * perFrame / cm.tileBytes()));
  colorSink_ = std::make_unique<GlTileSink>(colorTex_.get(), colorTileMap_.get(), cm.tileW, cm.tileH,
                                            cm.levels[0].tilesX, cm.levels[0].tilesY, std::min(ring, 4096),
                                            std::max(1, opt_.uploadThreads), GL_RGBA, GL_UNSIGNED_BYTE);
  colorCache_ = std::make_unique<clipmap::ClipmapCache>(*colorStore_, cfg, *colorSink_);
  if (!opt_.streaming) {
    // Everything resident before the first frame (a still, or a small layer).
    for (int i = 0; i < 100000; ++i) {
      const clipmap::FrameStats fs = colorCache_->update(0, 0);
      if (fs.pending == 0 && fs.tilesUploaded == 0 && fs.tilesLoaded == 0 && i > 0) break;
      if (fs.pending > 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
}

void RayCaster::updateColor(double cc, double cr) {
  if (!colorCache_ || !opt_.streaming) return;
  double u = colAx_ * cc + colBx_;
  const double v = colAy_ * cr + colBy_;
  const double w = double(colorStore_->manifest().width);
  if (colorWrap_) u = u - std::floor(u / w) * w;
  const clipmap::FrameStats fs = colorCache_->update(u, v);
  lastStats_.tilesLoaded += fs.tilesLoaded;
  lastStats_.tilesUploaded += fs.tilesUploaded;
  lastStats_.bytesUploaded += fs.bytesUploaded;
  lastStats_.pending += fs.pending;
  bytesUploaded_ += fs.bytesUploaded;
}

void RayCaster::setColorUniforms(const geo::Camera& cam) {
  const GLuint p = program_.get();
  glProgramUniform1i(p, loc(p, "u_hasColor"), colorCache_ ? 1 : 0);
  if (!colorCache_) return;
  const clipmap::Manifest& cm = colorStore_->manifest();
  const clipmap::ResidencyPlan& plan = colorCache_->plan();
  const int L = cm.levelCount();
  std::vector<GLint> size, base, active;
  for (int l = 0; l < L; ++l) {
    size.insert(size.end(), {GLint(cm.levels[size_t(l)].width), GLint(cm.levels[size_t(l)].height)});
    base.push_back(plan.levels[size_t(l)].slotBase);
    active.insert(active.end(), {plan.levels[size_t(l)].ax, plan.levels[size_t(l)].ay});
  }
  glProgramUniform1i(p, loc(p, "u_colorLevels"), L);
  glProgramUniform2i(p, loc(p, "u_colorTile"), cm.tileW, cm.tileH);
  glProgramUniform2i(p, loc(p, "u_colorGrid"), GLint(cm.width), GLint(cm.height));
  glProgramUniform2iv(p, loc(p, "u_colorLevelSize"), L, size.data());
  glProgramUniform1iv(p, loc(p, "u_colorLevelBase"), L, base.data());
  glProgramUniform2iv(p, loc(p, "u_colorLevelActive"), L, active.data());
  // Relative to the camera's integer cell, in double on the host (as the heights).
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  glProgramUniform4f(p, loc(p, "u_colorAffine"), float(colAx_), float(colAx_ * bx + colBx_), float(colAy_),
                     float(colAy_ * by + colBy_));
  glProgramUniform1i(p, loc(p, "u_colorWrap"), colorWrap_ ? 1 : 0);
  glProgramUniform1f(p, loc(p, "u_colorTexelMetres"), float(colorTexelMetres_));
  glProgramUniform1f(p, loc(p, "u_pixelAngle"), float(2.0 * cam.tanHalfFovY() / double(cam.height)));
}

void RayCaster::uploadColormap() {
  const clipmap::Manifest& m = store_.manifest();
  const layers::Colormap cm =
      layers::resolveColormap(opt_.colormap, m.hMaxM).fitted(opt_.colormapRange, m.hMinM, m.hMaxM);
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

void RayCaster::setOptions(const RenderOptions& o) {
  const bool cmapChanged = o.colormap != opt_.colormap || o.colormapRange != opt_.colormapRange;
  opt_ = o;
  if (cmapChanged) uploadColormap();
}

RayCaster::~RayCaster() {
  colorCache_.reset();
  colorSink_.reset();
  if (cmapBuffer_) glDeleteBuffers(1, &cmapBuffer_);
  cache_.reset();  // joins the loader; releases slots through the sink
  sink_.reset();
  if (centreFence_) glDeleteSync(centreFence_);
  if (centrePbo_) glDeleteBuffers(1, &centrePbo_);
}

void RayCaster::requestCentre(const geo::Camera& cam) {
  if (!cache_) return;
  if (centreFence_) glDeleteSync(centreFence_);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, centrePbo_);
  glGetTextureSubImage(hitImg_.get(), 0, cam.width / 2, cam.height / 2, 0, 1, 1, 1, GL_RGBA, GL_FLOAT, 16, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  centreFence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();  // else the fence need not signal before the next frame's poll (it did not on NVIDIA)
  centreBaseCol_ = std::floor(cam.posGrid.x);
  centreBaseRow_ = std::floor(cam.posGrid.y);
}

void RayCaster::pollCentre() {
  // §3.3 clip centre: the scene point under the viewport centre, from an earlier frame's centre
  // hit; read only once the GPU has written it (never a stall).
  if (!centreFence_ || glClientWaitSync(centreFence_, 0, 0) == GL_TIMEOUT_EXPIRED) return;
  glDeleteSync(centreFence_);
  centreFence_ = nullptr;
  float v[4];
  glGetNamedBufferSubData(centrePbo_, 0, 16, v);
  if (std::isnan(v[0])) {
    haveCentre_ = false;  // the centre looks at the sky: fall back to the coarse estimate
    return;
  }
  haveCentre_ = true;
  centreCol_ = centreBaseCol_ + double(v[0]);
  centreRow_ = centreBaseRow_ + double(v[1]);
  centreZ_ = double(v[2]) * opt_.heightScale;
}

int RayCaster::stepCap() const {
  const clipmap::Manifest& m = store_.manifest();
  return opt_.stepCap > 0 ? opt_.stepCap : 2 * std::max(m.tileW, m.tileH);
}

void RayCaster::makeResident(const geo::Camera& cam) {
  const clipmap::Manifest& m = store_.manifest();
  // Clip centre (§3.3): the scene point under the viewport centre, here the centre ray's
  // crossing of the box's mid height (the camera's own position if it looks up).
  double cc = cam.posGrid.x, cr = cam.posGrid.y;
  const glm::dvec3 d = cam.localToGridDir(cam.forward);
  const double midZ = 0.5 * (m.hMinM + m.hMaxM) * opt_.heightScale;
  if (d.z < 0 && cam.posGrid.z > midZ) {
    const double t = (midZ - cam.posGrid.z) / d.z;
    cc = cam.posGrid.x + t * d.x;
    cr = cam.posGrid.y + t * d.y;
  }
  if (cache_) {
    pollCentre();
    // After a jump (a teleport, a goto, a sharp turn) the previous frame's centre hit belongs to
    // another view: this frame's centre comes from the coarse cast, so its loads start now.
    const glm::dvec3 pos = cam.posGrid, fwd = glm::normalize(d);
    if (haveCentre_ && haveLastCam_) {
      const double moved = std::hypot(pos.x - lastCamPos_.x, pos.y - lastCamPos_.y);
      const double reach = std::hypot(centreCol_ - lastCamPos_.x, centreRow_ - lastCamPos_.y);
      const bool jumped = moved > std::max(0.5 * reach, double(std::max(m.tileW, m.tileH))) ||
                          glm::dot(fwd, lastForward_) < std::cos(20.0 * kDegToRad);
      if (jumped) {
        haveCentre_ = false;
        ++jumps_;
      }
    }
    lastCamPos_ = pos;
    lastForward_ = fwd;
    haveLastCam_ = true;
    lastFromHit_ = haveCentre_;
    if (haveCentre_) {
      ++centreFromHit_;
      cc = centreCol_;
      cr = centreRow_;
    } else {
      // No centre hit yet (first frame, or the centre looked at the sky): cast the centre ray
      // against the top level on the CPU; fall back to the box's mid height.
      const double o[3] = {cam.posGrid.x, cam.posGrid.y, cam.posGrid.z}, dd[3] = {d.x, d.y, d.z};
      double c0 = 0, r0 = 0;
      if (cache_->coarseCast(o, dd, opt_.heightScale, c0, r0)) {
        cc = c0;
        cr = r0;
      }
      centreZ_ = midZ;
    }
    lastStats_ = cache_->update(cc, cr);
    updateColor(cc, cr);
    centreCol_ = cc;
    centreRow_ = cr;
    plan_ = cache_->plan();
    bytesUploaded_ += lastStats_.bytesUploaded;
    return;
  }
  for (;;) {
    clipmap::ResidencyPlan plan = clipmap::planResidency(m, opt_.activeTiles, cc, cr, failed_);
    GLint maxLayers = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    if (plan.slotCount > maxLayers)
      throw Error(store_.path() + ": " + std::to_string(plan.slotCount) + " resident tiles exceed this GPU's " +
                  std::to_string(maxLayers) +
                  " array layers; render it with --stream, or keep an --active N area resident");
    if (!heights_.get() || int(slotKey_.size()) != plan.slotCount) {
      heights_ = createTexture(GL_TEXTURE_2D_ARRAY);
      glTextureStorage3D(heights_.get(), 1, GL_R32F, m.tileW, m.tileH, plan.slotCount);
      glTextureParameteri(heights_.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTextureParameteri(heights_.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      slotKey_.assign(size_t(plan.slotCount), {-1, 0, 0});
    }
    std::vector<float> buf(size_t(m.tileW) * size_t(m.tileH));
    bool newFailure = false;
    for (int l = 0; l < m.levelCount() && !newFailure; ++l) {
      const clipmap::LevelWindow& w = plan.levels[size_t(l)];
      for (int ty = w.y0; ty < w.y0 + w.ay; ++ty)
        for (int tx = w.x0; tx < w.x0 + w.ax; ++tx) {
          const clipmap::TileKey key{l, tx, ty};
          const int slot = w.slot(tx, ty);
          if (slotKey_[size_t(slot)] == key || failed_.count(key)) continue;
          const clipmap::TileStatus st = store_.readTile(l, tx, ty, buf.data());
          if (st != clipmap::TileStatus::Ok) {
            // Logged once; the tile map sends rays to the coarser level there (never a hole).
            std::fprintf(stderr, "terracast: %s: tile %d/%d/%d %s; using a coarser level there\n",
                         store_.path().c_str(), l, tx, ty, clipmap::toString(st));
            if (l == m.levelCount() - 1) throw Error(store_.path() + ": the top tile is damaged; nothing to render");
            failed_.insert(key);
            newFailure = true;
            continue;
          }
          glTextureSubImage3D(heights_.get(), 0, 0, 0, slot, m.tileW, m.tileH, 1, GL_RED, GL_FLOAT, buf.data());
          slotKey_[size_t(slot)] = key;
          bytesUploaded_ += m.tileBytes();
        }
    }
    if (newFailure) continue;  // re-plan with the failure known
    plan_ = std::move(plan);
    break;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(tileMap_.get(), 0, 0, 0, plan_.tileMapW, plan_.tileMapH, GL_RED_INTEGER, GL_UNSIGNED_BYTE,
                      plan_.lLow.data());
}

void RayCaster::ensureImages(int w, int h) {
  if (w == imgW_ && h == imgH_) return;
  hitImg_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(hitImg_.get(), 1, GL_RGBA32F, w, h);
  infoImg_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(infoImg_.get(), 1, GL_RGBA32F, w, h);
  colorImg_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(colorImg_.get(), 1, GL_RGBA8, w, h);
  imgW_ = w;
  imgH_ = h;
}

void RayCaster::setUniforms(const geo::Camera& cam) {
  const GLuint p = program_.get();
  const clipmap::Manifest& m = store_.manifest();
  const int L = m.levelCount();
  glProgramUniform2i(p, loc(p, "u_gridSize"), GLint(m.width), GLint(m.height));
  glProgramUniform2i(p, loc(p, "u_tileSize"), m.tileW, m.tileH);
  glProgramUniform1i(p, loc(p, "u_levels"), L);
  std::vector<GLint> size, base, active;
  for (int l = 0; l < L; ++l) {
    size.push_back(GLint(m.levels[size_t(l)].width));
    size.push_back(GLint(m.levels[size_t(l)].height));
    base.push_back(plan_.levels[size_t(l)].slotBase);
    active.push_back(plan_.levels[size_t(l)].ax);
    active.push_back(plan_.levels[size_t(l)].ay);
  }
  glProgramUniform2iv(p, loc(p, "u_levelSize"), L, size.data());
  glProgramUniform1iv(p, loc(p, "u_levelBase"), L, base.data());
  glProgramUniform2iv(p, loc(p, "u_levelActive"), L, active.data());
  glProgramUniform1i(p, loc(p, "u_allResident"), plan_.allResident ? 1 : 0);
  glProgramUniform1f(p, loc(p, "u_heightScale"), float(opt_.heightScale));
  glProgramUniform2f(p, loc(p, "u_boxZ"), float(m.hMinM * opt_.heightScale), float(m.hMaxM * opt_.heightScale));
  // Host doubles, GPU floats relative to the camera's integer cell (DESIGN.md).
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  glProgramUniform2i(p, loc(p, "u_camBase"), GLint(bx), GLint(by));
  glProgramUniform3f(p, loc(p, "u_camFrac"), float(cam.posGrid.x - bx), float(cam.posGrid.y - by),
                     float(cam.posGrid.z));
  glProgramUniform3f(p, loc(p, "u_right"), float(cam.right.x), float(cam.right.y), float(cam.right.z));
  glProgramUniform3f(p, loc(p, "u_up"), float(cam.up.x), float(cam.up.y), float(cam.up.z));
  glProgramUniform3f(p, loc(p, "u_fwd"), float(cam.forward.x), float(cam.forward.y), float(cam.forward.z));
  glProgramUniform2f(p, loc(p, "u_tanHalf"), float(cam.tanHalfFovY() * cam.aspect()), float(cam.tanHalfFovY()));
  glProgramUniform2f(p, loc(p, "u_metresPerCell"), float(cam.metresPerColumn), float(cam.metresPerRow));
  glProgramUniform2i(p, loc(p, "u_imageSize"), cam.width, cam.height);
  glProgramUniform1i(p, loc(p, "u_lodMode"), int(opt_.lod));
  glProgramUniform1f(p, loc(p, "u_lodBias"), float(opt_.lodBias));
  glProgramUniform1i(p, loc(p, "u_stepCap"), stepCap());
  // §3.4 descent thresholds on the projected face area A (normalised screen units): descend
  // from level l iff l > l_opt, i.e. A > 2^(bias - l) / (n m) for the paper's rule and
  // A > 4^(bias - l) / (W H) for the pixel rule.
  std::vector<float> thr;
  for (int l = 0; l < L; ++l) {
    const double e = opt_.lodBias - double(l);
    thr.push_back(opt_.lod == LodMode::Pixel ? float(std::exp2(2.0 * e) / (double(cam.width) * double(cam.height)))
                                             : float(std::exp2(e) / (double(m.tileW) * double(m.tileH))));
  }
  glProgramUniform1fv(p, loc(p, "u_lodThreshold"), L, thr.data());
  auto camStep = [&](glm::dvec3 v) {  // a local-frame step expressed in (right, up, forward)
    return glm::vec3(float(glm::dot(v, cam.right)), float(glm::dot(v, cam.up)), float(glm::dot(v, cam.forward)));
  };
  const glm::vec3 sx = camStep({cam.metresPerColumn, 0, 0}), sy = camStep({0, -cam.metresPerRow, 0}),
                  sz = camStep({0, 0, 1});
  glProgramUniform3f(p, loc(p, "u_camStepX"), sx.x, sx.y, sx.z);
  glProgramUniform3f(p, loc(p, "u_camStepY"), sy.x, sy.y, sy.z);
  glProgramUniform3f(p, loc(p, "u_camStepZ"), sz.x, sz.y, sz.z);
  glProgramUniform1i(p, loc(p, "u_cmapCount"), cmapCount_);
  glProgramUniform1i(p, loc(p, "u_cmapModel"), cmapModel_);
  glProgramUniform3f(p, loc(p, "u_cmapBelow"), cmapBelow_[0], cmapBelow_[1], cmapBelow_[2]);
  glProgramUniform3f(p, loc(p, "u_cmapAbove"), cmapAbove_[0], cmapAbove_[1], cmapAbove_[2]);
  glProgramUniform1i(p, loc(p, "u_shade"), opt_.shade ? 1 : 0);
  glProgramUniform1i(p, loc(p, "u_mode"), int(opt_.mode));
  glProgramUniform1i(p, loc(p, "u_refine"), int(opt_.refine));
  glProgramUniform1i(p, loc(p, "u_refineSteps"), std::max(1, opt_.refineSteps));
  setColorUniforms(cam);
  const double az = opt_.sunAzimuthDeg * kDegToRad, el = opt_.sunElevationDeg * kDegToRad;
  glProgramUniform3f(p, loc(p, "u_sunDir"), float(std::sin(az) * std::cos(el)), float(std::cos(az) * std::cos(el)),
                     float(std::sin(el)));
  glProgramUniform1f(p, loc(p, "u_ambient"), float(opt_.ambient));
}

void RayCaster::dispatch(const geo::Camera& cam, double& gpuMs, double& wallMs) {
  glUseProgram(program_.get());
  glBindTextureUnit(0, heights_.get());
  glBindTextureUnit(1, tileMap_.get());
  display_->bind(program_.get(), 4);
  if (colorCache_) {
    glBindTextureUnit(2, colorTex_.get());
    glBindTextureUnit(3, colorTileMap_.get());
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, cmapBuffer_);
  glBindImageTexture(0, hitImg_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindImageTexture(1, infoImg_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindImageTexture(2, colorImg_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
  glFinish();
  const auto t0 = std::chrono::steady_clock::now();
  glBeginQuery(GL_TIME_ELAPSED, timer_.get());
  glDispatchCompute(GLuint((cam.width + 7) / 8), GLuint((cam.height + 7) / 8), 1);
  glEndQuery(GL_TIME_ELAPSED);
  glFinish();
  const auto t1 = std::chrono::steady_clock::now();
  GLuint64 ns = 0;
  glGetQueryObjectui64v(timer_.get(), GL_QUERY_RESULT, &ns);
  gpuMs = double(ns) * 1e-6;
  wallMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

Frame RayCaster::render(const geo::Camera& cam) {
  makeResident(cam);
  ensureImages(cam.width, cam.height);
  setUniforms(cam);
  Frame f;
  f.width = cam.width;
  f.height = cam.height;
  dispatch(cam, f.gpuMs, f.wallMs);
  requestCentre(cam);
  const size_t n = size_t(cam.width) * size_t(cam.height);
  f.hit.resize(n * 4);
  f.info.resize(n * 4);
  f.rgba.resize(n * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(hitImg_.get(), 0, GL_RGBA, GL_FLOAT, GLsizei(f.hit.size() * 4), f.hit.data());
  glGetTextureImage(infoImg_.get(), 0, GL_RGBA, GL_FLOAT, GLsizei(f.info.size() * 4), f.info.data());
  glGetTextureImage(colorImg_.get(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(f.rgba.size()), f.rgba.data());
  // The shader wrote positions relative to the camera's integer cell; add it back in double.
  const double bx = std::floor(cam.posGrid.x), by = std::floor(cam.posGrid.y);
  for (size_t i = 0; i < n; ++i) {
    f.hit[4 * i + 0] = float(double(f.hit[4 * i + 0]) + bx);
    f.hit[4 * i + 1] = float(double(f.hit[4 * i + 1]) + by);
  }
  return f;
}

bool RayCaster::probe(const geo::Camera& cam, int px, int py, glm::dvec3& out) const {
  if (px < 0 || py < 0 || px >= imgW_ || py >= imgH_) return false;
  float v[4];
  glGetTextureSubImage(hitImg_.get(), 0, px, py, 0, 1, 1, 1, GL_RGBA, GL_FLOAT, sizeof v, v);
  if (std::isnan(v[0])) return false;
  out = {std::floor(cam.posGrid.x) + double(v[0]), std::floor(cam.posGrid.y) + double(v[1]), double(v[2])};
  return true;
}

std::vector<std::pair<double, double>> RayCaster::timeDispatches(const geo::Camera& cam, int repeats) {
  makeResident(cam);
  ensureImages(cam.width, cam.height);
  setUniforms(cam);
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < repeats; ++i) {
    double g = 0, w = 0;
    dispatch(cam, g, w);
    out.emplace_back(g, w);
  }
  return out;
}

}  // namespace tc::render

namespace tc::render {

FrameTiming RayCaster::step(const geo::Camera& cam) {
  const auto t0 = std::chrono::steady_clock::now();
  makeResident(cam);
  ensureImages(cam.width, cam.height);
  setUniforms(cam);
  FrameTiming ft;
  ft.hostMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  double wall = 0;
  dispatch(cam, ft.gpuMs, wall);  // ends with glFinish
  requestCentre(cam);
  ft.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ft.residency = lastStats_;
  ft.centreCol = centreCol_;
  ft.centreRow = centreRow_;
  ft.centreZ = centreZ_;
  ft.lowAtCentre = cache_ ? cache_->lowLevelAt(centreCol_, centreRow_) : 0;
  ft.centreFromHit = lastFromHit_;
  return ft;
}

void RayCaster::warmUp(const geo::Camera& cam) {
  ensureImages(cam.width, cam.height);
  setUniforms(cam);
  double g = 0, w = 0;
  dispatch(cam, g, w);
}

}  // namespace tc::render
