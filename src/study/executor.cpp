#include "study/executor.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

namespace sedonset {

LocalExecutor::LocalExecutor(int jobs, const std::atomic<bool>* interrupt) : interrupt_(interrupt) {
  for (int k = 0; k < std::max(1, jobs); ++k) threads_.emplace_back([this] { work(); });
}

LocalExecutor::~LocalExecutor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_workers_.notify_all();
  for (auto& t : threads_) t.join();
}

void LocalExecutor::submit(RunSpec spec) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(spec));
    ++submitted_;
  }
  wake_workers_.notify_one();
}

std::vector<RunRecord> LocalExecutor::collect(double seconds) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_collector_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return !done_.empty(); });
  std::vector<RunRecord> out;
  out.swap(done_);
  collected_ += out.size();
  return out;
}

std::size_t LocalExecutor::in_flight() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return submitted_ - collected_;
}

std::vector<std::size_t> LocalExecutor::withdraw(const std::vector<std::size_t>& ids) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> gone = withdraw_from(queue_, ids);
  submitted_ -= gone.size();
  return gone;
}

void LocalExecutor::cancel(const std::vector<std::size_t>& ids) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t id : ids)
    if (auto it = running_.find(id); it != running_.end()) it->second->store(true);
}

std::string LocalExecutor::describe() const {
  return fmt::format("{} worker thread{}", slots(), slots() == 1 ? "" : "s");
}

void LocalExecutor::work() {
  for (;;) {
    RunSpec spec;
    std::atomic<bool> cancelled{false};  // cancel(): this run only
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_workers_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, nothing left
      spec = std::move(queue_.front());
      queue_.pop_front();
      running_[spec.id] = &cancelled;  // in the same lock: a run is always queued or running
    }
    RunRecord r = perform_run(spec, interrupt_, &cancelled);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_.erase(spec.id);
      done_.push_back(std::move(r));
    }
    wake_collector_.notify_one();
  }
}

bool launched_under_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    const char* v = std::getenv(var);
    if (v && std::atoi(v) > 1) return true;
  }
  return false;
}

}  // namespace sedonset
