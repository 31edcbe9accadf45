#pragma once
// Builds a tile store from a height source, out of core: the source is read once in bands of
// tileH rows and each level keeps one band of tile rows in memory, so peak memory is about
// 2 * width * tileH * 4 bytes whatever the height of the input (§3.2: parent = max of its 2x2
// children, nodata never wins). The store appears atomically: it is built in DIR.partial-PID
// and renamed into place only after every tile and the manifest are on disk.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "clipmap/Codec.h"

#include "layers/RasterSource.h"

namespace tc::clipmap {

struct BuildOptions {
  int tileSize = 512;  ///< n = m; even, 16..8192
  /// Each tile encoded (`--codec`): raw float32 at its index, or zstd of its byte planes at the
  /// end of its level file (Codec.h), decoded by the loader's workers.
  Codec codec = Codec::Raw;
  /// lerc: each level-0 sample within this many metres of the source's (0: lossless). Coarser
  /// levels are the max of their decoded children lifted by up to 2x this, so every level still
  /// bounds the levels below it (the max-pyramid walk stays conservative).
  double maxError = 0;
  int zstdLevel = kDefaultZstdLevel;  ///< zstd: its compression level, 1..19
  bool force = false;  ///< replace an existing store at the destination
  /// What the heights are measured from (`--vertical`); unset: what the source says.
  std::optional<geo::HeightDatum> heightDatum;
  /// Called after each band of level-0 rows with (rows done, rows total). May be empty.
  std::function<void(int64_t, int64_t)> progress;
  /// Polled between bands; when it becomes true the build stops, removes its partial output
  /// and throws tc::Error("... interrupted").
  const std::atomic<bool>* cancel = nullptr;
  /// Called with the working directory once the heights (and, with force, the colour layers kept
  /// from the old store) are in it, before it is published; may add to it (a new colour layer).
  std::function<void(const std::string& tmp)> beforePublish;
};

struct BuildStats {
  int levels = 0;
  int64_t tiles = 0;
  uint64_t bytes = 0;     ///< on disk
  uint64_t rawBytes = 0;  ///< what the tiles and manifest take raw (bytes / rawBytes: the codec's ratio)
  double hMinM = 0, hMaxM = 0;
  double maxErrorM = 0;  ///< lerc: the largest |decoded - source| over level 0 (measured)
};

/// Throws tc::Error naming the file for bad input or I/O failure; leaves nothing at outDir then.
/// With force, outDir must be a store (anything else is refused, untouched); its colour layers
/// are kept if they are in the new heights' CRS, else the build is refused before it starts.
BuildStats buildStore(layers::RasterSource& source, const std::string& outDir, const BuildOptions& options = {});

/// Moves a finished directory `tmp` to `outDir` (replacing an existing one when `replace`),
/// removing `tmp` on failure; tc::Error naming outDir if it cannot.
void publishDirectory(const std::string& tmp, const std::string& outDir, bool replace);

/// The atomic build every store uses: refuses an existing outDir without `force` (and, with it,
/// one that is not a store: requireReplaceableStore), runs `build`
/// into a fresh OUTDIR.partial-PID, removes it if `build` throws, else publishes it in place.
BuildStats buildAtomically(const std::string& outDir, bool force,
                           const std::function<BuildStats(const std::string& tmp)>& build);

/// One 2x2 max reduction of rows [0, childRows) of a child band (childW wide) into parent rows
/// (ceil(childRows/2) rows, ceil(childW/2) wide). NaN never wins; four NaNs give NaN.
void reduceMax2x2(const float* child, int64_t childW, int64_t childRows, float* parent);

}  // namespace tc::clipmap
