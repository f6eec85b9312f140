#include "mpi_evaluator.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <boost/mpi/collectives.hpp>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <boost/mpi/nonblocking.hpp>

namespace nomo::tune {

namespace mpi = boost::mpi;

namespace {

constexpr int kInjectedHangS = 600;  // for good, next to the test's --mpi-timeout 2
constexpr int kTagWork = 1;
constexpr int kTagResult = 2;
constexpr int kTagStop = 3;
constexpr int kTagStopped = 4;
using Clock = std::chrono::steady_clock;
constexpr double kStopAnswerAnnounceS = 1.0;  // a rank that answers at all answers the stop within ms
constexpr auto kPollPause = std::chrono::microseconds(200);  // between polls for messages; an evaluation takes ~0.1 s
}  // namespace

struct MpiSession::Impl {
  // Funneled: a worker evaluates on a second thread, and only the main thread calls MPI.
  Impl(int& argc, char**& argv) : env(argc, argv, mpi::threading::funneled) {}
  mpi::environment env;
  mpi::communicator world;
  std::vector<long> evaluated;  // per rank
  std::vector<bool> lost;
  std::vector<bool> unresponsive;  // gave no answer to StopWorkers
};

class MpiEvaluator final : public GenerationEvaluator {
 public:
  MpiEvaluator(MpiSession::Impl& s, double timeout_s) : s_(s), timeout_(timeout_s) {
    s_.evaluated.assign(static_cast<std::size_t>(s_.world.size()), 0);
    s_.lost.assign(static_cast<std::size_t>(s_.world.size()), false);
  }

  std::vector<double> Evaluate(const Eigen::MatrixXd& X, std::uint64_t noise_round, const Fitness& fitness) override {
    const int n = static_cast<int>(X.cols());
    const int dim = static_cast<int>(X.rows());
    std::vector<double> out(static_cast<std::size_t>(n), 0.0);
    std::deque<int> pending;
    for (int k = 0; k < n; ++k) pending.push_back(k);
    int done = 0;
    struct Busy {
      int index = -1;
      Clock::time_point since;
      mpi::request request;
      double reply[2] = {0, 0};  // index, fitness
    };
    std::vector<std::optional<Busy>> busy(static_cast<std::size_t>(s_.world.size()));
    // A work message: candidate index, noise round, the candidate's coordinates (doubles hold both
    // integers exactly).
    std::vector<double> message(static_cast<std::size_t>(dim) + 2);
    message[1] = static_cast<double>(noise_round);
    ++generation_;
    while (done < n) {
      // Hand out work to idle, live workers.
      for (int r = 1; r < s_.world.size() && !pending.empty(); ++r) {
        auto& b = busy[static_cast<std::size_t>(r)];
        if (b || s_.lost[static_cast<std::size_t>(r)]) continue;
        const int k = pending.front();
        pending.pop_front();
        message[0] = k;
        for (int i = 0; i < dim; ++i) message[static_cast<std::size_t>(i) + 2] = X(i, k);
        s_.world.send(r, kTagWork, message.data(), dim + 2);
        b.emplace();
        b->index = k;
        b->since = Clock::now();
        b->request = s_.world.irecv(r, kTagResult, b->reply, 2);
      }
      // Collect answers; give up on silent ranks.
      bool progressed = false;
      for (int r = 1; r < s_.world.size(); ++r) {
        auto& b = busy[static_cast<std::size_t>(r)];
        if (!b) continue;
        if (b->request.test()) {
          out[static_cast<std::size_t>(b->reply[0])] = b->reply[1];
          ++s_.evaluated[static_cast<std::size_t>(r)];
          ++done;
          b.reset();
          progressed = true;
        } else if (std::chrono::duration<double>(Clock::now() - b->since).count() > timeout_) {
          std::fprintf(stderr, "\nnomo-gait-tune: MPI rank %d gave no answer for candidate %d of generation %d within %.0f s: "
                               "lost, the candidate goes to another rank\n", r, b->index, generation_, timeout_);
          s_.lost[static_cast<std::size_t>(r)] = true;
          pending.push_back(b->index);
          b->request.cancel();
          b.reset();
        }
      }
      // Nobody idle (or no live worker at all): rank 0 evaluates one itself.
      if (!pending.empty()) {
        bool idle_worker = false;
        for (int r = 1; r < s_.world.size(); ++r) {
          idle_worker |= !busy[static_cast<std::size_t>(r)] && !s_.lost[static_cast<std::size_t>(r)];
        }
        if (!idle_worker) {
          const int k = pending.front();
          pending.pop_front();
          out[static_cast<std::size_t>(k)] = fitness(X.col(k), noise_round);
          ++s_.evaluated[0];
          ++done;
          progressed = true;
        }
      }
      if (!progressed) std::this_thread::sleep_for(kPollPause);
    }
    return out;
  }

 private:
  MpiSession::Impl& s_;
  double timeout_;
  int generation_ = 0;
};

MpiSession::MpiSession(int& argc, char**& argv) : impl_(std::make_unique<Impl>(argc, argv)) {}
MpiSession::~MpiSession() = default;
int MpiSession::rank() const { return impl_->world.rank(); }
int MpiSession::size() const { return impl_->world.size(); }

std::unique_ptr<GenerationEvaluator> MpiSession::MakeEvaluator(double timeout_s) {
  return std::make_unique<MpiEvaluator>(*impl_, timeout_s);
}

namespace {

// A worker's evaluations run on their own thread, so the rank's main thread always answers rank 0,
// even while an evaluation hangs. Shared through a shared_ptr: a hung evaluation's thread is left
// behind (detached) when the rank stops, and must not outlive what it uses.
struct EvaluationSlot {
  explicit EvaluationSlot(Fitness f) : fitness(std::move(f)) {}
  Fitness fitness;
  std::mutex m;
  std::condition_variable cv;
  std::vector<double> job;            // candidate index, noise round, coordinates; empty = none
  std::optional<std::array<double, 2>> result;  // index, fitness
  bool quit = false;
};

void RunEvaluations(const std::shared_ptr<EvaluationSlot>& slot, bool hang_on_first) {
  while (true) {
    std::vector<double> job;
    {
      std::unique_lock lock(slot->m);
      slot->cv.wait(lock, [&] { return slot->quit || !slot->job.empty(); });
      if (slot->quit) return;
      job.swap(slot->job);
    }
    if (hang_on_first) {
      hang_on_first = false;
      std::this_thread::sleep_for(std::chrono::seconds(kInjectedHangS));
    }
    Eigen::VectorXd x(static_cast<Eigen::Index>(job.size()) - 2);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = job[static_cast<std::size_t>(i) + 2];
    const double f = slot->fitness(x, static_cast<std::uint64_t>(job[1]));
    std::lock_guard lock(slot->m);
    slot->result = std::array<double, 2>{job[0], f};
  }
}

// Fault injection: the whole process stops answering, as on a dead machine.
[[noreturn]] void FreezeForGood() {
  std::this_thread::sleep_for(std::chrono::seconds(kInjectedHangS));
  std::_Exit(1);
}

}  // namespace

bool MpiSession::ServeAsWorker(const Fitness& fitness) {
  // Fault injection for the tests (tests/tools/gait_tune_mpi_test.sh): HANG_RANK's first evaluation
  // hangs, as a simulation stuck for good would; FREEZE_RANK stops as a whole on its first candidate,
  // as a process on a dead machine would; FREEZE_AT_STOP_RANK does so only when told to stop, after
  // all its results are in (so it is never marked lost).
  const char* hang = std::getenv("NOMO_MPI_TEST_HANG_RANK");
  const char* freeze = std::getenv("NOMO_MPI_TEST_FREEZE_RANK");
  const char* freeze_at_stop = std::getenv("NOMO_MPI_TEST_FREEZE_AT_STOP_RANK");
  auto slot = std::make_shared<EvaluationSlot>(fitness);
  std::thread evaluations(RunEvaluations, slot, hang && std::atoi(hang) == rank());
  bool busy = false;
  while (true) {
    if (busy) {
      std::unique_lock lock(slot->m);
      if (slot->result) {
        const std::array<double, 2> reply = *slot->result;
        slot->result.reset();
        busy = false;
        lock.unlock();
        impl_->world.send(0, kTagResult, reply.data(), 2);
      }
    }
    const boost::optional<mpi::status> st = impl_->world.iprobe(0, mpi::any_tag);
    if (!st) {
      std::this_thread::sleep_for(kPollPause);
      continue;
    }
    if (st->tag() == kTagWork) {
      std::vector<double> message(static_cast<std::size_t>(st->count<double>().value_or(0)));
      impl_->world.recv(0, kTagWork, message.data(), static_cast<int>(message.size()));
      if (message.size() < 2 || busy) break;  // not what rank 0 sends: leave (rank 0 reports the rank)
      if (freeze && std::atoi(freeze) == rank()) FreezeForGood();
      std::lock_guard lock(slot->m);
      slot->job = std::move(message);
      busy = true;
      slot->cv.notify_one();
    } else {
      int dummy = 0;
      impl_->world.recv(0, st->tag(), dummy);
      if (freeze_at_stop && std::atoi(freeze_at_stop) == rank()) FreezeForGood();
      impl_->world.send(0, kTagStopped, 0);
      break;
    }
  }
  bool running = false;  // an evaluation is under way (a job not yet taken is dropped by `quit`)
  {
    std::lock_guard lock(slot->m);
    slot->quit = true;
    running = busy && slot->job.empty() && !slot->result;
  }
  slot->cv.notify_one();
  if (running) {
    evaluations.detach();  // still evaluating (rank 0 has given up on it): left to the process's exit
    return false;
  }
  evaluations.join();
  return true;
}

std::vector<std::string> MpiSession::StopWorkers(double answer_timeout_s) {
  std::vector<std::string> lines;
  const auto n = static_cast<std::size_t>(size());
  if (impl_->evaluated.empty()) impl_->evaluated.assign(n, 0);
  if (impl_->lost.empty()) impl_->lost.assign(n, false);
  // Every rank, lost ones too, is told to stop and answers; a late result from a lost rank comes
  // before its answer (messages between two ranks keep their order) and is dropped.
  for (int r = 1; r < size(); ++r) impl_->world.send(r, kTagStop, 0);
  std::vector<bool> answered(n, false);
  answered[0] = true;
  const Clock::time_point since = Clock::now();
  auto all_answered = [&] { return std::all_of(answered.begin(), answered.end(), [](bool a) { return a; }); };
  bool announced = false;
  while (!all_answered() && std::chrono::duration<double>(Clock::now() - since).count() < answer_timeout_s) {
    if (!announced && std::chrono::duration<double>(Clock::now() - since).count() > kStopAnswerAnnounceS) {
      std::fprintf(stderr, "nomo-gait-tune: the run is over; waiting up to %.0f s (--mpi-timeout) for every rank to answer the stop\n",
                   answer_timeout_s);
      announced = true;
    }
    bool got = false;
    for (int r = 1; r < size(); ++r) {
      if (answered[static_cast<std::size_t>(r)]) continue;
      const boost::optional<mpi::status> st = impl_->world.iprobe(r, mpi::any_tag);
      if (!st) continue;
      got = true;
      if (st->tag() == kTagResult) {
        double late[2];
        impl_->world.recv(r, kTagResult, late, 2);
      } else {
        int dummy = 0;
        impl_->world.recv(r, st->tag(), dummy);
        answered[static_cast<std::size_t>(r)] = true;
      }
    }
    if (!got) std::this_thread::sleep_for(kPollPause);
  }
  impl_->unresponsive.assign(n, false);
  for (std::size_t r = 0; r < n; ++r) {
    impl_->unresponsive[r] = !answered[r];
    lines.push_back("rank " + std::to_string(r) + ": " + std::to_string(impl_->evaluated[r]) + " evaluations" +
                    (impl_->lost[r] ? " (lost)" : "") + (answered[r] ? "" : ", no answer to stop"));
  }
  return lines;
}

bool MpiSession::any_unresponsive() const {
  return std::find(impl_->unresponsive.begin(), impl_->unresponsive.end(), true) != impl_->unresponsive.end();
}

void MpiSession::Abort(int code) {
  impl_->world.abort(code);
  std::_Exit(code);  // MPI_Abort does not return; this only satisfies [[noreturn]]
}

bool MpiSession::any_lost() const {
  for (bool l : impl_->lost) {
    if (l) return true;
  }
  return false;
}

}  // namespace nomo::tune
