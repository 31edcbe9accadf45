// The flight CSV reader (geo::Flight::parse, what Flight::load reads). An accepted flight has
// increasing times and samples to finite poses.
#include <cmath>
#include <sstream>

#include "geo/Flight.h"
#include "tests/fuzz/FuzzTarget.h"

TC_FUZZ_TARGET(flight) {
  return tc::fuzz::guarded([&] {
    std::istringstream in(tc::fuzz::text(data, size));
    const tc::geo::Flight f = tc::geo::Flight::parse(in, "fuzz/flight.csv");
    tc::fuzz::check(f.keyframes().size() >= 2 && f.duration() > 0, "an accepted flight has no duration");
    for (const double u : {0.0, 0.25, 0.5, 1.0}) {
      const tc::geo::CameraPose p = f.at(f.startTime() + u * f.duration());
      tc::fuzz::check(std::isfinite(p.latDeg) && std::isfinite(p.lonDeg) && std::isfinite(p.altM) &&
                          std::isfinite(p.headingDeg) && std::isfinite(p.pitchDeg) && std::isfinite(p.rollDeg),
                      "an accepted flight samples to a non-finite pose");
    }
  });
}
