#pragma once
// Distributed evaluation for the gait tuner under Open MPI (Boost.MPI; an optional build feature,
// NOMO_WITH_MPI). Every rank runs the same nomo-gait-tune command line: rank 0 runs CMA-ES and hands
// out one candidate at a time to the idle ranks (and evaluates itself when none is idle); the others
// evaluate until told to stop. A rank that does not answer within the timeout is reported, never
// used again, and its candidate is re-dispatched, so a run never hangs silently on a lost worker.

#include <memory>
#include <string>
#include <vector>

#include "gait_tuner.h"

namespace nomo::tune {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  int rank() const;
  int size() const;

  // Rank 0: the evaluator to put into TunerOptions. `timeout_s`: how long one candidate may take.
  std::unique_ptr<GenerationEvaluator> MakeEvaluator(double timeout_s);
  // Other ranks: evaluate candidates (on a thread of their own, so the rank answers rank 0 even while
  // an evaluation hangs) until rank 0 says stop. False if an evaluation was still running then: its
  // thread is left behind, and the caller should end the process with std::_Exit once the session is
  // gone.
  bool ServeAsWorker(const Fitness& fitness);
  // Rank 0, at the end: tells every worker, lost ones too, to stop, and waits up to `answer_timeout_s`
  // for each to answer. Returns a line per rank (evaluations, lost or not, answered or not).
  std::vector<std::string> StopWorkers(double answer_timeout_s);
  bool any_lost() const;
  // After StopWorkers: some rank did not answer (its process is stuck as a whole), so MPI_Finalize
  // would wait for it for ever.
  bool any_unresponsive() const;
  // Rank 0, with its results written: ends every process of the job with `code` (MPI_Abort). Only for
  // an unresponsive rank: Open MPI 4.1.4's mpirun (Debian 12) now and then crashes in PMIx_server_finalize
  // or hangs while it tears down an aborted job.
  [[noreturn]] void Abort(int code);

  struct Impl;  // Boost.MPI stays out of this header

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::tune
