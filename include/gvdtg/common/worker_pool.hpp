// SPDX-License-Identifier: BSD-3-Clause
// A fixed set of worker threads that runs the iterations of one loop at a time.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gvdtg {

/// `threads` - 1 persistent workers plus the calling thread run forEach()'s iterations in chunks
/// taken from a shared counter. Which thread runs which iteration is not fixed, so the body must
/// give the same result wherever it runs (no shared mutable state other than per-worker slots).
/// threads <= 1 runs the loop on the calling thread, with no workers.
class WorkerPool {
 public:
  explicit WorkerPool(int threads = 1);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Number of threads forEach() uses (the caller included), >= 1.
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(i, worker) for every i in [0, n), worker in [0, size()); returns when all are
  /// done. Chunks of `chunk` consecutive iterations. Not reentrant; an exception thrown by the
  /// body is rethrown here (the first one; the other iterations still run).
  void forEach(std::size_t n, std::size_t chunk, const std::function<void(std::size_t, int)>& body);

 private:
  void workerLoop(int worker);
  void runChunks(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::size_t generation_ = 0;  // incremented per forEach(); workers wait for a new one
  bool stop_ = false;
  int busy_ = 0;  // workers still in the current forEach()
  // The current loop (valid while busy_ > 0 or the caller runs chunks).
  const std::function<void(std::size_t, int)>* body_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1, next_ = 0;  // next_ guarded by mutex_
  std::exception_ptr error_;
};

}  // namespace gvdtg
