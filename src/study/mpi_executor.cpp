// The MPI executor (see executor.hpp). Only the main thread of each rank calls MPI
// (MPI_THREAD_FUNNELED); runs execute on each rank's LocalExecutor threads.
// Messages (all from or to rank 0):
//   kHello   worker → 0   int: runs the worker executes at once
//   kTask    0 → worker   RunSpec as JSON
//   kResult  worker → 0   RunRecord as JSON
//   kStop    0 → worker   empty: the study is over
//   kAbort   0 → worker   empty: the study stops (an error, or Ctrl-C on rank 0): interrupt
//                         the runs in flight now (they report "interrupted"), not hours later
//   kCancel  0 → worker   a run id as text: stop that run alone (study.early_verdict); it
//                         reports "interrupted"
#include <mpi.h>

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "study/executor.hpp"

namespace sedonset {

namespace {

enum Tag : int { kHello = 1, kTask = 2, kResult = 3, kStop = 4, kAbort = 5, kCancel = 6 };

bool g_mpi_initialised = false;

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(int from, int tag, int* source = nullptr) {
  MPI_Status st;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source) *source = st.MPI_SOURCE;
  return s;
}

bool message_waiting(int from, int tag) {
  int flag = 0;
  MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
  return flag != 0;
}

class MpiExecutor final : public Executor {
 public:
  MpiExecutor(int jobs, const std::atomic<bool>* interrupt, int size)
      : interrupt_(interrupt), local_(jobs, interrupt), free_(size, 0) {
    free_[0] = jobs;
    for (int r = 1; r < size; ++r) {  // every worker says how many runs it takes at once
      int slots = 0;
      MPI_Recv(&slots, 1, MPI_INT, r, kHello, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      free_[static_cast<std::size_t>(r)] = slots;
      total_ += slots;
    }
    total_ += jobs;
  }
  ~MpiExecutor() override {
    for (std::size_t r = 1; r < free_.size(); ++r) send_text("", static_cast<int>(r), kStop);
  }

  void submit(RunSpec spec) override {
    queue_.push_back(std::move(spec));
    ++submitted_;
    dispatch();
  }

  std::vector<RunRecord> collect(double seconds) override {
    std::vector<RunRecord> out;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (;;) {
      // Rank 0's own runs see the interrupt directly; the other ranks are told once.
      if (interrupt_ && interrupt_->load() && !abort_sent_) {
        for (std::size_t r = 1; r < free_.size(); ++r) send_text("", static_cast<int>(r), kAbort);
        abort_sent_ = true;
      }
      while (message_waiting(MPI_ANY_SOURCE, kResult)) {
        int from = 0;
        out.push_back(record_from_json(receive_text(MPI_ANY_SOURCE, kResult, &from)));
        ++free_[static_cast<std::size_t>(from)];
        rank_of_.erase(out.back().id);
      }
      for (RunRecord& r : local_.collect(0.0)) {
        rank_of_.erase(r.id);
        out.push_back(std::move(r));
        ++free_[0];
      }
      dispatch();
      if (!out.empty() || std::chrono::steady_clock::now() >= until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    collected_ += out.size();
    return out;
  }

  std::size_t in_flight() const override { return submitted_ - collected_; }
  /// Only runs still queued on rank 0 can be taken back: a run handed to a rank (rank 0's
  /// own slots included) has started.
  std::vector<std::size_t> withdraw(const std::vector<std::size_t>& ids) override {
    std::vector<std::size_t> gone = withdraw_from(queue_, ids);
    submitted_ -= gone.size();
    return gone;
  }
  void cancel(const std::vector<std::size_t>& ids) override {
    for (std::size_t id : ids) {
      const auto it = rank_of_.find(id);
      if (it == rank_of_.end()) continue;  // queued (withdraw it) or already back
      if (it->second == 0)
        local_.cancel({id});
      else
        send_text(std::to_string(id), it->second, kCancel);
    }
  }
  int slots() const override { return total_; }
  std::string describe() const override { return fmt::format("{} MPI ranks, {} runs at once", free_.size(), total_); }

 private:
  /// Hands queued runs to ranks with free slots; other ranks before rank 0, whose main
  /// thread also has to serve the messages.
  void dispatch() {
    while (!queue_.empty()) {
      std::size_t to = free_.size();
      for (std::size_t r = 1; r < free_.size() && to == free_.size(); ++r)
        if (free_[r] > 0) to = r;
      if (to == free_.size() && free_[0] > 0) to = 0;
      if (to == free_.size()) return;
      --free_[to];
      rank_of_[queue_.front().id] = static_cast<int>(to);
      if (to == 0) {
        local_.submit(std::move(queue_.front()));
      } else {
        send_text(to_json(queue_.front()), static_cast<int>(to), kTask);
      }
      queue_.pop_front();
    }
  }

  const std::atomic<bool>* interrupt_;
  bool abort_sent_ = false;
  LocalExecutor local_;
  std::vector<int> free_;
  int total_ = 0;
  std::deque<RunSpec> queue_;
  std::map<std::size_t, int> rank_of_;  ///< id → the rank running it, for cancel()
  std::size_t submitted_ = 0, collected_ = 0;
};

/// A rank other than 0: runs what it is sent until told to stop. Its runs stop at their
/// next check when this rank is interrupted (a signal) or rank 0 says abort.
void worker_loop(int jobs, const std::atomic<bool>* interrupt) {
  std::atomic<bool> abort{false};
  LocalExecutor local(jobs, &abort);
  MPI_Send(&jobs, 1, MPI_INT, 0, kHello, MPI_COMM_WORLD);
  for (;;) {
    // Cancels first: one sent for a run that finished meanwhile must not be left unread
    // when kStop follows it.
    while (message_waiting(0, kCancel)) local.cancel({std::stoul(receive_text(0, kCancel))});
    if (interrupt && interrupt->load()) abort.store(true);
    if (message_waiting(0, kAbort)) {
      receive_text(0, kAbort);
      abort.store(true);
    }
    if (message_waiting(0, kStop)) {
      receive_text(0, kStop);
      abort.store(true);  // nothing should be running; if anything is, it stops now
      return;
    }
    bool busy = false;
    while (message_waiting(0, kTask)) {
      local.submit(spec_from_json(receive_text(0, kTask)));
      busy = true;
    }
    for (const RunRecord& r : local.collect(busy ? 0.0 : 0.005)) send_text(to_json(r), 0, kResult);
  }
}

}  // namespace

bool mpi_available() { return true; }

ExecutorChoice make_executor(int jobs, const std::atomic<bool>* interrupt) {
  if (!launched_under_mpi()) return {std::make_unique<LocalExecutor>(jobs, interrupt), true};
  if (!g_mpi_initialised) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    g_mpi_initialised = true;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return {std::make_unique<LocalExecutor>(jobs, interrupt), true};
  if (rank != 0) {
    worker_loop(jobs, interrupt);
    return {nullptr, false};
  }
  return {std::make_unique<MpiExecutor>(jobs, interrupt, size), true};
}

void finish_mpi() {
  if (g_mpi_initialised) {
    MPI_Finalize();
    g_mpi_initialised = false;
  }
}

}  // namespace sedonset
