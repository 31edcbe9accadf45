#pragma once
// Worker threads that read and check tiles from a store. The render thread submits immutable
// requests and collects results by value; it never waits for the disk. Requests can be
// cancelled before they start; a result for a cancelled or superseded request is still
// returned (with its generation) and the owner drops it as stale.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "clipmap/Residency.h"
#include "clipmap/Store.h"

namespace tc::clipmap {

struct TileRequest {
  TileKey key;
  uint64_t generation = 0;  ///< the owner's request id, echoed in the result
  double priority = 0;      ///< smaller first (coarse levels, near the clip centre)
};

struct TileResult {
  TileKey key;
  uint64_t generation = 0;
  TileStatus status = TileStatus::Ok;
  std::shared_ptr<std::vector<float>> texels;  ///< tileW * tileH floats when status is Ok
};

class TileLoader {
 public:
  /// Starts `workers` threads (>= 1) reading from store, which must outlive the loader.
  TileLoader(const Store& store, int workers);
  ~TileLoader();  ///< cancels what is queued, joins the workers
  TileLoader(const TileLoader&) = delete;
  TileLoader& operator=(const TileLoader&) = delete;

  /// Any thread. Queues a request; the lowest priority value is read first.
  void submit(const TileRequest& r);
  /// Any thread. Removes a queued (not yet started) request; false if it was not queued.
  bool cancel(const TileKey& key);
  /// Any thread. Moves the finished results out (possibly none); never blocks on I/O.
  std::vector<TileResult> poll();
  /// Requests queued or being read.
  size_t pending() const;

 private:
  void run();

  const Store& store_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<TileRequest> queue_;  ///< kept sorted by priority (short: a few hundred at most)
  std::vector<TileResult> done_;
  size_t inFlight_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace tc::clipmap
