#pragma once
// SYNTHETIC city DSM, deterministic, generated row by row (no intermediate file): gentle terrain,
// a street grid of varied blocks, lots with buildings (flat and gabled roofs, 4-80 m), parks and
// street trees. Cells of 0.25-0.5 m on a UTM 32N grid. For scale tests only; every number
// reported from it is labelled synthetic.

#include <memory>
#include <string>

#include "layers/RasterSource.h"

namespace tc::layers {

struct CityParams {
  int64_t width = 83600, height = 105200;  ///< the paper's City 2
  double cellM = 0.25;
  uint32_t seed = 1;
  int threads = 0;  ///< 0 = all hardware threads
};

std::unique_ptr<RasterSource> makeSyntheticCity(const CityParams& p);

/// Height (m) of the synthetic city at local metres (x east, y south from the NW corner).
double syntheticCityHeight(double x, double y, uint32_t seed);

}  // namespace tc::layers
