#include "layers/X11Colours.h"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <string>

namespace tc::layers {

namespace {

struct Named {
  std::string_view name;  ///< lowercase, no spaces
  std::array<int, 3> rgb;
};

// Sorted by name (the generator sorts), for the binary search below.
constexpr Named kNames[] = {
#include "layers/X11Colours.inc"
};

}  // namespace

std::optional<std::array<int, 3>> x11Colour(std::string_view name) {
  std::string key;
  for (char ch : name)
    if (!std::isspace(static_cast<unsigned char>(ch))) key += char(std::tolower(static_cast<unsigned char>(ch)));
  const auto it = std::lower_bound(std::begin(kNames), std::end(kNames), key,
                                   [](const Named& n, const std::string& k) { return n.name < k; });
  if (it == std::end(kNames) || it->name != key) return std::nullopt;
  return it->rgb;
}

}  // namespace tc::layers
