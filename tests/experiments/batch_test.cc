// `fieldtrack batch` end to end (docs/design.md, section 10): its directory, replay of one run
// from its scenario.yaml, failures that cost one run, resume, refusal of changed options, a
// killed batch finished by a rerun, Ctrl-C, and shards merged into what one local batch writes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "batch_test_support.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using testing::completeRuns;
using testing::fieldtrack;
using testing::freshDir;
using testing::readFile;

/// Short runs keep every batch here within a few seconds on two cores.
const std::string kShort = " --set duration_s=20 --jobs 2";

std::map<fs::path, fs::file_time_type> summaryTimes(const fs::path& dir) {
  std::map<fs::path, fs::file_time_type> t;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "runs")) {
    if (fs::exists(e.path() / "summary.json")) {
      t[e.path()] = fs::last_write_time(e.path() / "summary.json");
    }
  }
  return t;
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFile(p)); }

/// A process that exists and is no zombie (a killed orphan waits for its new parent to reap it).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const std::size_t paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
}

TEST(Batch, SmallBatchWritesItsDirectory) {
  const fs::path dir = freshDir("ft_batch_small") / "b";
  const auto r = fieldtrack("batch --runs 3 --vary controller=nmpc,pure_pursuit --seed 4 --out " +
                            dir.string() + kShort);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"batch.csv", "batch_summary.json", "batch_error_samples.csv", "batch_manifest.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  for (int k = 0; k < 6; ++k) {
    for (const char* f :
         {"summary.json", "samples.csv", "scenario.yaml", "stdout.txt", "stderr.txt"}) {
      EXPECT_TRUE(fs::exists(dir / "runs" / std::to_string(k) / f)) << k << "/" << f;
    }
  }
  const std::string csv = readFile(dir / "batch.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;
  const auto s = readJson(dir / "batch_summary.json");
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["runs"]["ok"], 6);
  EXPECT_EQ(s["batch_seed"], 4);
  ASSERT_EQ(s["alternatives"].size(), 2u);
  EXPECT_EQ(s["alternatives"][0]["label"], "controller=nmpc");
  EXPECT_EQ(s["alternatives"][1]["metrics"]["time_error_true_strips_mean_m"]["n"], 3);
  ASSERT_EQ(s["paired"].size(), 1u);
  EXPECT_EQ(s["paired"][0]["metrics"]["time_error_true_strips_mean_m"]["pairs"], 3);
  // The two alternatives of a seed run on the same seed, recorded in both run summaries.
  for (int seed_index = 0; seed_index < 3; ++seed_index) {
    const auto a = readJson(dir / "runs" / std::to_string(2 * seed_index) / "summary.json");
    const auto b = readJson(dir / "runs" / std::to_string(2 * seed_index + 1) / "summary.json");
    EXPECT_EQ(a["seed"], b["seed"]);
    EXPECT_EQ(a["controller"], "nmpc");
    EXPECT_EQ(b["controller"], "pure_pursuit");
  }
}

TEST(Batch, ARunReplaysAloneFromItsScenarioByteForByte) {
  const fs::path root = freshDir("ft_batch_replay");
  const auto r = fieldtrack("batch --runs 4 --vary 'kinematic.kappa=uniform(0.7,0.95)' --out " +
                            (root / "b").string() + kShort);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path run = root / "b" / "runs" / "3";
  const auto summary = readJson(run / "summary.json");
  const std::string yaml = readFile(run / "scenario.yaml");
  EXPECT_NE(yaml.find("seed: " + std::to_string(summary["seed"].get<long long>())),
            std::string::npos);
  const auto replay = fieldtrack("run " + (run / "scenario.yaml").string() + " --out " +
                                 (root / "replay").string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(readFile(root / "replay" / "samples.csv"), readFile(run / "samples.csv"));
}

// A batch whose runs crashed once exited 0 and reported "complete": true.
TEST(Batch, AFailedRunIsRecordedTheOthersCompleteAndTheBatchExitsNonZero) {
  const fs::path root = freshDir("ft_batch_fail");
  const fs::path dir = root / "b";
  // Alternative 1 makes every run fail at its start (speed_min above speed_max), with exit 2.
  const std::string cmd = "batch --runs 2 --vary nmpc.speed_min_mps=0,5 --out " + dir.string() +
                          " --set nmpc.speed_max_mps=3" + kShort;
  // And a crash: the wrapper kills the child of run 2 with SIGSEGV.
  testing::writeScript(
      root / "crash.sh",
      "ulimit -c 0\ncase \"$3\" in */runs/2/*) kill -SEGV $$ ;; esac\nexec \"$@\"\n");
  const auto r = testing::shell("FIELDTRACK_BATCH_WRAPPER=" + (root / "crash.sh").string() + " " +
                                FIELDTRACK_EXE + " " + cmd);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("fieldtrack batch: 3 of 4 runs failed (runs 1-3; see their "
                          "failure.json); the batch is not complete"),
            std::string::npos)
      << r.output;
  const auto s = readJson(dir / "batch_summary.json");
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_EQ(s["runs"]["ok"], 1);
  EXPECT_EQ(s["runs"]["failed"], 3);
  const auto crash = readJson(dir / "runs" / "2" / "failure.json");
  EXPECT_EQ(crash["signal"], SIGSEGV);
  EXPECT_NE(crash["reason"].get<std::string>().find("SIGSEGV"), std::string::npos);
  const auto exit2 = readJson(dir / "runs" / "1" / "failure.json");
  EXPECT_EQ(exit2["exit_status"], 2);
  EXPECT_NE(exit2["stderr_tail"].get<std::string>().find("nmpc.speed_max_mps"), std::string::npos)
      << exit2.dump(2);
  EXPECT_NE(readFile(dir / "batch.csv").find(",failed,\"exit status 2: "), std::string::npos);
  EXPECT_NE(r.output.find("run 2 failed: signal 11 (SIGSEGV)"), std::string::npos) << r.output;

  // A rerun retries the failed runs: the crash does not recur, the bad alternative fails again.
  const auto again = fieldtrack(cmd);
  ASSERT_EQ(again.exit_code, 1) << again.output;
  EXPECT_FALSE(fs::exists(dir / "runs" / "2" / "failure.json"));
  EXPECT_EQ(readJson(dir / "batch_summary.json")["runs"]["failed"], 2);
}

TEST(Batch, ResumeSkipsCompleteRunsAndChangedOptionsAreRefused) {
  const fs::path dir = freshDir("ft_batch_resume") / "b";
  const std::string cmd = "batch --runs 4 --out " + dir.string() + kShort;
  ASSERT_EQ(fieldtrack(cmd).exit_code, 0);
  fs::remove(dir / "runs" / "2" / "summary.json");  // as if run 2 had not finished
  const auto before = summaryTimes(dir);
  ASSERT_EQ(before.size(), 3u);
  const auto r = fieldtrack(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 complete, 1 to run"), std::string::npos) << r.output;
  EXPECT_EQ(completeRuns(dir), 4);
  for (const auto& [run, time] : before) {
    EXPECT_EQ(fs::last_write_time(run / "summary.json"), time) << run << " was run again";
  }

  const std::string manifest = readFile(dir / "batch_manifest.json");
  const struct {
    std::string args, named;
  } changes[] = {
      {"batch --runs 5 --out " + dir.string() + kShort, "--runs 5"},
      {"batch --runs 4 --out " + dir.string() + " --set duration_s=21 --jobs 2", "duration_s"},
      {"batch --runs 4 --seed 9 --out " + dir.string() + kShort, "seed"},
      {"batch --runs 4 --vary soil=dry,mud --out " + dir.string() + kShort, "--vary soil=dry,mud"}};
  for (const auto& c : changes) {
    const auto refused = fieldtrack(c.args);
    EXPECT_EQ(refused.exit_code, 2) << c.args;
    EXPECT_NE(refused.output.find("batch_manifest.json"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find(c.named), std::string::npos) << refused.output;
  }
  EXPECT_EQ(readFile(dir / "batch_manifest.json"), manifest);
  EXPECT_EQ(completeRuns(dir), 4);
}

// A run killed while writing its outputs left their temporary files in its folder.
TEST(Batch, ARunKilledBeforeItsOutputsAreCommittedLeavesNoTemporaryFile) {
  const fs::path root = freshDir("ft_batch_tmp");
  const fs::path dir = root / "b";
  // The wrapper plays a run killed between writing its outputs and renaming them: it leaves a
  // temporary file of run 1's samples and dies of SIGKILL. Run 0 finds one from a killed batch.
  testing::writeScript(root / "die.sh",
                       "case \"$3\" in */runs/1/*) echo part > \"$5/samples.csv.tmp.h.7.0\"; "
                       "kill -KILL $$ ;; esac\nexec \"$@\"\n");
  fs::create_directories(dir / "runs" / "0");
  std::ofstream(dir / "runs" / "0" / "summary.json.tmp.h.8.0") << "part";
  const auto r = testing::shell("FIELDTRACK_BATCH_WRAPPER=" + (root / "die.sh").string() + " " +
                                FIELDTRACK_EXE + " batch --runs 2 --out " + dir.string() + kShort);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(readJson(dir / "runs" / "1" / "failure.json")["signal"], SIGKILL);
  EXPECT_TRUE(fs::exists(dir / "runs" / "0" / "summary.json"));
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
}

/// A batch of `runs` slowed down so that it is surely midway when it is stopped (every run takes
/// at least 0.2 s), started in the background and waited on until 3 runs are complete. Its
/// command line is `args`, its output root/first.log; own_group as testing::startFieldtrack.
pid_t startSlowBatchAndWaitForThreeRuns(const fs::path& root, const fs::path& dir, int runs,
                                        bool own_group, std::string& args) {
  testing::writeScript(root / "slow.sh", "sleep 0.2\nexec \"$@\"\n");
  setenv("FIELDTRACK_BATCH_WRAPPER", (root / "slow.sh").c_str(), 1);
  args = "batch --runs " + std::to_string(runs) + " --out " + dir.string() +
         " --set duration_s=20 --jobs 2";
  const pid_t pid = testing::startFieldtrack(args, (root / "first.log").string(), own_group);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (completeRuns(dir) < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

/// Waits for a batch stopped by `signal` and checks what every stop must leave: the batch
/// exits with 128 + signal, between 3 and runs - 1 runs are finished, and no stopped run is
/// recorded as failed. Returns the finished runs' summary times; `log` gets the batch's output.
std::map<fs::path, fs::file_time_type> expectStoppedBySignal(pid_t pid, int signal,
                                                             const fs::path& root,
                                                             const fs::path& dir, int runs,
                                                             std::string& log) {
  const int status = testing::waitFor(pid, 30.0);
  unsetenv("FIELDTRACK_BATCH_WRAPPER");
  log = readFile(root / "first.log");
  EXPECT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 128 + signal) << log;
  const auto finished = summaryTimes(dir);
  EXPECT_GE(finished.size(), 3u);
  EXPECT_LT(finished.size(), static_cast<std::size_t>(runs)) << log;
  EXPECT_FALSE(fs::exists(dir / "batch.csv"));
  for (int k = 0; k < runs; ++k) {
    EXPECT_FALSE(fs::exists(dir / "runs" / std::to_string(k) / "failure.json"))
        << "stopped run " << k << " recorded as failed";
  }
  return finished;
}

/// A rerun of the stopped batch finishes it without running a finished run again; returns its
/// output.
std::string expectRerunFinishes(const std::string& args, const fs::path& dir, int runs,
                                const std::map<fs::path, fs::file_time_type>& finished) {
  const auto r = fieldtrack(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(completeRuns(dir), runs);
  for (const auto& [run, time] : finished) {
    EXPECT_EQ(fs::last_write_time(run / "summary.json"), time) << run << " was run again";
  }
  return r.output;
}

TEST(Batch, AKilledBatchIsFinishedByARerunWithoutRedoingRuns) {
  const fs::path root = freshDir("ft_batch_kill");
  const fs::path dir = root / "b";
  constexpr int kRuns = 16;
  std::string args, log;
  const pid_t pid = startSlowBatchAndWaitForThreeRuns(root, dir, kRuns, false, args);
  kill(pid, SIGTERM);
  const auto finished = expectStoppedBySignal(pid, SIGTERM, root, dir, kRuns, log);

  const std::string output = expectRerunFinishes(args, dir, kRuns, finished);
  EXPECT_NE(output.find(std::to_string(finished.size()) + " complete"), std::string::npos)
      << output;
  EXPECT_EQ(readJson(dir / "batch_summary.json")["runs"]["ok"], kRuns);
}

TEST(Batch, CtrlCStopsABatchKeepsFinishedRunsIntactAndItsSummarySaysIncomplete) {
  const fs::path root = freshDir("ft_batch_sigint");
  const fs::path dir = root / "b";
  constexpr int kRuns = 16;
  std::string args, log;
  const pid_t pid = startSlowBatchAndWaitForThreeRuns(root, dir, kRuns, true, args);
  // Ctrl-C: SIGINT to the whole foreground group, the batch and its running children at once.
  kill(-pid, SIGINT);
  const auto finished = expectStoppedBySignal(pid, SIGINT, root, dir, kRuns, log);
  EXPECT_NE(log.find("stopped by signal 2"), std::string::npos) << log;

  // Every finished run is whole: its summary reads, its samples end in a line end, and no
  // temporary file is left anywhere.
  for (const auto& [run, time] : finished) {
    EXPECT_NO_THROW(readJson(run / "summary.json")) << run;
    const std::string samples = readFile(run / "samples.csv");
    EXPECT_TRUE(!samples.empty() && samples.back() == '\n') << run;
  }
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  ASSERT_TRUE(fs::exists(dir / "batch_summary.json")) << log;
  const nlohmann::json summary = readJson(dir / "batch_summary.json");
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["stopped_by_signal"], SIGINT);
  EXPECT_EQ(summary["runs"]["ok"], finished.size());
  EXPECT_EQ(summary["runs"]["missing"], kRuns - finished.size());

  // A rerun finishes the batch and its summary is complete, without the stop's mark.
  expectRerunFinishes(args, dir, kRuns, finished);
  const nlohmann::json done = readJson(dir / "batch_summary.json");
  EXPECT_TRUE(done["complete"].get<bool>());
  EXPECT_FALSE(done.contains("stopped_by_signal"));
}

TEST(Batch, ASecondBatchIntoABusyDirectoryIsRefusedAndAStaleLockIsTaken) {
  const fs::path root = freshDir("ft_batch_lock");
  const fs::path dir = root / "b";
  testing::writeScript(root / "slow.sh", "sleep 3\nexec \"$@\"\n");
  setenv("FIELDTRACK_BATCH_WRAPPER", (root / "slow.sh").c_str(), 1);
  const std::string args = "batch --runs 2 --out " + dir.string() + " --set duration_s=5 --jobs 2";
  const pid_t first = testing::startFieldtrack(args, (root / "first.log").string());
  unsetenv("FIELDTRACK_BATCH_WRAPPER");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(dir / "batch_manifest.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The same batch and one with another plan are both refused while the first runs.
  for (const std::string& second :
       {args, "batch --runs 2 --seed 9 --out " + dir.string() + " --set duration_s=5"}) {
    const auto r = fieldtrack(second);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("the batch directory " + dir.string() +
                            " is in use by another fieldtrack batch (pid " + std::to_string(first) +
                            " on "),
              std::string::npos)
        << r.output;
  }
  // Killed outright, the first batch leaves its lock file: stale, and taken by the next batch.
  kill(first, SIGKILL);
  testing::waitFor(first, 10.0);
  ASSERT_TRUE(fs::exists(dir / "batch.lock"));
  const auto r = fieldtrack(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(completeRuns(dir), 2);
}

// Children orphaned by a killed batch once kept running and writing into its directory.
TEST(Batch, ChildrenDieWithAKilledBatch) {
  const fs::path root = freshDir("ft_batch_orphans");
  const fs::path dir = root / "b";
  // Each run records its pid, then sleeps in its own process (exec keeps the pid).
  testing::writeScript(root / "record.sh",
                       "echo $$ >> " + (root / "pids").string() + "\nexec sleep 60\n");
  setenv("FIELDTRACK_BATCH_WRAPPER", (root / "record.sh").c_str(), 1);
  const pid_t batch = testing::startFieldtrack("batch --runs 2 --out " + dir.string() + " --jobs 2",
                                               (root / "batch.log").string());
  unsetenv("FIELDTRACK_BATCH_WRAPPER");
  std::vector<pid_t> children;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (children.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    children.clear();
    std::istringstream in(fs::exists(root / "pids") ? readFile(root / "pids") : "");
    for (pid_t p; in >> p;) children.push_back(p);
  }
  ASSERT_EQ(children.size(), 2u);
  kill(batch, SIGKILL);
  testing::waitFor(batch, 10.0);
  for (const pid_t child : children) {
    bool gone = false;
    for (int i = 0; i < 200 && !gone; ++i) {
      gone = !alive(child);
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(gone) << "child " << child << " outlived its batch";
    if (!gone) kill(child, SIGKILL);
  }
}

TEST(Batch, ShardsMergedEqualOneLocalBatch) {
  const fs::path root = freshDir("ft_batch_shards");
  const std::string options =
      " --runs 3 --vary controller=nmpc,stanley --vary 'kinematic.kappa=uniform(0.7,0.95)'" +
      kShort;
  ASSERT_EQ(fieldtrack("batch --out " + (root / "local").string() + options).exit_code, 0);
  for (int i = 1; i <= 3; ++i) {
    const auto r = fieldtrack("batch --shard " + std::to_string(i) + "/3 --out " +
                              (root / "sharded").string() + options);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(fs::exists(root / "sharded" / "batch.csv")) << "a shard wrote the outputs";
  }
  const auto m = fieldtrack("batch --merge " + (root / "sharded").string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(testing::csvWithoutRealtimeFactor(readFile(root / "sharded" / "batch.csv")),
            testing::csvWithoutRealtimeFactor(readFile(root / "local" / "batch.csv")));
  EXPECT_EQ(testing::summaryWithoutTimings(readFile(root / "sharded" / "batch_summary.json")),
            testing::summaryWithoutTimings(readFile(root / "local" / "batch_summary.json")));
  EXPECT_EQ(readFile(root / "sharded" / "batch_error_samples.csv"),
            readFile(root / "local" / "batch_error_samples.csv"));
}

TEST(Batch, MergeNamesTheMissingShardAndRuns) {
  const fs::path root = freshDir("ft_batch_missing");
  const std::string options = " --runs 6 --out " + (root / "b").string() + kShort;
  for (const char* shard : {"1/3", "3/3"}) {
    ASSERT_EQ(fieldtrack(std::string("batch --shard ") + shard + options).exit_code, 0);
  }
  const auto m = fieldtrack("batch --merge " + (root / "b").string());
  EXPECT_EQ(m.exit_code, 1) << m.output;
  EXPECT_NE(m.output.find("2 of 6 runs missing (runs 2-3)"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("shard 2/3"), std::string::npos) << m.output;
  const auto s = readJson(root / "b" / "batch_summary.json");
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_EQ(s["missing_runs"], nlohmann::json::array({2, 3}));
}

TEST(Batch, AMalformedManifestIsNamedNotCrashedOn) {
  const fs::path root = freshDir("ft_batch_manifest");
  const fs::path dir = root / "b";
  fs::create_directories(dir);
  for (const char* manifest :
       {R"({"runs": "three", "vary": [], "scenario": {}})", R"({"vary": [], "scenario": {}})",
        R"({"runs": 2, "vary": [], "scenario": {"seed": 7}})", "[1, 2]"}) {
    std::ofstream(dir / "batch_manifest.json") << manifest;
    const auto r = fieldtrack("batch --merge " + dir.string());
    EXPECT_NE(r.exit_code, 0) << manifest;
    EXPECT_NE(r.output.find("batch_manifest.json"), std::string::npos) << manifest << r.output;
    EXPECT_NE(r.output.find("malformed batch manifest"), std::string::npos) << manifest << "\n"
                                                                            << r.output;
  }
}

TEST(Batch, AManifestHoldingAnInvalidPlanIsNamed) {
  // The plan's own errors name "--runs" or "--vary ...", options a merge is not given: the
  // manifest must be named as where they came from.
  const fs::path dir = freshDir("ft_batch_manifest_plan") / "b";
  fs::create_directories(dir);
  for (const char* manifest : {R"({"runs": 0, "vary": [], "scenario": {}})",
                               R"({"runs": 1, "vary": ["no.such.key=1,2"], "scenario": {}})"}) {
    std::ofstream(dir / "batch_manifest.json") << manifest;
    const auto r = fieldtrack("batch --merge " + dir.string());
    EXPECT_NE(r.exit_code, 0) << manifest;
    EXPECT_NE(r.output.find((dir / "batch_manifest.json").string() +
                            ": the batch manifest holds an invalid batch: "),
              std::string::npos)
        << manifest << "\n"
        << r.output;
  }
}

TEST(Batch, BadOptionsAreErrorsThatWriteNothing) {
  const fs::path root = freshDir("ft_batch_bad");
  const struct {
    std::string args, message;
  } cases[] = {
      {"batch --runs 2 --vary 'kinematic.kappa=uniform(0.9)' --out " + (root / "a").string(),
       "--vary kinematic.kappa=uniform(0.9)"},
      {"batch --runs 2 --shard 3/2 --out " + (root / "b").string(), "--shard"},
      {"batch --runs 2 --set nmpc.horizn=3 --out " + (root / "c").string(), "nmpc.horizn"},
      {"batch --out " + (root / "d").string(), "--runs"},
      {"batch --merge " + (root / "e").string(), "batch_manifest.json"},
  };
  for (const auto& c : cases) {
    const auto r = fieldtrack(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  for (const char* d : {"a", "b", "c", "d"}) EXPECT_FALSE(fs::exists(root / d)) << d;
}

}  // namespace
}  // namespace ft
