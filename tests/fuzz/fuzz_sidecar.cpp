// The screenshot sidecar reader (render::parseSidecar, what readSidecar reads after its size
// check). An accepted sidecar writes back as JSON that reads to the same options.
#include <sstream>

#include "app/render/Sidecar.h"
#include "tests/fuzz/FuzzTarget.h"

TC_FUZZ_TARGET(sidecar) {
  if (size > (1u << 20)) return 0;  // readSidecar refuses larger files before parsing
  return tc::fuzz::guarded([&] {
    std::istringstream in(tc::fuzz::text(data, size));
    const tc::render::Sidecar s = tc::render::parseSidecar(in, "fuzz/shot.png.json");
    const nlohmann::json j = tc::render::optionsToJson(s.options);
    tc::render::RenderOptions again;
    tc::render::optionsFromJson(again, j, "fuzz/again: ");
    tc::fuzz::check(tc::render::optionsToJson(again) == j, "an accepted sidecar's options do not read back");
  });
}
