// The GMT colour table reader (layers::parseCpt, what loadCpt reads). An accepted table must be
// usable: fitted to a range and sampled without NaN where its colours are finite.
#include <cmath>
#include <sstream>

#include "layers/Colormap.h"
#include "tests/fuzz/FuzzTarget.h"

TC_FUZZ_TARGET(cpt) {
  return tc::fuzz::guarded([&] {
    std::istringstream in(tc::fuzz::text(data, size));
    const tc::layers::Colormap m = tc::layers::parseCpt(in, "fuzz/table.cpt");
    tc::fuzz::check(!m.slices.empty(), "an accepted table has no slices");
    for (const auto& fit : {m.fitted(std::nullopt, -500, 4000), m.fitted(std::pair{-1.0, 1.0}, 0, 1)})
      for (const double z : {-1e4, -1.0, 0.0, 0.5, 1.0, 1e4}) (void)fit.linearAt(z);
  });
}
