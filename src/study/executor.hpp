// Where a study's runs execute. A study submits RunSpecs and collects RunRecords in
// whatever order they finish; it never depends on that order (its decisions wait for
// the members 0 … j − 1 that fix a level's verdict, levels.hpp), so results are the same
// for any number of workers.
//   LocalExecutor   J worker threads in this process (--jobs J).
//   MPI             under `mpirun -np P`: rank 0 runs the study and hands runs out one at
//                   a time to whichever rank has a free slot (dynamic load balancing: runs
//                   near Θc take far longer than the others); every rank, rank 0 included,
//                   runs J of them at once. Other ranks only execute (mpi_worker_main).
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "study/run_task.hpp"

namespace sedonset {

class Executor {
 public:
  virtual ~Executor() = default;
  virtual void submit(RunSpec spec) = 0;
  /// Records finished since the last call; waits up to `seconds` for the first one.
  virtual std::vector<RunRecord> collect(double seconds) = 0;
  /// Runs submitted and not yet collected.
  virtual std::size_t in_flight() const = 0;
  /// Takes back the runs with these ids that no worker has started (they will never
  /// be collected); returns their ids. Runs already started are left alone (cancel()).
  virtual std::vector<std::size_t> withdraw(const std::vector<std::size_t>& ids) = 0;
  /// Asks the started runs with these ids to stop at their next check: they come back
  /// from collect() as interrupted (not a result), each with a checkpoint to resume from.
  virtual void cancel(const std::vector<std::size_t>& ids) = 0;
  /// Runs that execute at the same time.
  virtual int slots() const = 0;
  virtual std::string describe() const = 0;
};

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(int jobs, const std::atomic<bool>* interrupt);
  ~LocalExecutor() override;
  void submit(RunSpec spec) override;
  std::vector<RunRecord> collect(double seconds) override;
  std::size_t in_flight() const override;
  std::vector<std::size_t> withdraw(const std::vector<std::size_t>& ids) override;
  void cancel(const std::vector<std::size_t>& ids) override;
  int slots() const override { return static_cast<int>(threads_.size()); }
  std::string describe() const override;

 private:
  void work();

  const std::atomic<bool>* interrupt_;
  mutable std::mutex mutex_;
  std::condition_variable wake_workers_, wake_collector_;
  std::deque<RunSpec> queue_;
  std::vector<RunRecord> done_;
  std::map<std::size_t, std::atomic<bool>*> running_;  ///< id → the cancel flag of a started run
  std::size_t submitted_ = 0, collected_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/// Removes from `queue` the specs whose id is in `ids`; returns the removed ids.
inline std::vector<std::size_t> withdraw_from(std::deque<RunSpec>& queue, const std::vector<std::size_t>& ids) {
  std::vector<std::size_t> gone;
  auto named = [&](const RunSpec& s) { return std::find(ids.begin(), ids.end(), s.id) != ids.end(); };
  for (const RunSpec& s : queue)
    if (named(s)) gone.push_back(s.id);
  queue.erase(std::remove_if(queue.begin(), queue.end(), named), queue.end());
  return gone;
}

/// True when this process was started by mpirun/srun with more than one rank.
bool launched_under_mpi();
/// True when this binary was built with MPI support.
bool mpi_available();

/// Under MPI: initialises MPI (once). Rank 0 gets an executor over every rank and true;
/// every other rank runs runs until rank 0 is done, then returns false. Without MPI (or
/// one rank): a LocalExecutor and true. `jobs` is the number of runs per rank at once.
struct ExecutorChoice {
  std::unique_ptr<Executor> executor;
  bool is_root = true;
};
ExecutorChoice make_executor(int jobs, const std::atomic<bool>* interrupt);

/// Finalises MPI if it was initialised (call once, at exit).
void finish_mpi();

}  // namespace sedonset
