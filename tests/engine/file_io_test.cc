// Atomic whole-file writes (a full disk is an error naming the file and the reason, and leaves the
// old file and no temporary behind) and JSON files read with their name in every error.
#include "engine/file_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace ft {
namespace {

namespace fs = std::filesystem;

std::string contentsOf(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A fresh, empty directory for one test.
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("file_io_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entriesIn(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

/// The message of the std::runtime_error `f` throws; fails the test if it throws nothing.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a std::runtime_error";
  return "";
}

/// errorOf(f) under a 1000-byte file-size limit: write() then fails exactly as on a full disk.
template <class F>
std::string errorUnderFileSizeLimit(F f) {
  rlimit saved{};
  if (getrlimit(RLIMIT_FSIZE, &saved) != 0) ADD_FAILURE() << "getrlimit";
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 1000;
  if (setrlimit(RLIMIT_FSIZE, &small) != 0) ADD_FAILURE() << "setrlimit";
  const std::string e = errorOf(f);
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  return e;
}

TEST(WriteFileAtomically, ReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = freshDir("replace");
  const std::string path = (dir / "summary.json").string();
  writeFileAtomically(path, "old\n");
  writeFileAtomically(path, "new text\n");
  EXPECT_EQ(contentsOf(path), "new text\n");
  EXPECT_EQ(entriesIn(dir), 1u);
}

TEST(WriteFileAtomically, ConcurrentWritersEachLeaveAWholeFile) {
  const fs::path dir = freshDir("concurrent");
  const std::string path = (dir / "manifest.json").string();
  const std::string a(100000, 'a'), b(100000, 'b');
  std::vector<std::thread> writers;
  for (const std::string* text : {&a, &b, &a, &b}) {
    writers.emplace_back([&path, text] {
      for (int i = 0; i < 20; ++i) writeFileAtomically(path, *text);
    });
  }
  for (std::thread& t : writers) t.join();
  const std::string found = contentsOf(path);
  EXPECT_TRUE(found == a || found == b) << "a torn file of " << found.size() << " bytes";
  EXPECT_EQ(entriesIn(dir), 1u);
}

// A file-size limit makes write() fail exactly as a full disk does, without needing one.
TEST(WriteFileAtomically, AFailedWriteNamesTheFileAndTheReasonAndKeepsTheOldFile) {
  const fs::path dir = freshDir("full");
  const std::string path = (dir / "samples.csv").string();
  writeFileAtomically(path, "old\n");
  const std::string e =
      errorUnderFileSizeLimit([&] { writeFileAtomically(path, std::string(5000, 'x')); });
  EXPECT_NE(e.find("cannot write " + path), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(EFBIG)), std::string::npos) << e;
  EXPECT_EQ(contentsOf(path), "old\n");
  EXPECT_EQ(entriesIn(dir), 1u);
}

// A real full disk: a 64 KiB tmpfs (mounting one needs CAP_SYS_ADMIN; skipped without it).
TEST(WriteFileAtomically, AFullDiskSaysNoSpaceLeftAndKeepsThePreviousFile) {
  const fs::path mount = freshDir("tmpfs");
  const std::string command = "mount -t tmpfs -o size=64k tmpfs " + mount.string() + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  const std::string path = (mount / "samples.csv").string();
  writeFileAtomically(path, "old\n");
  const std::string e = errorOf([&] { writeFileAtomically(path, std::string(1 << 20, 'x')); });
  const std::string old = contentsOf(path);
  const std::size_t entries = entriesIn(mount);
  EXPECT_EQ(std::system(("umount " + mount.string()).c_str()), 0);
  EXPECT_NE(e.find("cannot write " + path), std::string::npos) << e;
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  EXPECT_EQ(old, "old\n");
  EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
}

// The run directory's pattern: every file written before any is renamed, so a failure in the
// second leaves the first one's previous content too.
TEST(PendingFile, AFailureBeforeTheCommitsLeavesEveryPreviousFile) {
  const fs::path dir = freshDir("pending");
  const std::string a = (dir / "samples.csv").string(), b = (dir / "summary.json").string();
  writeFileAtomically(a, "old a\n");
  writeFileAtomically(b, "old b\n");
  const std::string e = errorUnderFileSizeLimit([&] {
    PendingFile first(a, "new a\n");
    PendingFile second(b, std::string(5000, 'x'));
    first.commit();
    second.commit();
  });
  EXPECT_NE(e.find("cannot write " + b), std::string::npos) << e;
  EXPECT_EQ(contentsOf(a), "old a\n");
  EXPECT_EQ(contentsOf(b), "old b\n");
  EXPECT_EQ(entriesIn(dir), 2u) << "a temporary file was left behind";
  {
    PendingFile first(a, "new a\n");
    first.commit();
  }
  EXPECT_EQ(contentsOf(a), "new a\n");
}

TEST(WriteFileIfAbsent, OnlyTheFirstWriterCreatesTheFile) {
  const fs::path dir = freshDir("absent");
  const std::string path = (dir / "batch_manifest.json").string();
  EXPECT_TRUE(writeFileIfAbsent(path, "first\n"));
  EXPECT_FALSE(writeFileIfAbsent(path, "second\n"));
  EXPECT_EQ(contentsOf(path), "first\n");
  EXPECT_EQ(entriesIn(dir), 1u);
}

TEST(TemporaryPath, EveryCallNamesAnotherFileAndKeepsTheSuffix) {
  const std::string a = temporaryPath("/d/video.mp4", ".mp4"),
                    b = temporaryPath("/d/video.mp4", ".mp4");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.rfind("/d/video.mp4.tmp.", 0), 0u) << a;
  EXPECT_EQ(a.substr(a.size() - 4), ".mp4") << a;
}

TEST(RemoveTemporaryFiles, RemovesTheTemporariesOfUncommittedWritesAndKeepsEveryOtherFile) {
  const fs::path dir = freshDir("leftovers");
  const char* kept[] = {"summary.json", "samples.csv", "notes.tmp", "a.tmp.b", "x.tmp.host.12"};
  for (const char* name : kept) {
    writeFileAtomically((dir / name).string(), "kept\n");
  }
  // What a writer killed between writing and committing leaves: its temporary files.
  const std::string left[] = {temporaryPath((dir / "samples.csv").string()),
                              temporaryPath((dir / "video.mp4").string(), ".mp4"),
                              (dir / "timing.csv.tmp.node-1.cluster.org.4711.3").string()};
  for (const std::string& path : left) {
    std::ofstream(path) << "part";
    EXPECT_TRUE(isTemporaryName(fs::path(path).filename().string())) << path;
  }
  fs::create_directories(temporaryPath((dir / "frames").string()));  // a folder is not touched

  EXPECT_EQ(removeTemporaryFiles(dir.string()), 3);
  for (const std::string& path : left) EXPECT_FALSE(fs::exists(path)) << path;
  EXPECT_EQ(entriesIn(dir), 6u);
  for (const char* name : kept) {
    EXPECT_FALSE(isTemporaryName(name)) << name;
    EXPECT_EQ(contentsOf(dir / name), "kept\n") << name;
  }
  EXPECT_EQ(removeTemporaryFiles(dir.string()), 0);
}

TEST(WriteFileAtomically, AMissingDirectoryNamesTheFileAndTheReason) {
  const std::string path = (freshDir("nodir") / "no" / "summary.json").string();
  const std::string e = errorOf([&] { writeFileAtomically(path, "x"); });
  EXPECT_NE(e.find("cannot write " + path), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(ENOENT)), std::string::npos) << e;
}

TEST(ReadFileText, ReadsTheWholeFile) {
  const std::string path = (freshDir("text") / "a.txt").string();
  const std::string text = std::string(200000, 'x') + "\nlast line";
  writeFileAtomically(path, text);
  EXPECT_EQ(readFileText(path), text);
}

TEST(ReadJsonFile, ReadsObjectsKeepingKeyOrder) {
  const std::string path = (freshDir("read") / "a.json").string();
  writeFileAtomically(path, R"({"z": 1, "a": [true, null], "m": "text"})");
  const nlohmann::ordered_json j = readJsonFile(path);
  EXPECT_EQ(j.dump(), R"({"z":1,"a":[true,null],"m":"text"})");
}

TEST(ReadJsonFile, ErrorsNameTheFile) {
  const fs::path dir = freshDir("errors");
  const std::string missing = (dir / "missing.json").string();
  const std::string e_missing = errorOf([&] { readJsonFile(missing); });
  EXPECT_EQ(e_missing, missing + ": cannot open the file: " + std::strerror(ENOENT));
  const std::string bad = (dir / "bad.json").string();
  writeFileAtomically(bad, "{\"a\": 1,,}");
  const std::string e_bad = errorOf([&] { readJsonFile(bad); });
  EXPECT_EQ(e_bad.rfind(bad + ": not valid JSON: ", 0), 0u) << e_bad;
}

}  // namespace
}  // namespace ft
