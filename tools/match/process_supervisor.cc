#include "match/process_supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

namespace nomo::match {

const Child& ProcessSupervisor::Spawn(const std::vector<std::string>& argv, const std::string& log, Child child) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "nomo-match: cannot run %s\n", argv[0].c_str());
    _exit(127);
  }
  child.pid = pid;
  child.running = pid > 0;
  if (pid < 0) child.exit_code = 127;
  children_.push_back(std::move(child));
  return children_.back();
}

void ProcessSupervisor::Reap(double game_time_s) {
  for (Child& c : children_) {
    int st = 0;
    if (c.running && waitpid(c.pid, &st, WNOHANG) == c.pid) {
      c.running = false;
      c.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      c.signal = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
      c.exited_at_game_s = game_time_s;
    }
  }
}

void ProcessSupervisor::StopAll() {
  for (Child& c : children_) {
    if (c.running) kill(-c.pid, c.server ? SIGINT : SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + grace_;
  for (Child& c : children_) {
    while (c.running && std::chrono::steady_clock::now() < deadline) {
      int st = 0;
      if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
        c.running = false;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    if (c.running) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      c.running = false;
    }
  }
}

bool ProcessSupervisor::Signal(const std::string& name, int sig) {
  for (const Child& c : children_) {
    if (c.name == name && c.running) return kill(-c.pid, sig) == 0;
  }
  return false;
}

}  // namespace nomo::match
