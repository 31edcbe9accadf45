// The store manifest reader (clipmap::Manifest::parse). What it accepts must serialize and read
// back to the same text.
#include "clipmap/Manifest.h"
#include "tests/fuzz/FuzzTarget.h"

TC_FUZZ_TARGET(manifest) {
  using tc::clipmap::Manifest;
  return tc::fuzz::guarded([&] {
    const Manifest m = Manifest::parse("fuzz/manifest.txt", tc::fuzz::text(data, size));
    const std::string once = m.serialize();
    tc::fuzz::check(Manifest::parse("fuzz/manifest.txt", once).serialize() == once,
                    "an accepted manifest does not read back as written");
  });
}
