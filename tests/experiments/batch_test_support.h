#pragma once
// Helpers of the batch tests that drive the `fieldtrack` executable: running it, files, and the
// comparison of two batches' outputs with their one wall-clock quantity, realtime_factor, and the
// version string set aside.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ft::testing {

struct CommandResult {
  int exit_code;       ///< -1 when killed by a signal
  std::string output;  ///< stdout and stderr together
};

/// Runs `command` through /bin/sh, its stderr joined to its stdout.
CommandResult shell(const std::string& command);
/// Runs FIELDTRACK_EXE with `args` (a shell word list).
CommandResult fieldtrack(const std::string& args);

/// Starts FIELDTRACK_EXE with `args` (split at spaces) in the background, its output in
/// `log_path`; returns its pid. With own_group, it leads a process group of its own (pid), as a
/// terminal's foreground job does, so kill(-pid, SIGINT) is what Ctrl-C sends.
pid_t startFieldtrack(const std::string& args, const std::string& log_path,
                      bool own_group = false);
/// Waits up to `timeout_s` for `pid`, then kills it (SIGKILL); returns its wait status.
int waitFor(pid_t pid, double timeout_s);

/// A fresh, empty directory under the test temp dir.
std::filesystem::path freshDir(const std::string& name);
std::string readFile(const std::filesystem::path& path);
/// Writes an executable shell script.
void writeScript(const std::filesystem::path& path, const std::string& body);

/// Runs whose summary.json exists in the batch directory `dir`.
int completeRuns(const std::filesystem::path& dir);

/// batch.csv without its realtime_factor column.
std::string csvWithoutRealtimeFactor(const std::string& csv);
/// batch_summary.json re-dumped without fieldtrack_version and every realtime_factor entry.
std::string summaryWithoutTimings(const std::string& json);

}  // namespace ft::testing
