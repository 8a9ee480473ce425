#include "experiments/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace ft {
namespace {

std::string holderText() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  char when[64] = "";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return "pid " + std::to_string(static_cast<long>(getpid())) + " on " + host + " since " + when;
}

/// The holder recorded in the lock file, or "" when it records none.
std::string recordedHolder(int fd) {
  char buf[512];
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  std::string text(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& path, Mode mode, const std::string& what) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open the lock file " + path + ": " + std::strerror(errno));
  }
  const int op = (mode == Mode::kExclusive ? LOCK_EX : LOCK_SH) | LOCK_NB;
  while (::flock(fd_, op) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    const std::string holder = recordedHolder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) {
      throw std::runtime_error("cannot lock " + path + ": " + std::strerror(error));
    }
    throw DirectoryLockError(what + " is in use by another fieldtrack batch (" +
                             (holder.empty() ? std::string("holder unknown") : holder) + ", lock " +
                             path + "): wait for it to end, or use another --out");
  }
  // Only an exclusive holder records itself: shared holders would overwrite each other.
  if (mode == Mode::kExclusive) {
    const std::string text = holderText() + "\n";
    if (::ftruncate(fd_, 0) == 0) {
      const ssize_t ignored = ::pwrite(fd_, text.data(), text.size(), 0);
      (void)ignored;  // the record only improves a refusal's message
    }
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

}  // namespace ft
