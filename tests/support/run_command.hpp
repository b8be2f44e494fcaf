#pragma once
// Runs a shell command line and collects what it prints and how it ended, for tests that drive
// the ctxmap binary (or cmake) the way a user's shell does.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ctxmap::testing {

struct CommandResult {
  int code = -1;          // the exit status; -1 when it did not exit (or could not start)
  bool signaled = false;  // it died of a signal
  std::string out;        // its stdout (the caller adds 2>&1 to have stderr too)
};

// `command` runs under /bin/sh (popen).
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.signaled = WIFSIGNALED(status);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace ctxmap::testing
