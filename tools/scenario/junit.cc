#include "scenario/junit.h"

#include <cstdio>

namespace nomo::scenario {

int ScenarioOutcome::passes() const {
  int n = 0;
  for (const RunResult& r : runs) n += r.passed ? 1 : 0;
  return n;
}

std::string EscapeXml(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          o += '?';
        } else {
          o += c;
        }
    }
  }
  return o;
}

namespace {
std::string Fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
}  // namespace

std::string JUnitXml(const std::string& suite, const std::vector<ScenarioOutcome>& outcomes) {
  int failures = 0, skipped = 0;
  double total = 0.0;
  for (const ScenarioOutcome& o : outcomes) {
    if (!o.skipped.empty()) {
      ++skipped;
    } else if (!o.passed()) {
      ++failures;
    }
    total += o.wall_s;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"nomo-scenario\" tests=\"" + std::to_string(outcomes.size()) + "\" failures=\"" + std::to_string(failures) +
       "\" skipped=\"" + std::to_string(skipped) + "\" time=\"" + Fixed(total) + "\">\n";
  x += "  <testsuite name=\"" + EscapeXml(suite) + "\" tests=\"" + std::to_string(outcomes.size()) + "\" failures=\"" + std::to_string(failures) +
       "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\" time=\"" + Fixed(total) + "\">\n";
  for (const ScenarioOutcome& o : outcomes) {
    x += "    <testcase classname=\"" + EscapeXml(suite) + "\" name=\"" + EscapeXml(o.name) + "\" file=\"" + EscapeXml(o.file) + "\" time=\"" +
         Fixed(o.wall_s) + "\">\n";
    std::string out;
    for (const RunResult& r : o.runs) {
      out += "seed " + std::to_string(r.seed) + ": " + (r.passed ? "pass" : "FAIL") + " (" + Fixed(r.scenario_s) + " s of play)";
      if (!r.error.empty()) out += ": " + r.error;
      out += "\n";
      for (const std::string& l : r.lines) out += "  " + l + "\n";
      if (!r.passed) out += "  kept for replay: " + r.out_dir + "\n";
    }
    if (!o.skipped.empty()) {
      x += "      <skipped message=\"" + EscapeXml(o.skipped) + "\"/>\n";
    } else if (!o.passed()) {
      x += "      <failure message=\"" + EscapeXml(std::to_string(o.passes()) + " of " + std::to_string(o.runs.size()) + " seeds passed, " +
                                             std::to_string(o.must_pass) + " needed") +
           "\" type=\"ScenarioFailed\">" + EscapeXml(out) + "</failure>\n";
    }
    x += "      <system-out>" + EscapeXml(out) + "</system-out>\n";
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace nomo::scenario
