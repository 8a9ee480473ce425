#include "engine/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <utility>

namespace ft {
namespace {

/// Tells apart the temporary files of one process's writes to the same path.
std::atomic<unsigned long> temporary_counter{0};

[[noreturn]] void failWrite(const std::string& path, const std::string& tmp, const char* step,
                            int error) {
  unlink(tmp.c_str());
  throw std::runtime_error("cannot write " + path + ": " + step + " " + tmp + ": " +
                           std::strerror(error));
}

/// Writes `text` whole into a new temporary file beside `path`; returns its name.
std::string writeTemporary(const std::string& path, const std::string& text) {
  const std::string tmp = temporaryPath(path);
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    throw std::runtime_error("cannot write " + path + ": creating " + tmp + ": " +
                             std::strerror(error));
  }
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      close(fd);
      failWrite(path, tmp, "writing", error);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // Some file systems (NFS) report a full disk only when the file is closed.
  if (close(fd) != 0) failWrite(path, tmp, "closing", errno);
  return tmp;
}

}  // namespace

std::string temporaryPath(const std::string& path, const std::string& suffix) {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  return path + ".tmp." + host + "." + std::to_string(static_cast<long>(getpid())) + "." +
         std::to_string(temporary_counter.fetch_add(1)) + suffix;
}

bool isTemporaryName(const std::string& filename) {
  // NAME.tmp.HOST.PID.N, then an optional ".EXT"; HOST may hold dots itself.
  static const std::regex form(R"(.+\.tmp\..+\.[0-9]+\.[0-9]+(\.[A-Za-z0-9]+)?)");
  return std::regex_match(filename, form);
}

int removeTemporaryFiles(const std::string& dir) {
  int removed = 0;
  for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file() || !isTemporaryName(e.path().filename().string())) continue;
    std::error_code ignored;  // gone already is as good as removed
    if (std::filesystem::remove(e.path(), ignored)) ++removed;
  }
  return removed;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = writeTemporary(path, text);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) failWrite(path, tmp, "renaming", errno);
}

PendingFile::PendingFile(std::string path, const std::string& text)
    : path_(std::move(path)), tmp_(writeTemporary(path_, text)) {}

PendingFile::~PendingFile() {
  if (!tmp_.empty()) unlink(tmp_.c_str());
}

void PendingFile::commit() {
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string tmp = tmp_;
    tmp_.clear();
    failWrite(path_, tmp, "renaming", errno);
  }
  tmp_.clear();
}

bool writeFileIfAbsent(const std::string& path, const std::string& text) {
  const std::string tmp = writeTemporary(path, text);
  if (::link(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    if (error != EEXIST) failWrite(path, tmp, "linking", error);
    unlink(tmp.c_str());
    return false;
  }
  unlink(tmp.c_str());
  return true;
}

std::string readFileText(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path + ": cannot open the file: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int error = errno;
  std::fclose(f);
  if (failed) throw std::runtime_error(path + ": cannot read the file: " + std::strerror(error));
  return text;
}

nlohmann::ordered_json readJsonFile(const std::string& path) {
  const std::string text = readFileText(path);
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace ft
