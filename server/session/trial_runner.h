// Runs headless push trials (RunTrial, server/sim) on its own worker threads — never on the live
// loop thread or the I/O thread — and stores each result in the TrialStore.
//
// Reads: TrialRequests from Submit (any thread). Writes: results into the TrialStore and to the
// caller's callback (called on a worker thread). Params: TrialRunnerOptions.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/common/build_paths.h"
#include "server/session/trial_store.h"
#include "server/sim/simulation.h"

namespace safefall {

struct TrialRunnerOptions {
  std::string model_dir = DefaultModelDir();
  int worker_threads = 1;
  std::size_t max_pending = 8;  // queued + running; beyond it Submit refuses (conflict)
  std::string source = "api";   // TrialResult::source of the stored results
};

class TrialRunner {
 public:
  // On success `result` is the stored result (with its id); on failure `error` is filled.
  using Done = std::function<void(std::shared_ptr<const TrialResult> result, ApiError error)>;

  TrialRunner(const TrialRunnerOptions& options, TrialStore* store);
  ~TrialRunner();  // finishes the running trials, drops the queued ones (their Done gets an error)
  TrialRunner(const TrialRunner&) = delete;
  TrialRunner& operator=(const TrialRunner&) = delete;

  // Queues a trial. Returns false (and calls nothing) if the queue is full or stopping.
  [[nodiscard]] bool Submit(TrialRequest request, Done done);
  std::size_t pending() const;
  void Stop();

 private:
  struct Job {
    TrialRequest request;
    Done done;
  };
  void WorkerMain();

  const TrialRunnerOptions options_;
  TrialStore* const store_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace safefall
