// Starts a program with a signal already pending, as if it had been sent while the program was being
// exec'd: the signal is blocked, sent, and kept across exec (pending signals survive exec, and the shell
// that execs the program keeps the mask). The program's own handler (runtime/stop_signals.h) unblocks it
// and so sees it before its first tick, which makes the stop tick exact and the tests deterministic.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace ganglion::test_support {

// Runs `sh -c "exec COMMAND"` with `signal` pending; the exit code, or -1 when the process did not exit
// (a signal killed it).
inline int run_with_pending_signal(const std::string& command, int signal) {
  const std::string script = "exec " + command;
  const pid_t child = fork();
  if (child == 0) {
    sigset_t blocked;
    sigemptyset(&blocked);
    sigaddset(&blocked, signal);
    sigprocmask(SIG_BLOCK, &blocked, nullptr);
    kill(getpid(), signal);
    execl("/bin/sh", "sh", "-c", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace ganglion::test_support
