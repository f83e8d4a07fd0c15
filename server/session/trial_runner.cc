#include "server/session/trial_runner.h"

#include <algorithm>

namespace safefall {

TrialRunner::TrialRunner(const TrialRunnerOptions& options, TrialStore* store)
    : options_(options), store_(store) {
  const int n = std::max(1, options_.worker_threads);
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { WorkerMain(); });
}

TrialRunner::~TrialRunner() { Stop(); }

void TrialRunner::Stop() {
  std::deque<Job> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    dropped.swap(queue_);
  }
  cv_.notify_all();
  for (Job& job : dropped) {
    job.done(nullptr, ApiError{"backend_unavailable", "the server is shutting down", ""});
  }
  for (std::thread& t : workers_) {
    if (t.joinable()) t.join();
  }
  workers_.clear();
}

bool TrialRunner::Submit(TrialRequest request, Done done) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || queue_.size() + running_ >= options_.max_pending) return false;
    queue_.push_back(Job{std::move(request), std::move(done)});
  }
  cv_.notify_one();
  return true;
}

std::size_t TrialRunner::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size() + running_;
}

void TrialRunner::WorkerMain() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      job = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    TrialResult result;
    ApiError error;
    std::shared_ptr<const TrialResult> stored;
    if (RunTrial(job.request, options_.model_dir, &result, &error)) {
      result.source = options_.source;
      stored = store_->Add(std::move(result));
    } else if (error.code.empty()) {
      error = ApiError{"bad_request", "the trial could not be run", ""};
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    job.done(std::move(stored), std::move(error));
  }
}

}  // namespace safefall
