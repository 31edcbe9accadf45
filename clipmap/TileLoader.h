#pragma once
// Worker threads that read and check tiles from a store. The render thread submits immutable
// requests and collects results by value; it never waits for the disk. Requests can be
// cancelled before they start; a result for a cancelled or superseded request is still
// returned (with its generation) and the owner drops it as stale.
//
// Two load models (issue 15). Threads: a result is returned as soon as a worker has read it, so
// which frame a tile arrives in depends on the disk, the page cache and the scheduler. Frames:
// a deterministic model for benchmarks: each poll() is a frame; it starts at most tilesPerFrame
// of the requests queued in earlier frames (lowest priority value first), and a request started
// so arrives latencyFrames frames after the frame it was made in (1: the next frame), in the
// order of the starts, poll() waiting for its read if the workers are behind. The same sequence of submit/cancel/poll
// calls then gives the same results in the same polls on every run, whatever the I/O does; the workers still read
// ahead.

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

/// How reads complete (see above); ClipmapConfig carries it.
struct LoadModel {
  bool frameLocked = false;  ///< false: Threads (real I/O); true: Frames
  int latencyFrames = 2;     ///< Frames: from the frame a request is made in to the one its result comes in (>= 1)
  int tilesPerFrame = 8;     ///< Frames: requests started per poll (>= 1)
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
  TileLoader(const Store& store, int workers, const LoadModel& model = {});
  ~TileLoader();  ///< cancels what is queued, joins the workers
  TileLoader(const TileLoader&) = delete;
  TileLoader& operator=(const TileLoader&) = delete;

  /// Any thread. Queues a request; the lowest priority value is read first.
  void submit(const TileRequest& r);
  /// Any thread. Removes a queued (not yet started) request; false if it was not queued.
  bool cancel(const TileKey& key);
  /// Any thread. Moves the finished results out (possibly none). Threads: never blocks on I/O.
  /// Frames: one frame of the model (starts, then returns the results due now, waiting for them).
  std::vector<TileResult> poll();
  /// Requests queued or being read.
  size_t pending() const;

 private:
  void run();
  TileResult read(const TileRequest& req) const;

  const Store& store_;
  const LoadModel model_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<TileRequest> queue_;  ///< kept sorted by priority (short: a few hundred at most)
  std::vector<TileResult> done_;
  size_t inFlight_ = 0;
  // Frames: the requests started and not yet returned, oldest first, each with the poll it is
  // due at and its result once a worker has it; work_ = started, not yet taken by a worker.
  struct Started {
    TileRequest req;
    uint64_t due = 0;
    bool ready = false;
    TileResult result;
  };
  std::deque<Started> started_;
  std::deque<size_t> work_;   ///< indices into started_ (offset by startedBase_)
  uint64_t startedBase_ = 0;  ///< the index of started_.front() in the run's sequence of starts
  uint64_t frame_ = 0;
  std::condition_variable readyCv_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace tc::clipmap
