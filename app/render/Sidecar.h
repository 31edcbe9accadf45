#pragma once
// The JSON sidecar of a viewer screenshot: the store (absolute path), the camera and every render
// option (the options model's JSON face), from which `terracast render --from-json` reproduces
// the same image from any working directory.

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

#include "app/render/RenderOptions.h"
#include "geo/Camera.h"

namespace tc::render {

struct Sidecar {
  std::string store;  ///< absolute
  std::vector<std::string> more;  ///< several stores cast together (StoreStack): those after `store`, absolute
  geo::CameraPose pose;
  RenderOptions options;  ///< image size and field of view included
};

/// Every JSON-scoped option, keyed by OptionSpec::jsonKey(): numbers, booleans, strings.
nlohmann::json optionsToJson(const RenderOptions& o);
/// Sets the options an object names (others keep their defaults). A wrong type, a bad value or an
/// unknown key throws the options model's one-line error prefixed by `context` ("FILE: ").
void optionsFromJson(RenderOptions& o, const nlohmann::json& obj, const std::string& context);

/// Written atomically (temporary name, then rename); tc::Error naming the file on failure.
void writeSidecar(const std::string& path, const std::string& store, const geo::CameraPose& pose,
                  const RenderOptions& options);
/// Several stores: "store" is the first, "more_stores" the others.
void writeSidecar(const std::string& path, const std::vector<std::string>& stores, const geo::CameraPose& pose,
                  const RenderOptions& options);
/// tc::Error "PATH: problem" for a missing file, malformed JSON, a missing camera field or a bad option.
Sidecar readSidecar(const std::string& path);
/// readSidecar's parser on an open stream (at most 1 MiB is the caller's check); `path` names it.
Sidecar parseSidecar(std::istream& in, const std::string& path);

}  // namespace tc::render
