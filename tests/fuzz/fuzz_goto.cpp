// The goto position parser (geo::parseGoto: decimal degrees, DMS, UTM/UPS, MGRS). An accepted
// position is a finite latitude in [-90, 90] and a longitude in [-180, 180).
#include <cmath>

#include "geo/Goto.h"
#include "tests/fuzz/FuzzTarget.h"

TC_FUZZ_TARGET(goto) {
  return tc::fuzz::guarded([&] {
    const tc::geo::LatLon ll = tc::geo::parseGoto(tc::fuzz::text(data, size));
    tc::fuzz::check(std::isfinite(ll.latDeg) && std::abs(ll.latDeg) <= 90, "goto latitude out of range");
    tc::fuzz::check(std::isfinite(ll.lonDeg) && ll.lonDeg >= -180 && ll.lonDeg < 180, "goto longitude out of range");
  });
}
