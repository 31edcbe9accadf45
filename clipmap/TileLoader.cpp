#include "clipmap/TileLoader.h"

#include <algorithm>

namespace tc::clipmap {

TileLoader::TileLoader(const Store& store, int workers) : store_(store) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { run(); });
}

TileLoader::~TileLoader() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void TileLoader::submit(const TileRequest& r) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto at = std::upper_bound(queue_.begin(), queue_.end(), r.priority,
                                     [](double p, const TileRequest& q) { return p < q.priority; });
    queue_.insert(at, r);
  }
  cv_.notify_one();
}

bool TileLoader::cancel(const TileKey& key) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = std::find_if(queue_.begin(), queue_.end(), [&](const TileRequest& q) { return q.key == key; });
  if (it == queue_.end()) return false;
  queue_.erase(it);
  return true;
}

std::vector<TileResult> TileLoader::poll() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<TileResult> out;
  out.swap(done_);
  return out;
}

size_t TileLoader::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size() + inFlight_;
}

void TileLoader::run() {
  const Manifest& m = store_.manifest();
  for (;;) {
    TileRequest req;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      req = queue_.front();
      queue_.pop_front();
      ++inFlight_;
    }
    // The read and the CRC check happen outside the lock: this is the slow part.
    TileResult res;
    res.key = req.key;
    res.generation = req.generation;
    res.texels = std::make_shared<std::vector<float>>(size_t(m.tileW) * size_t(m.tileH));
    const auto [l, tx, ty] = req.key;
    res.status = store_.readTile(l, tx, ty, res.texels->data());
    if (res.status != TileStatus::Ok) res.texels.reset();
    {
      std::lock_guard<std::mutex> lock(mu_);
      --inFlight_;
      done_.push_back(std::move(res));
    }
  }
}

}  // namespace tc::clipmap
