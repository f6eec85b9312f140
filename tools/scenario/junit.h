#pragma once
// The outcome of a scenario run as JUnit XML, the format CI systems read: a testsuite per engine,
// a testcase per scenario (its seeds in system-out), a failure when fewer seeds passed than it needs,
// skipped when the engine cannot play it.

#include <string>
#include <vector>

#include "scenario/run.h"

namespace nomo::scenario {

struct ScenarioOutcome {
  std::string name;
  std::string file;
  int seeds = 0;      // asked for
  int must_pass = 0;
  std::vector<RunResult> runs;  // those run (a settled scenario runs no more)
  std::string skipped;          // why the engine did not play it ("": played)
  double wall_s = 0.0;
  int passes() const;
  bool passed() const { return skipped.empty() && passes() >= must_pass; }
};

std::string EscapeXml(const std::string& s);
std::string JUnitXml(const std::string& suite, const std::vector<ScenarioOutcome>& outcomes);

}  // namespace nomo::scenario
