#pragma once
// A lock on a batch directory (docs/design.md, section 10), so that two batches never write into
// one directory at once: an advisory flock(2) on a lock file inside it. The kernel drops the lock
// when its holder dies, however it dies, so a lock file left by a killed batch is stale by
// construction and the next batch takes it; flock works across the hosts of an NFS mount (Linux
// emulates it with a POSIX record lock there), so shards on several machines see each other.
//
// A batch holds DIR/batch.lock exclusively; a shard holds it shared (shards of one batch run side
// by side) and DIR/shards/I-of-N.lock exclusively. The lock file records the holder (pid, host,
// start time) so that a refusal names it.

#include <stdexcept>
#include <string>

namespace ft {

/// The directory is held by another batch; what() names the holder and what to do.
class DirectoryLockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DirectoryLock {
 public:
  enum class Mode { kExclusive, kShared };

  /// Takes the lock on the file `path` (created if missing) without waiting. `what` describes the
  /// directory in the refusal ("the batch directory D").
  /// @throws DirectoryLockError when another process holds it in a conflicting mode, naming the
  ///         holder recorded in the file; std::runtime_error when the file cannot be opened.
  DirectoryLock(const std::string& path, Mode mode, const std::string& what);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace ft
