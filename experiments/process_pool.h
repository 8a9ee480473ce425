#pragma once
// Child processes for a batch (docs/design.md, section 10): each run is fork + exec of a command,
// with its stdout and stderr in files, so a crash costs that run only. The pool holds SIGINT,
// SIGTERM and SIGCHLD blocked for its lifetime and takes them synchronously (sigtimedwait): a stop
// signal is recorded for the caller, who forwards it to the children and waits for them, and no
// signal is lost between two waits. The children start with the signal mask the process had before.
//
// Every child is started with PR_SET_PDEATHSIG = SIGKILL: when the batch process dies, however it
// dies, its children die too and write nothing more.
//
// Fork happens in a process that holds no thread pool and no GL context (the batch parent never
// runs a simulation); between fork and exec the child makes only async-signal-safe calls.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <string>
#include <vector>

namespace ft {

/// What to start.
struct ChildCommand {
  std::vector<std::string> argv;  ///< argv[0] is the program's path (no PATH search)
  /// NAME=VALUE entries that replace or extend the parent's environment.
  std::vector<std::string> env_overrides;
  std::string stdout_path, stderr_path;  ///< truncated, created 0644
};

/// How a child ended.
struct ChildExit {
  int id = 0;             ///< the caller's id given to start()
  bool signaled = false;  ///< killed by a signal (then `code` is the signal number)
  int code = 0;           ///< exit status, or the signal number
  double wall_s = 0.0;
  /// "exit status 2", "signal 11 (SIGSEGV)".
  std::string describe() const;
};

class ProcessPool {
 public:
  ProcessPool();
  ~ProcessPool();
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  /// Forks and execs `command`; `id` names it in its ChildExit. Throws std::runtime_error where
  /// the output files cannot be opened or fork fails; a failing exec is the child's exit 127,
  /// its reason in its stderr file.
  void start(int id, const ChildCommand& command);

  /// Forks a child that runs `body` and exits with its value, without exec: it starts with this
  /// process's libraries already loaded and relocated, which is most of a short child's start-up.
  /// `command`'s files become its stdout and stderr and its env_overrides are set (setenv);
  /// argv is not used. Only for a caller with one thread whose state `body` may use as it is;
  /// stdio is flushed before the fork so that nothing buffered is written twice.
  void startForked(int id, const ChildCommand& command, const std::function<int()>& body);

  /// Waits until a child ends, a stop signal arrives or `timeout` passes; returns the children
  /// that ended (possibly none).
  std::vector<ChildExit> wait(std::chrono::milliseconds timeout);

  /// Children started and not yet reaped.
  std::size_t running() const { return children_.size(); }
  /// The last SIGINT or SIGTERM received (0 = none), and how many were received.
  int stopSignal() const { return stop_signal_; }
  int stopCount() const { return stop_count_; }
  /// Sends `signal` to every running child.
  void signalAll(int signal);

 private:
  struct Child {
    pid_t pid;
    int id;
    std::chrono::steady_clock::time_point started;
  };
  /// Opens the command's files and forks; in the child (0 returned) they are fds 0-2, the mask is
  /// the previous one and the child dies with its parent. Throws where a file or fork fails.
  pid_t forkChild(const ChildCommand& command);
  std::vector<ChildExit> reap();
  /// Takes the pending signals, waiting up to `timeout` for the first one.
  void takeSignals(std::chrono::milliseconds timeout);

  sigset_t previous_mask_;
  std::vector<Child> children_;
  int stop_signal_ = 0;
  int stop_count_ = 0;
};

/// The CPUs this process may run on (its affinity mask, as Slurm and taskset set it).
int availableCpus();

}  // namespace ft
