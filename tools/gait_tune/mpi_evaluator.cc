#include "mpi_evaluator.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <optional>
#include <thread>

#include <boost/mpi/collectives.hpp>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <boost/mpi/nonblocking.hpp>

namespace nomo::tune {

namespace mpi = boost::mpi;

namespace {

constexpr int kInjectedHangS = 20;  // far beyond the test's --mpi-timeout 2
constexpr int kTagWork = 1;
constexpr int kTagResult = 2;
constexpr int kTagStop = 3;
using Clock = std::chrono::steady_clock;
}  // namespace

struct MpiSession::Impl {
  Impl(int& argc, char**& argv) : env(argc, argv) {}
  mpi::environment env;
  mpi::communicator world;
  std::vector<long> evaluated;  // per rank
  std::vector<bool> lost;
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
      if (!progressed) std::this_thread::sleep_for(std::chrono::microseconds(200));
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

void MpiSession::ServeAsWorker(const Fitness& fitness) {
  std::vector<double> message(256);
  // Fault injection for the tests (tests/tools/gait_tune_mpi_test.sh): this rank hangs on its first
  // candidate, as a worker on a dead machine would, and leaves after kInjectedHangS. Hanging for good
  // left mpirun (Open MPI 4.1) stuck now and then while it tore the job down after rank 0's exit.
  const char* hang = std::getenv("NOMO_MPI_TEST_HANG_RANK");
  const bool hang_here = hang && std::atoi(hang) == rank();
  while (true) {
    const mpi::status st = impl_->world.probe(0, mpi::any_tag);
    if (st.tag() == kTagStop) {
      int dummy = 0;
      impl_->world.recv(0, kTagStop, dummy);
      return;
    }
    const int count = st.count<double>().value_or(0);
    if (count < 2) return;
    if (static_cast<std::size_t>(count) > message.size()) message.resize(static_cast<std::size_t>(count));
    impl_->world.recv(0, kTagWork, message.data(), count);
    if (hang_here) {
      std::this_thread::sleep_for(std::chrono::seconds(kInjectedHangS));
      std::_Exit(1);
    }
    Eigen::VectorXd x(count - 2);
    for (int i = 0; i + 2 < count; ++i) x[i] = message[static_cast<std::size_t>(i) + 2];
    const double reply[2] = {message[0], fitness(x, static_cast<std::uint64_t>(message[1]))};
    impl_->world.send(0, kTagResult, reply, 2);
  }
}

std::vector<std::string> MpiSession::StopWorkers() {
  std::vector<std::string> lines;
  if (impl_->evaluated.empty()) impl_->evaluated.assign(static_cast<std::size_t>(size()), 0);
  if (impl_->lost.empty()) impl_->lost.assign(static_cast<std::size_t>(size()), false);
  for (int r = 0; r < size(); ++r) {
    if (r > 0 && !impl_->lost[static_cast<std::size_t>(r)]) impl_->world.send(r, kTagStop, 0);
    lines.push_back("rank " + std::to_string(r) + ": " + std::to_string(impl_->evaluated[static_cast<std::size_t>(r)]) +
                    " evaluations" + (impl_->lost[static_cast<std::size_t>(r)] ? " (lost)" : ""));
  }
  return lines;
}

bool MpiSession::any_lost() const {
  for (bool l : impl_->lost) {
    if (l) return true;
  }
  return false;
}

}  // namespace nomo::tune
