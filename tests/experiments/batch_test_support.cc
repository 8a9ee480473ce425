#include "batch_test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace ft::testing {

namespace fs = std::filesystem;

CommandResult shell(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

CommandResult fieldtrack(const std::string& args) {
  return shell(std::string(FIELDTRACK_EXE) + " " + args);
}

pid_t startFieldtrack(const std::string& args, const std::string& log_path, bool own_group) {
  std::vector<std::string> words = {FIELDTRACK_EXE};
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (own_group && setpgid(0, 0) != 0) _exit(125);
    std::FILE* log = std::freopen(log_path.c_str(), "w", stdout);
    if (log == nullptr || dup2(fileno(stdout), 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Also from this side, so that the group exists before the caller can signal it.
  if (own_group && pid > 0) setpgid(pid, pid);
  return pid;
}

int waitFor(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "pid " << pid << " still runs after " << timeout_s << " s: killed";
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status;
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void writeScript(const fs::path& path, const std::string& body) {
  std::ofstream(path) << "#!/bin/sh\n" << body;
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
}

int completeRuns(const fs::path& dir) {
  int n = 0;
  if (!fs::is_directory(dir / "runs")) return 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "runs")) {
    n += fs::exists(e.path() / "summary.json") ? 1 : 0;
  }
  return n;
}

std::string csvWithoutRealtimeFactor(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  long column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (column < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "realtime_factor") column = static_cast<long>(i);
      }
      EXPECT_GE(column, 0) << "no realtime_factor column";
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (static_cast<long>(i) != column) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

std::string summaryWithoutTimings(const std::string& json) {
  nlohmann::json j = nlohmann::json::parse(json);
  j.erase("fieldtrack_version");
  for (auto& a : j["alternatives"]) a["metrics"].erase("realtime_factor");
  for (auto& p : j["paired"]) p["metrics"].erase("realtime_factor");
  return j.dump(1);
}

}  // namespace ft::testing
