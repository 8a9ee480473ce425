#include "experiments/process_pool.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace ft {
namespace {

int openOrThrow(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  return fd;
}

/// Async-signal-safe: between fork and exec.
void writeAll(int fd, const char* text) {
  for (std::size_t n = std::strlen(text); n > 0;) {
    const ssize_t w = ::write(fd, text, n);
    if (w <= 0) return;
    text += w;
    n -= static_cast<std::size_t>(w);
  }
}

sigset_t poolSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  return set;
}

}  // namespace

std::string ChildExit::describe() const {
  if (!signaled) return "exit status " + std::to_string(code);
  const char* abbrev = sigabbrev_np(code);
  return "signal " + std::to_string(code) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
}

ProcessPool::ProcessPool() {
  const sigset_t set = poolSignals();
  sigprocmask(SIG_BLOCK, &set, &previous_mask_);
}

ProcessPool::~ProcessPool() {
  // Only reached with children left when the caller is unwinding: stop them, leave no zombie.
  for (const Child& c : children_) ::kill(c.pid, SIGTERM);
  for (const Child& c : children_) {
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  sigprocmask(SIG_SETMASK, &previous_mask_, nullptr);
}

void ProcessPool::start(int id, const ChildCommand& command) {
  if (command.argv.empty()) throw std::logic_error("ProcessPool::start: empty argv");
  // Everything the child needs is built before fork: it only duplicates descriptors and execs.
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool overridden = false;
    for (const std::string& o : command.env_overrides) {
      overridden = overridden || o.compare(0, name.size() + 1, name + "=") == 0;
    }
    if (!overridden) env.push_back(entry);
  }
  env.insert(env.end(), command.env_overrides.begin(), command.env_overrides.end());
  std::vector<char*> argv, envp;
  for (const std::string& a : command.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  const auto started = std::chrono::steady_clock::now();
  if (forkChild(command) == 0) {
    ::execve(argv[0], argv.data(), envp.data());
    writeAll(2, "fieldtrack batch: cannot execute ");
    writeAll(2, argv[0]);
    writeAll(2, "\n");
    ::_exit(127);
  }
  children_.back().started = started;
  children_.back().id = id;
}

void ProcessPool::startForked(int id, const ChildCommand& command,
                              const std::function<int()>& body) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const auto started = std::chrono::steady_clock::now();
  if (forkChild(command) == 0) {
    for (const std::string& o : command.env_overrides) {
      const std::size_t eq = o.find('=');
      if (eq != std::string::npos) ::setenv(o.substr(0, eq).c_str(), o.c_str() + eq + 1, 1);
    }
    int code = 70;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fieldtrack batch: the run failed: %s\n", e.what());
    }
    std::cout.flush();
    std::fflush(nullptr);
    // _exit: the parent's destructors and atexit handlers are not the child's to run.
    ::_exit(code);
  }
  children_.back().started = started;
  children_.back().id = id;
}

pid_t ProcessPool::forkChild(const ChildCommand& command) {
  const int in = openOrThrow("/dev/null", O_RDONLY);
  const int out = openOrThrow(command.stdout_path, O_WRONLY | O_CREAT | O_TRUNC);
  const int err = openOrThrow(command.stderr_path, O_WRONLY | O_CREAT | O_TRUNC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child dies with its parent: a killed batch leaves no run writing into its directory.
    // Should the parent have died before the request took hold, the child is already orphaned
    // (its parent pid changed) and ends itself.
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
    sigprocmask(SIG_SETMASK, &previous_mask_, nullptr);
    if (::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(127);
    return 0;
  }
  const int fork_errno = errno;
  ::close(in);
  ::close(out);
  ::close(err);
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(fork_errno));
  children_.push_back({pid, 0, std::chrono::steady_clock::now()});
  return pid;
}

std::vector<ChildExit> ProcessPool::reap() {
  std::vector<ChildExit> ended;
  const auto now = std::chrono::steady_clock::now();
  for (auto it = children_.begin(); it != children_.end();) {
    int status = 0;
    const pid_t r = ::waitpid(it->pid, &status, WNOHANG);
    if (r != it->pid) {
      ++it;
      continue;
    }
    ChildExit e;
    e.id = it->id;
    e.signaled = WIFSIGNALED(status);
    e.code = e.signaled ? WTERMSIG(status) : WEXITSTATUS(status);
    e.wall_s = std::chrono::duration<double>(now - it->started).count();
    ended.push_back(e);
    it = children_.erase(it);
  }
  return ended;
}

void ProcessPool::takeSignals(std::chrono::milliseconds timeout) {
  const sigset_t set = poolSignals();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>(timeout.count() % 1000) * 1000000L;
  for (int sig; (sig = ::sigtimedwait(&set, nullptr, &ts)) > 0; ts = timespec{}) {
    if (sig == SIGINT || sig == SIGTERM) {
      stop_signal_ = sig;
      ++stop_count_;
    }
  }
}

std::vector<ChildExit> ProcessPool::wait(std::chrono::milliseconds timeout) {
  // Signals first: a child that a terminal's Ctrl-C killed is then reaped as stopped, since the
  // same signal reached this process before the child could die of it.
  takeSignals(std::chrono::milliseconds(0));
  std::vector<ChildExit> ended = reap();
  if (!ended.empty()) return ended;
  takeSignals(timeout);
  return reap();
}

void ProcessPool::signalAll(int signal) {
  for (const Child& c : children_) ::kill(c.pid, signal);
}

int availableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace ft
