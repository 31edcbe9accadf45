#include "app/render/RayCaster.h"

#include "app/render/GlobeFrame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>

#include "app/render/GlobeFrame.h"
#include "app/render/CentreHit.h"
#include "app/render/ShaderProgram.h"
#include "clipmap/ColorLayer.h"
#include "geo/Error.h"

namespace tc::render {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
const char* const kStaticHint = "render it with --stream, or keep an --active N area resident";
const char* const kStreamHint = "use a smaller --active-area";

void accumulate(clipmap::FrameStats& into, const clipmap::FrameStats& fs) {
  into.tilesLoaded += fs.tilesLoaded;
  into.tilesUploaded += fs.tilesUploaded;
  into.bytesUploaded += fs.bytesUploaded;
  into.pending += fs.pending;
}
/// holes.glsl's buffer: an ivec4 count padded to a dvec4's 32-byte alignment, then 4 dvec4s a
/// hole (its edges), then 2 dvec4s a hole (its coverage lookup).
constexpr size_t kMaxHoles = 16;
constexpr size_t kHolesBufferBytes = 32 + kMaxHoles * 6 * sizeof(glm::dvec4);
}  // namespace

RayCaster::RayCaster(const clipmap::Store& store, const RenderOptions& options) : store_(store), opt_(options) {
  opt_.earth = earthFor(opt_, store_.georef());  // auto: the globe for a geographic store
  display_ = std::make_unique<DisplayTransform>(opt_.display);
  program_ = buildComputeProgram("raycast.comp", {{"ocio_display.glsl", display_->glsl()}});
  GLint blockBytes = 0;
  glGetActiveUniformBlockiv(program_.get(), glGetUniformBlockIndex(program_.get(), "Params"),
                            GL_UNIFORM_BLOCK_DATA_SIZE, &blockBytes);
  if (size_t(blockBytes) != sizeof(ShaderParams))
    throw Error("raycast.comp: its Params block takes " + std::to_string(blockBytes) + " bytes, ShaderParams " +
                std::to_string(sizeof(ShaderParams)) + " (shaders/params.glsl and app/render/ShaderParams.h differ)");
  uploadColormap();
  GLuint q = 0;
  glCreateQueries(GL_TIME_ELAPSED, 1, &q);
  timer_ = GlQuery(q);
  heights_ = std::make_unique<GpuLayer>(store, texelFormatFor(clipmap::Texel::F32), opt_.uploadThreads);
  if (opt_.streaming) {
    heights_->stream(opt_.clip, kStreamHint);
    glCreateBuffers(1, &centrePbo_);
    glNamedBufferStorage(centrePbo_, 16, nullptr, GL_MAP_READ_BIT | GL_CLIENT_STORAGE_BIT);
  }
  if (needsColorLayer(opt_.mode)) openColorLayers();
  ensureGlobe(opt_.earth);
  glCreateBuffers(1, &holesBuffer_);
  glNamedBufferStorage(holesBuffer_, GLsizeiptr(kHolesBufferBytes), nullptr, GL_DYNAMIC_STORAGE_BIT);
}

void RayCaster::setHoles(const std::vector<Footprint>& finer) {
  globeHoles_.clear();
  gridHoles_.clear();
  globeCover_.clear();
  gridCover_.clear();
  std::vector<uint32_t> masks;
  const geo::Georef georef = store_.georef();
  for (const Footprint& f : finer) {
    const int64_t offset = int64_t(masks.size());
    if (f.coverage) masks.insert(masks.end(), f.coverage->bits.begin(), f.coverage->bits.end());
    const std::vector<glm::dvec4> globe = globeHoleTerms(f), grid = gridHoleTerms(f, georef);
    globeHoles_.insert(globeHoles_.end(), globe.begin(), globe.end());
    gridHoles_.insert(gridHoles_.end(), grid.begin(), grid.end());
    for (const glm::dvec4& c : holeCoverageTerms(f, true, globe.size() / 4, offset)) globeCover_.push_back(c);
    for (const glm::dvec4& c : holeCoverageTerms(f, false, grid.size() / 4, offset)) gridCover_.push_back(c);
  }
  if (masks.empty()) masks.push_back(0);
  if (masksBuffer_) glDeleteBuffers(1, &masksBuffer_);
  glCreateBuffers(1, &masksBuffer_);
  glNamedBufferStorage(masksBuffer_, GLsizeiptr(masks.size() * sizeof(uint32_t)), masks.data(), 0);
  if (std::max(globeHoles_.size(), gridHoles_.size()) / 4 > kMaxHoles)
    throw Error(store_.path() + ": " + std::to_string(finer.size()) + " finer stores over it make more than " +
                std::to_string(kMaxHoles) + " holes in it; cast fewer stores together");
}

void RayCaster::ensureGlobe(EarthModel earth) {
  if (earth != EarthModel::Globe || globeBuffer_ || store_.manifest().crs.kind != geo::CrsKind::Geographic) return;
  globeEdges_ = globeBuffer(store_.georef());
  const std::vector<double>& data = globeEdges_;
  glCreateBuffers(1, &globeBuffer_);
  glNamedBufferStorage(globeBuffer_, GLsizeiptr(data.size() * sizeof(double)), data.data(), GL_DYNAMIC_STORAGE_BIT);
  const size_t relBytes = size_t(store_.georef().width() + 1 + store_.georef().height() + 1) * 4 * sizeof(float);
  glCreateBuffers(1, &globeRelBuffer_);
  glNamedBufferStorage(globeRelBuffer_, GLsizeiptr(relBytes), nullptr, GL_DYNAMIC_STORAGE_BIT);
}

void RayCaster::openColorLayers() {
  layerChoices_ = drawnColorLayers(opt_, store_.path());
  for (const LayerChoice& c : layerChoices_) openColorLayer(c.name);
}

void RayCaster::openColorLayer(const std::string& name) {
  const clipmap::Manifest& hm = store_.manifest();
  ColorLayerGpu layer;
  layer.store = std::make_unique<clipmap::Store>(openColorLayerStore(store_.path(), name));
  const clipmap::Manifest& cm = layer.store->manifest();
  layer.align = colorAlignment(hm, cm);
  layer.gpu = std::make_unique<GpuLayer>(*layer.store, texelFormatFor(cm.texel), opt_.uploadThreads);
  // Streaming renders give the layer active and clip areas; static ones keep all of it resident.
  if (opt_.streaming)
    layer.gpu->stream(opt_.clip, kStreamHint);
  else
    layer.gpu->fillAll("render it with --stream");
  colors_.push_back(std::move(layer));
}

void RayCaster::updateColor(double cc, double cr) {
  if (!opt_.streaming) return;
  for (ColorLayerGpu& layer : colors_) {
    const ColorAlignment& a = layer.align;
    double u = a.ax * cc + a.bx;
    const double v = a.ay * cr + a.by;
    const double w = double(layer.store->manifest().width);
    if (a.wrapX) u = u - std::floor(u / w) * w;
    accumulate(lastStats_, layer.gpu->update(u, v));
  }
}

uint64_t RayCaster::bytesUploaded() const {
  uint64_t b = heights_->bytesUploaded();
  for (const ColorLayerGpu& layer : colors_) b += layer.gpu->bytesUploaded();
  return b;
}

void RayCaster::setOptions(const RenderOptions& o) {
  const bool cmapChanged = o.colormap != opt_.colormap || o.colormapRange != opt_.colormapRange;
  const EarthModel earth = earthFor(o, store_.georef());
  ensureGlobe(earth);
  opt_ = o;
  opt_.earth = earth;
  if (cmapChanged) uploadColormap();
  // Opacity and on/off of the open layers, by name (a different stack needs a new caster).
  for (LayerChoice& open : layerChoices_) {
    const auto it = std::find_if(o.layers.begin(), o.layers.end(), [&](const LayerChoice& c) { return c.name == open.name; });
    open = it != o.layers.end() ? *it : LayerChoice{open.name};
  }
}

RayCaster::~RayCaster() {
  colors_.clear();  // joins the loaders; releases slots through the sinks
  heights_.reset();
  if (cmapBuffer_) glDeleteBuffers(1, &cmapBuffer_);
  if (globeBuffer_) glDeleteBuffers(1, &globeBuffer_);
  if (globeRelBuffer_) glDeleteBuffers(1, &globeRelBuffer_);
  if (holesBuffer_) glDeleteBuffers(1, &holesBuffer_);
  if (masksBuffer_) glDeleteBuffers(1, &masksBuffer_);
  if (centreFence_) glDeleteSync(centreFence_);
  if (centrePbo_) glDeleteBuffers(1, &centrePbo_);
}

void RayCaster::requestCentre(const geo::Camera& cam) {
  if (!opt_.streaming) return;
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

void RayCaster::clipCentre(const geo::Camera& cam, const glm::dvec3& d, double midZ, double& cc, double& cr) {
  const clipmap::Manifest& m = store_.manifest();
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
    if (heights_->cache()->coarseCast(o, dd, opt_.heightScale, c0, r0)) {
      cc = c0;
      cr = r0;
    }
    centreZ_ = midZ;
  }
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
  if (!opt_.streaming) {
    // A static active area: on the centre ray's first hit (a CPU cast through the tiles it
    // crosses, coarse to fine), where the view needs level 0 most; mid height if it misses.
    glm::dvec3 hit;
    if (opt_.activeTiles > 0 && centreRayHit(store_, cam.posGrid, d, opt_.heightScale, hit)) {
      cc = hit.x;
      cr = hit.y;
    }
    heights_->makeResident(opt_.activeTiles, cc, cr, kStaticHint);
    return;
  }
  clipCentre(cam, d, midZ, cc, cr);  // better: the previous frame's centre hit, or a coarse cast
  lastStats_ = heights_->update(cc, cr);
  updateColor(cc, cr);
  centreCol_ = cc;
  centreRow_ = cr;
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

void RayCaster::dispatch(const geo::Camera& cam, double& gpuMs, double& wallMs) {
  glUseProgram(program_.get());
  heights_->bind(0);            // units 0, 1
  for (size_t k = 0; k < colors_.size(); ++k)  // units 2.. and 6.. (colorlayer.glsl's arrays)
    colors_[k].gpu->bind(GLuint(2 + k), GLuint(2 + kMaxColorLayers + k));
  display_->bind(program_.get(), 2 + 2 * kMaxColorLayers);
  params_.bind();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, cmapBuffer_);
  const bool globe = frameModel(cam) == FrameModel::Globe;
  if (globe) {
    // The camera in double with its shell height (globe.glsl's g_cam): the per-frame part of the
    // Globe buffer; the GlobeRel table (the walk's camera-relative terms) is all per frame.
    const GlobeFrame g = globeFrame(store_.georef(), cam);
    const glm::dvec4 camEcef = globeCamera(g.posEcef);
    glNamedBufferSubData(globeBuffer_, 0, sizeof camEcef, &camEcef);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, globeBuffer_);
    globeRelTable(globeEdges_, store_.georef().width(), store_.georef().height(), g.posEcef, globeRel_);
    glNamedBufferSubData(globeRelBuffer_, 0, GLsizeiptr(globeRel_.size() * sizeof(float)), globeRel_.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, globeRelBuffer_);
  }
  {
    // holes.glsl: the count, then the constraints of the frame model's kind, then their coverage
    // lookups; the coverage bits.
    const std::vector<glm::dvec4>& terms = globe ? globeHoles_ : gridHoles_;
    const std::vector<glm::dvec4>& cover = globe ? globeCover_ : gridCover_;
    const GLint count[4] = {GLint(terms.size() / 4), 0, 0, 0};
    glNamedBufferSubData(holesBuffer_, 0, sizeof count, count);
    if (!terms.empty()) {
      glNamedBufferSubData(holesBuffer_, 32, GLsizeiptr(terms.size() * sizeof(glm::dvec4)), terms.data());
      glNamedBufferSubData(holesBuffer_, GLintptr(32 + terms.size() * sizeof(glm::dvec4)),
                           GLsizeiptr(cover.size() * sizeof(glm::dvec4)), cover.data());
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, holesBuffer_);
    if (!masksBuffer_) {
      const uint32_t none = 0;
      glCreateBuffers(1, &masksBuffer_);
      glNamedBufferStorage(masksBuffer_, sizeof none, &none, 0);
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, masksBuffer_);
  }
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
  params_.upload(shaderParams(cam));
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
  params_.upload(shaderParams(cam));
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < repeats; ++i) {
    double g = 0, w = 0;
    dispatch(cam, g, w);
    out.emplace_back(g, w);
  }
  return out;
}

FrameTiming RayCaster::step(const geo::Camera& cam) {
  const auto t0 = std::chrono::steady_clock::now();
  makeResident(cam);
  ensureImages(cam.width, cam.height);
  params_.upload(shaderParams(cam));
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
  ft.lowAtCentre = cache() ? cache()->lowLevelAt(centreCol_, centreRow_) : 0;
  ft.centreFromHit = lastFromHit_;
  return ft;
}

int RayCaster::settle(const geo::Camera& cam, int maxFrames) {
  if (!opt_.streaming) return 0;  // a static render is resident once it is cast
  for (int i = 0; i < maxFrames; ++i) {
    const clipmap::FrameStats fs = step(cam).residency;
    if (i >= 3 && fs.pending == 0 && fs.tilesUploaded == 0 && fs.tilesLoaded == 0) return i + 1;
  }
  return maxFrames;
}

void RayCaster::warmUp(const geo::Camera& cam) {
  ensureImages(cam.width, cam.height);
  params_.upload(shaderParams(cam));
  double g = 0, w = 0;
  dispatch(cam, g, w);
}

}  // namespace tc::render
