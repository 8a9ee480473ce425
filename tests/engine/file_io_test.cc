// Atomic whole-file writes (a full disk is an error naming the file and the reason, and leaves the
// old file and no temporary behind) and JSON files read with their name in every error.
#include "engine/file_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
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
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 1000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string e = errorOf([&] { writeFileAtomically(path, std::string(5000, 'x')); });
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(e.find("cannot write " + path), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(EFBIG)), std::string::npos) << e;
  EXPECT_EQ(contentsOf(path), "old\n");
  EXPECT_EQ(entriesIn(dir), 1u);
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
