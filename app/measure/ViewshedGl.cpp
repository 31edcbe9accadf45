#include "app/measure/ViewshedGl.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "app/render/EglContext.h"
#include "app/render/ShaderProgram.h"
#include "geo/Globe.h"

namespace tc::measure {

namespace {

/// One immutable shader storage buffer holding `bytes` of `data`.
struct Ssbo {
  GLuint id = 0;
  Ssbo(const void* data, size_t bytes, GLbitfield flags = 0) {
    glCreateBuffers(1, &id);
    glNamedBufferStorage(id, GLsizeiptr(std::max<size_t>(bytes, 16)), nullptr, flags | GL_DYNAMIC_STORAGE_BIT);
    if (data && bytes) glNamedBufferSubData(id, 0, GLsizeiptr(bytes), data);
  }
  ~Ssbo() { glDeleteBuffers(1, &id); }
  Ssbo(const Ssbo&) = delete;
  Ssbo& operator=(const Ssbo&) = delete;
};

}  // namespace

Viewshed viewshedGl(const GroundModel& ground, const ViewshedSpec& spec, std::string* renderer) {
  const auto t0 = std::chrono::steady_clock::now();
  render::EglContext ctx;
  if (renderer) *renderer = ctx.renderer();
  ViewshedSetup s = setupViewshed(ground, spec);
  Viewshed& v = s.v;
  const int64_t w = v.width, h = v.height, n = w * h;
  const size_t cells = size_t(n);
  std::vector<float> hgt(cells), und(s.geoid.n.empty() ? 1 : cells, 0.f);
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) hgt[size_t(r * w + c)] = float(ground.cell(v.col0 + c, v.row0 + r));
  if (!s.geoid.n.empty()) und = s.geoid.n;
  // Each cell's local frame: its centre on the ellipsoid relative to the observer, the up vector,
  // the rows of the map from a tangent-plane offset to (columns, rows) (the inverse of the
  // centres' steps east and south, projected into the tangent plane), and 1 / 2R for the
  // ellipsoid's fall below the tangent plane.
  // Centres on a lattice one cell wider each way: central differences (the Jacobian at the
  // centre, not half a cell off: 6 cm over half a 90 m cell at 57 N with a forward difference).
  const int64_t lw = w + 2;
  std::vector<glm::dvec3> centre(size_t(lw * (h + 2)));
  for (int64_t r = -1; r <= h; ++r)
    for (int64_t c = -1; c <= w; ++c) {
      const geo::LatLon p = ground.georef().gridToGeo(glm::dvec2(double(v.col0 + c) + 0.5, double(v.row0 + r) + 0.5));
      centre[size_t((r + 1) * lw + c + 1)] = geo::ecefFromGeodetic(p.latDeg, p.lonDeg, 0);
    }
  auto at = [&](int64_t c, int64_t r) { return centre[size_t((r + 1) * lw + c + 1)]; };
  std::vector<double> origin(size_t(3 * n));
  std::vector<float> frame(size_t(10 * n));
  std::vector<double> targets(size_t(4 * n), 0.0);
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) {
      const size_t k = size_t(r * w + c);
      const glm::dvec3 p = at(c, r);
      const glm::dvec3 up = geo::enuBasis(s.places[k].latDeg, s.places[k].lonDeg).up;
      glm::dvec3 je = 0.5 * (at(c + 1, r) - at(c - 1, r)), js = 0.5 * (at(c, r + 1) - at(c, r - 1));
      je -= up * glm::dot(up, je);
      js -= up * glm::dot(up, js);
      const double a = glm::dot(je, je), b = glm::dot(je, js), d = glm::dot(js, js), det = a * d - b * b;
      const glm::dvec3 a0 = (d * je - b * js) / det, a1 = (a * js - b * je) / det;
      const glm::dvec3 o = p - s.from;
      for (int q = 0; q < 3; ++q) {
        origin[3 * k + size_t(q)] = o[q];
        frame[10 * k + size_t(q)] = float(up[q]);
        frame[10 * k + 3 + size_t(q)] = float(a0[q]);
        frame[10 * k + 6 + size_t(q)] = float(a1[q]);
      }
      // 1 / 2R, R = sqrt(M N) the Gaussian mean radius of curvature at the cell's latitude.
      const double sl = std::sin(s.places[k].latDeg * 3.14159265358979323846 / 180), e2 = geo::wgs84EccentricitySq();
      const double w2 = 1 - e2 * sl * sl, aAxis = 6378137.0;
      const double radius = aAxis * std::sqrt(1 - e2) / w2;  // sqrt(M N) = a sqrt(1 - e2) / (1 - e2 sin^2)
      frame[10 * k + 9] = float(0.5 / radius);
      if (s.inRange[k]) {
        const glm::dvec3 t = s.targets[k] - s.from;
        targets[4 * k] = t.x;
        targets[4 * k + 1] = t.y;
        targets[4 * k + 2] = t.z;
        targets[4 * k + 3] = 1;
      }
    }
  const glm::dvec2 og = ground.gridOf(spec.observer);
  const int obsC = int(std::clamp<int64_t>(int64_t(std::floor(og.x)) - v.col0, 0, w - 1));
  const int obsR = int(std::clamp<int64_t>(int64_t(std::floor(og.y)) - v.row0, 0, h - 1));

  render::GlProgram program = render::buildComputeProgram("viewshed.comp");
  Ssbo bHgt(hgt.data(), hgt.size() * 4), bUnd(und.data(), und.size() * 4), bOrigin(origin.data(), origin.size() * 8),
      bFrame(frame.data(), frame.size() * 4), bTargets(targets.data(), targets.size() * 8),
      bRes(nullptr, size_t(n) * 4), bCnt(nullptr, 8);
  const uint32_t zero[2] = {0, 0};
  glNamedBufferSubData(bCnt.id, 0, 8, zero);
  const GLuint ids[7] = {bHgt.id, bUnd.id, bOrigin.id, bFrame.id, bTargets.id, bRes.id, bCnt.id};
  for (GLuint i = 0; i < 7; ++i) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, ids[i]);
  glUseProgram(program.get());
  glUniform2i(0, int(w), int(h));
  glUniform2i(1, obsC, obsR);
  glUniform1f(2, float(s.cellM));
  glUniform1f(3, float(spec.refraction));
  glUniform1i(4, s.geoid.n.empty() ? 0 : 1);
  glDispatchCompute(GLuint((n + 63) / 64), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<uint32_t> res(cells);
  uint32_t cnt[2] = {0, 0};
  glGetNamedBufferSubData(bRes.id, 0, GLsizeiptr(n * 4), res.data());
  glGetNamedBufferSubData(bCnt.id, 0, 8, cnt);
  for (size_t k = 0; k < res.size(); ++k) {
    v.cells[k] = uint8_t(res[k]);
    v.visible += res[k] == Viewshed::kVisible;
    v.invisible += res[k] == Viewshed::kInvisible;
  }
  v.nodes = cnt[0];
  v.patches = cnt[1];
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(s.v);
}

}  // namespace tc::measure
