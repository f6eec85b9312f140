#pragma once
// The processes of a match (the server, the agents, team start scripts), each in its own process
// group with its output in a log file, dying with the supervisor (PDEATHSIG); reaped without
// blocking and stopped together: SIGINT for a server (rcssserver3d ignores SIGTERM), SIGTERM for
// the rest, SIGKILL for what is still there after the grace time.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace nomo::match {

struct Child {
  pid_t pid = -1;
  std::string name;  // "sim", "server", "left 3", "right team"
  std::string side;  // "left"/"right" for agents and team commands
  int unum = 0;      // 0 for the server and team commands
  bool server = false;
  bool running = true;
  int exit_code = 0;
  int signal = 0;
  double exited_at_game_s = -1.0;
};

class ProcessSupervisor {
 public:
  explicit ProcessSupervisor(std::chrono::milliseconds grace = std::chrono::seconds(5)) : grace_(grace) {}
  ~ProcessSupervisor() { StopAll(); }
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  // fork + exec `argv` with stdout and stderr to `log`; returns the child as recorded.
  const Child& Spawn(const std::vector<std::string>& argv, const std::string& log, Child child);
  // Records which children have exited since, at `game_time_s`.
  void Reap(double game_time_s);
  void StopAll();
  // Sends `sig` to the running child named `name` (its process group); false when there is none.
  bool Signal(const std::string& name, int sig);
  const std::vector<Child>& children() const { return children_; }

 private:
  std::chrono::milliseconds grace_;
  std::vector<Child> children_;
};

}  // namespace nomo::match
