// The batch directory's lock: a second holder is refused with the first one named, shared holders
// (shards) coexist, and the lock of a process that died is free again.
#include "experiments/directory_lock.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace ft {
namespace {

namespace fs = std::filesystem;

std::string lockPath(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("directory_lock_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return (dir / "batch.lock").string();
}

/// The message of the DirectoryLockError that taking `path` in `mode` throws ("" for none).
std::string refusal(const std::string& path, DirectoryLock::Mode mode) {
  try {
    const DirectoryLock lock(path, mode, "the batch directory D");
  } catch (const DirectoryLockError& e) {
    return e.what();
  }
  return "";
}

TEST(DirectoryLock, ASecondExclusiveHolderIsRefusedNamingTheFirst) {
  const std::string path = lockPath("second");
  const DirectoryLock first(path, DirectoryLock::Mode::kExclusive, "the batch directory D");
  const std::string e = refusal(path, DirectoryLock::Mode::kExclusive);
  EXPECT_NE(e.find("the batch directory D is in use by another fieldtrack batch (pid " +
                   std::to_string(getpid()) + " on "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("use another --out"), std::string::npos) << e;
  EXPECT_NE(refusal(path, DirectoryLock::Mode::kShared), "");
}

TEST(DirectoryLock, SharedHoldersCoexistAndKeepAnExclusiveOneOut) {
  const std::string path = lockPath("shared");
  const DirectoryLock a(path, DirectoryLock::Mode::kShared, "D");
  EXPECT_EQ(refusal(path, DirectoryLock::Mode::kShared), "");
  EXPECT_NE(refusal(path, DirectoryLock::Mode::kExclusive), "");
}

TEST(DirectoryLock, TheLockOfADeadProcessIsStaleAndTaken) {
  const std::string path = lockPath("stale");
  const pid_t child = fork();
  if (child == 0) {
    const DirectoryLock lock(path, DirectoryLock::Mode::kExclusive, "D");
    _exit(0);  // dies holding the lock: the file stays, the lock goes
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(refusal(path, DirectoryLock::Mode::kExclusive), "");
}

TEST(DirectoryLock, ReleasedWhenTheHolderEnds) {
  const std::string path = lockPath("released");
  { const DirectoryLock lock(path, DirectoryLock::Mode::kExclusive, "D"); }
  EXPECT_EQ(refusal(path, DirectoryLock::Mode::kExclusive), "");
}

}  // namespace
}  // namespace ft
