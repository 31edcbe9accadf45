#include "clipmap/StoreDirectory.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "clipmap/ColorLayer.h"
#include "clipmap/Manifest.h"
#include "geo/Error.h"

namespace tc::clipmap {

namespace fs = std::filesystem;

namespace {

/// The manifest of `dir` if it is a regular file that parses, else nullopt (and why in `why`).
std::optional<Manifest> readManifest(const std::string& dir, std::string& why) {
  const std::string mpath = dir + "/" + kManifestName;
  struct stat st {};
  if (::stat(mpath.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    why = std::string("has no ") + kManifestName;
    return std::nullopt;
  }
  std::ifstream f(mpath, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return Manifest::parse(mpath, ss.str());
  } catch (const Error& e) {
    why = std::string("its ") + kManifestName + " is not a terracast manifest";
    return std::nullopt;
  }
}

}  // namespace

bool sameCrs(const geo::Crs& a, const geo::Crs& b) {
  return a.sameAs(b);
}

bool isPartialPath(const std::string& path) {
  // A component "NAME.partial-PID" or "NAME.color-partial-PID" (NAME not empty, PID digits).
  auto isPartial = [](const std::string& c) {
    const size_t dash = c.rfind("partial-");
    if (dash == std::string::npos || dash + 8 == c.size()) return false;
    for (size_t i = dash + 8; i < c.size(); ++i)
      if (c[i] < '0' || c[i] > '9') return false;
    size_t dot = dash;
    if (dot >= 6 && c.compare(dot - 6, 6, "color-") == 0) dot -= 6;
    return dot >= 2 && c[dot - 1] == '.';
  };
  for (const fs::path& c : fs::path(path))
    if (isPartial(c.string())) return true;
  return false;
}

void requireReplaceableStore(const std::string& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0 && !S_ISDIR(st.st_mode) && !S_ISLNK(st.st_mode))
    throw fileError(dir,
                    "exists and is not a terracast store (not a directory); --force replaces only a store: "
                    "remove it yourself or choose another -o");
  std::string why;
  if (!readManifest(dir, why))
    throw fileError(dir, "is not a terracast store (" + why +
                             "); --force replaces only a store: remove it "
                             "yourself or choose another -o");
}

void checkColorLayersFit(const std::string& oldStore, const geo::Crs& crs) {
  std::string misfits;
  for (const std::string& name : listColorLayers(oldStore)) {
    std::string why;
    const std::optional<Manifest> m = readManifest(colorLayerDir(oldStore, name), why);
    if (m && !sameCrs(m->crs, crs)) misfits += (misfits.empty() ? "" : ", ") + name + " (" + m->crs.describe() + ")";
  }
  if (!misfits.empty())
    throw fileError(oldStore, "its colour layers " + misfits + " would not line up with heights in " + crs.describe() +
                                  "; move " + oldStore +
                                  "/color away (or build to another -o), then add them again with build --color");
}

void carryColorLayers(const std::string& oldStore, const std::string& newStore) {
  const fs::path from = fs::path(oldStore) / "color", to = fs::path(newStore) / "color";
  std::error_code ec;
  if (!fs::is_directory(from, ec)) return;
  fs::create_directories(to, ec);
  if (ec) throw fileError(to.string(), "cannot create: " + ec.message());
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path dst = to / fs::relative(it->path(), from);
    if (it->is_directory()) {
      fs::create_directory(dst, ec);
    } else if (it->is_regular_file()) {
      fs::create_hard_link(it->path(), dst, ec);
      if (ec) fs::copy_file(it->path(), dst, ec);
    }
    if (ec) throw fileError(dst.string(), "cannot keep the colour layer: " + ec.message());
  }
  if (ec) throw fileError(from.string(), "cannot read the colour layers: " + ec.message());
}

}  // namespace tc::clipmap
