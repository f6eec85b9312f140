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
  // Other ranks: evaluate candidates until rank 0 says stop.
  void ServeAsWorker(const Fitness& fitness);
  // Rank 0, at the end: stop every worker. Returns a line per rank (evaluations, lost or not).
  std::vector<std::string> StopWorkers();
  bool any_lost() const;

  struct Impl;  // Boost.MPI stays out of this header

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::tune
