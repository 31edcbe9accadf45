#include "geo/Proj.h"

#include <proj.h>

#include <cmath>
#include <limits>
#include <memory>
#include <unordered_map>

#include "geo/Error.h"

namespace tc::geo::proj {

namespace {

/// One thread's PROJ context and the operations WGS 84 -> CRS it has made, by definition.
/// A definition whose operation PROJ refused is kept as null (asked once, not on every call).
class ThreadCache {
 public:
  ThreadCache() : ctx_(proj_context_create()) {
    proj_log_level(ctx_, PJ_LOG_NONE);  // its reasons are read back with proj_context_errno
  }
  ~ThreadCache() {
    if (egm96_) proj_destroy(egm96_);
    for (auto& [def, op] : ops_)
      if (op) proj_destroy(op);
    proj_context_destroy(ctx_);
  }
  ThreadCache(const ThreadCache&) = delete;
  ThreadCache& operator=(const ThreadCache&) = delete;

  PJ_CONTEXT* context() const { return ctx_; }

  /// geoid height -> ellipsoidal height on EGM96 (radians in), made once; null where PROJ has no grid.
  PJ* egm96() {
    if (!egm96Tried_) {
      egm96Tried_ = true;
      egm96_ = proj_create(ctx_, "+proj=vgridshift +grids=egm96_15.gtx +multiplier=1");
    }
    return egm96_;
  }

  /// The operation, longitude/latitude in, easting/northing out (axis order normalised), or null.
  PJ* operation(const std::string& def) {
    auto it = ops_.find(def);
    if (it != ops_.end()) return it->second;
    PJ* op = proj_create_crs_to_crs(ctx_, "EPSG:4326", def.c_str(), nullptr);
    if (op) {
      PJ* norm = proj_normalize_for_visualization(ctx_, op);
      proj_destroy(op);
      op = norm;
    }
    return ops_.emplace(def, op).first->second;
  }

 private:
  PJ_CONTEXT* ctx_;
  std::unordered_map<std::string, PJ*> ops_;
  PJ* egm96_ = nullptr;
  bool egm96Tried_ = false;
};

ThreadCache& cache() {
  thread_local ThreadCache c;
  return c;
}

std::string reason(PJ_CONTEXT* ctx) {
  const int e = proj_context_errno(ctx);
  const char* s = e ? proj_context_errno_string(ctx, e) : nullptr;
  return s ? printable(s) : "PROJ gives no reason";
}

struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

}  // namespace

double checkProjected(const std::string& def) {
  ThreadCache& c = cache();
  PJ_CONTEXT* ctx = c.context();
  PjPtr crs(proj_create(ctx, def.c_str()));
  if (!crs) throw Error("PROJ cannot read the CRS (" + reason(ctx) + ")");
  PjPtr horizontal;
  PJ* h = crs.get();
  if (proj_get_type(h) == PJ_TYPE_COMPOUND_CRS) {
    horizontal.reset(proj_crs_get_sub_crs(ctx, h, 0));
    h = horizontal.get();
  }
  if (!h || proj_get_type(h) != PJ_TYPE_PROJECTED_CRS) throw Error("the CRS is not a projected one");
  PjPtr cs(proj_crs_get_coordinate_system(ctx, h));
  double toMetre = 0;
  const char* unitName = nullptr;
  if (!cs || proj_cs_get_axis_count(ctx, cs.get()) < 2 ||
      !proj_cs_get_axis_info(ctx, cs.get(), 0, nullptr, nullptr, nullptr, &toMetre, &unitName, nullptr, nullptr) ||
      !(toMetre > 0) || !std::isfinite(toMetre))
    throw Error("PROJ cannot say the CRS's linear unit (" + reason(ctx) + ")");
  if (!c.operation(def)) throw Error("PROJ has no transformation between the CRS and WGS 84 (" + reason(ctx) + ")");
  return toMetre;
}

double verticalUnitMetres(const std::string& def, std::string& unitName) {
  PJ_CONTEXT* ctx = cache().context();
  PjPtr crs(proj_create(ctx, def.c_str()));
  if (!crs || proj_get_type(crs.get()) != PJ_TYPE_COMPOUND_CRS) return 0;
  PjPtr vertical(proj_crs_get_sub_crs(ctx, crs.get(), 1));
  if (!vertical) return 0;
  PjPtr cs(proj_crs_get_coordinate_system(ctx, vertical.get()));
  double toMetre = 0;
  const char* name = nullptr;
  if (!cs || proj_cs_get_axis_count(ctx, cs.get()) < 1 ||
      !proj_cs_get_axis_info(ctx, cs.get(), 0, nullptr, nullptr, nullptr, &toMetre, &name, nullptr, nullptr) ||
      !(toMetre > 0) || !std::isfinite(toMetre))
    return 0;
  unitName = name ? name : "";
  return toMetre;
}

double egm96UndulationM(double latDeg, double lonDeg) {
  ThreadCache& c = cache();
  PJ* op = c.egm96();
  constexpr double kRad = 3.14159265358979323846 / 180.0;
  double n = std::numeric_limits<double>::quiet_NaN();
  if (op) {
    const PJ_COORD r = proj_trans(op, PJ_FWD, proj_coord(lonDeg * kRad, latDeg * kRad, 0, 0));
    n = r.xyz.z;
  }
  if (!std::isfinite(n) || std::abs(n) > 200)
    throw Error("the EGM96 geoid grid egm96_15.gtx cannot be read (" + reason(c.context()) +
                "); install it: apt-get install proj-data");
  return n;
}

bool forward(const std::string& def, double lonDeg, double latDeg, glm::dvec2& xy) {
  PJ* op = cache().operation(def);
  if (!op) return false;
  const PJ_COORD r = proj_trans(op, PJ_FWD, proj_coord(lonDeg, latDeg, 0, 0));
  xy = {r.xy.x, r.xy.y};
  return std::isfinite(xy.x) && std::isfinite(xy.y) && std::abs(xy.x) < 1e30 && std::abs(xy.y) < 1e30;
}

bool inverse(const std::string& def, glm::dvec2 xy, double& lonDeg, double& latDeg) {
  PJ* op = cache().operation(def);
  if (!op) return false;
  const PJ_COORD r = proj_trans(op, PJ_INV, proj_coord(xy.x, xy.y, 0, 0));
  lonDeg = r.lp.lam;
  latDeg = r.lp.phi;
  return std::isfinite(lonDeg) && std::isfinite(latDeg) && std::abs(latDeg) <= 90 + 1e-9 && std::abs(lonDeg) < 1e6;
}

}  // namespace tc::geo::proj
