#include "experiments/batch.h"
#include "render/batch_figures.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "engine/file_io.h"
#include "experiments/batch_plan.h"
#include "experiments/batch_progress.h"
#include "experiments/batch_summary.h"
#include "experiments/directory_lock.h"
#include "experiments/fault_campaign.h"
#include "experiments/plugin.h"
#include "experiments/process_pool.h"
#include "experiments/run.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kManifest = "batch_manifest.json";
constexpr const char* kLock = "batch.lock";
constexpr std::chrono::milliseconds kWaitSlice{250};
constexpr std::size_t kStderrTailBytes = 4096;
constexpr int kStderrTailLines = 20;

/// Single-threaded children: llvmpipe, OpenCV and OpenMP each start a thread per core otherwise.
const std::vector<std::string> kChildEnvironment = {"LP_NUM_THREADS=1", "OPENCV_FOR_THREADS_NUM=1",
                                                    "OMP_NUM_THREADS=1"};

// ---- The manifest ------------------------------------------------------------------------------

Json manifestJson(const BatchPlan& plan) {
  Json j;
  j["schema_version"] = 1;
  j["fieldtrack_version"] = versionString();
  j["runs"] = plan.seeds();
  Json vary = Json::array();
  for (const VarySpec& s : plan.specs()) vary.push_back(s.text);
  j["vary"] = vary;
  j["faults"] = plan.faults();
  j["run_count"] = plan.runCount();
  Json alternatives = Json::array();
  for (const Alternative& a : plan.alternatives()) alternatives.push_back(a.label);
  j["alternatives"] = alternatives;
  Json scenario = Json::object();
  for (const KeySpec& k : scenarioKeys()) scenario[k.name] = plan.base().text(k.name);
  j["scenario"] = scenario;
  // The plug-ins whose components and keys the scenario may use; a merge loads them again.
  Json plugins = Json::array();
  for (const LoadedPlugin& p : loadedPlugins()) plugins.push_back(p.path);
  j["plugins"] = plugins;
  return j;
}

std::string joined(const Json& list) {
  std::string out;
  for (const Json& v : list) out += (out.empty() ? "" : " ") + ("--vary " + v.get<std::string>());
  return out.empty() ? "no --vary" : out;
}

/// Throws ScenarioError naming the first option in which `found` (on disk) and `wanted` (this
/// command) differ; fieldtrack_version may differ (a rebuilt binary resumes its batch).
void compareManifests(const fs::path& path, const Json& found, const Json& wanted) {
  const std::string where = path.string();
  if (!found.is_object()) throw ScenarioError(where, "", "malformed batch manifest: not an object");
  try {
    const std::string advice =
        "; rerun with the batch's options to resume it, or use another --out";
    if (found.value("runs", -1) != wanted["runs"].get<int>()) {
      throw ScenarioError(where, "",
                          "this batch directory holds a batch of --runs " +
                              std::to_string(found.value("runs", -1)) +
                              "; this command has --runs " +
                              std::to_string(wanted["runs"].get<int>()) + advice);
    }
    if (found.value("vary", Json::array()) != wanted["vary"]) {
      throw ScenarioError(where, "",
                          "this batch directory holds a batch made with " +
                              joined(found.value("vary", Json::array())) + "; this command has " +
                              joined(wanted["vary"]) + advice);
    }
    if (found.value("faults", std::string("none")) != wanted["faults"].get<std::string>()) {
      throw ScenarioError(where, "",
                          "this batch directory holds a batch with --faults " +
                              found.value("faults", std::string("none")) +
                              "; this command has --faults " + wanted["faults"].get<std::string>() +
                              advice);
    }
    if (found.value("plugins", Json::array()) != wanted["plugins"]) {
      throw ScenarioError(where, "",
                          "this batch directory holds a batch with the plug-ins " +
                              found.value("plugins", Json::array()).dump() +
                              "; this command loads " + wanted["plugins"].dump() + advice);
    }
    const Json found_scenario = found.value("scenario", Json::object());
    for (const auto& [key, value] : wanted["scenario"].items()) {
      const std::string was =
          found_scenario.contains(key) ? found_scenario[key].get<std::string>() : "(no such key)";
      if (was != value.get<std::string>()) {
        throw ScenarioError(where, key,
                            "this batch directory holds a batch with " + key + " = '" + was +
                                "'; this command has " + key + " = '" + value.get<std::string>() +
                                "'" + advice);
      }
    }
  } catch (const Json::exception& e) {  // a field of the wrong type in the manifest on disk
    throw ScenarioError(where, "", std::string("malformed batch manifest: ") + e.what());
  }
}

void checkOrWriteManifest(const fs::path& dir, const BatchPlan& plan) {
  const fs::path path = dir / kManifest;
  const Json wanted = manifestJson(plan);
  // Created only where none exists, in one step (shards on several hosts may start at once): the
  // first writer's manifest stands, and every other batch is compared with it.
  if (!fs::exists(path) && writeFileIfAbsent(path, wanted.dump(2) + "\n")) return;
  compareManifests(path, readJsonFile(path), wanted);
}

BatchPlan planFromManifest(const fs::path& dir) {
  const fs::path path = dir / kManifest;
  if (!fs::exists(path)) {
    throw ScenarioError(path.string(), "",
                        "no batch manifest: is " + dir.string() + " a batch directory?");
  }
  const Json j = readJsonFile(path);
  if (j.contains("plugins") && j["plugins"].is_array()) {
    for (const Json& p : j["plugins"]) {
      if (p.is_string()) loadPlugin(p.get<std::string>());
    }
  }
  try {
    Scenario sc = Scenario::defaults();
    for (const auto& [key, value] : j.at("scenario").items()) {
      sc.set(key, value.get<std::string>(), path.string());
    }
    const int runs = j.at("runs").get<int>();
    const auto vary = j.at("vary").get<std::vector<std::string>>();
    const std::string faults = j.value("faults", std::string("none"));
    try {
      return BatchPlan(sc, runs, vary, faults);
    } catch (const ScenarioError& e) {  // it names "--runs" or "--vary": say they came from here
      throw ScenarioError(path.string(), e.key(),
                          std::string("the batch manifest holds an invalid batch: ") + e.what());
    }
  } catch (const Json::exception& e) {  // a missing field, or one of the wrong type
    throw ScenarioError(path.string(), "", std::string("malformed batch manifest: ") + e.what());
  }
}

// ---- Children ----------------------------------------------------------------------------------

std::vector<std::string>& childProgram() {
  static std::vector<std::string> program;
  return program;
}

/// What a child runs before `run ...`: the program set by setBatchChildProgram, or this executable.
std::vector<std::string> selfExecutable() {
  if (!childProgram().empty()) return childProgram();
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot resolve /proc/self/exe: " + ec.message());
  return {p.string()};
}

/// The wrapper's words, its program found on PATH (the child execs without a search).
std::vector<std::string> wrapperWords() {
  const char* env = std::getenv(kBatchWrapperEnv);
  std::vector<std::string> words;
  std::istringstream in(env ? env : "");
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty() || words[0].find('/') != std::string::npos) return words;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path candidate = fs::path(d.empty() ? "." : d) / words[0];
    if (::access(candidate.c_str(), X_OK) == 0) {
      words[0] = candidate.string();
      return words;
    }
  }
  throw std::runtime_error(std::string(kBatchWrapperEnv) + ": '" + words[0] +
                           "' is not an executable on PATH");
}

/// The last lines of a child's stderr.
std::string stderrTail(const fs::path& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return "";
  const std::streamoff size = f.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - kStderrTailBytes);
  f.seekg(from);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (from > 0 && !lines.empty()) lines.erase(lines.begin());  // a cut line
  const std::size_t first = lines.size() > kStderrTailLines ? lines.size() - kStderrTailLines : 0;
  std::string tail;
  for (std::size_t i = first; i < lines.size(); ++i) tail += lines[i] + "\n";
  return tail;
}

std::string lastLine(const std::string& text) {
  std::istringstream in(text);
  std::string last;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) last = l;
  }
  return last;
}

void writeFailure(const fs::path& run_dir, const BatchPlan& plan, int run,
                  const std::string& reason, const ChildExit* exit, const std::string& tail) {
  Json j;
  j["index"] = run;
  j["seed"] = plan.seedOf(plan.seedIndexOf(run));
  j["alternative"] = plan.alternatives()[plan.alternativeOf(run)].label;
  j["status"] = "failed";
  j["reason"] = reason;
  if (exit != nullptr) {
    j["exit_status"] = exit->signaled ? Json(nullptr) : Json(exit->code);
    j["signal"] = exit->signaled ? Json(exit->code) : Json(nullptr);
    j["wall_s"] = exit->wall_s;
  }
  j["stderr_tail"] = tail;
  writeFileAtomically(run_dir / "failure.json", j.dump(2) + "\n");
}

// ---- Outputs -----------------------------------------------------------------------------------

std::string rangesText(const std::vector<int>& sorted) {
  std::string out;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(sorted[i]) +
           (j > i ? "-" + std::to_string(sorted[j]) : "");
    i = j + 1;
  }
  return out;
}

/// The runs of a batch that did not end ok.
struct NotOk {
  std::vector<int> missing, failed;
};

/// Writes the batch's outputs from its run directories; returns the runs not ok.
NotOk writeOutputs(const fs::path& dir, const BatchPlan& plan) {
  std::vector<RunRecord> records;
  NotOk not_ok;
  for (int k = 0; k < plan.runCount(); ++k) {
    records.push_back(readRunRecord(plan, dir.string(), k));
    if (records.back().status == RunStatus::kMissing) not_ok.missing.push_back(k);
    if (records.back().status == RunStatus::kFailed) not_ok.failed.push_back(k);
  }
  writeFileAtomically(dir / "batch.csv", batchCsv(plan, records));
  writeFileAtomically(dir / "batch_error_samples.csv",
                      errorSamplesCsv(plan, records, dir.string()));
  Json summary = batchSummaryJson(plan, records);
  if (plan.faults() != "none") summary["faults"] = faultCampaignJson(plan, records, dir.string());
  writeFileAtomically(dir / "batch_summary.json", summary.dump(2) + "\n");
  writeBatchFigures(dir.string());

  std::printf("batch: %d runs: %d ok, %d failed, %d missing; wrote %s\n", plan.runCount(),
              summary["runs"]["ok"].get<int>(), summary["runs"]["failed"].get<int>(),
              summary["runs"]["missing"].get<int>(), (dir / "batch_summary.json").c_str());
  for (const Json& a : summary["alternatives"]) {
    const Json& m = a["metrics"]["time_error_true_strips_mean_m"];
    const Json& h = a["metrics"]["time_error_true_headlands_mean_m"];
    const auto fmt = [](const Json& v) {
      char buf[32];
      if (!v.is_number()) return std::string("-");
      std::snprintf(buf, sizeof buf, "%.3f", v.get<double>());
      return std::string(buf);
    };
    std::printf(
        "  %s: %d ok; time error, median over runs of the mean: strips %s m [%s, %s], "
        "headlands %s m [%s, %s]\n",
        a["label"].get<std::string>().c_str(), a["ok"].get<int>(), fmt(m["median"]).c_str(),
        fmt(m["median_ci95"][0]).c_str(), fmt(m["median_ci95"][1]).c_str(),
        fmt(h["median"]).c_str(), fmt(h["median_ci95"][0]).c_str(),
        fmt(h["median_ci95"][1]).c_str());
  }
  if (summary.contains("faults")) {
    const Json& f = summary["faults"];
    const Json& r = f["recovery"];
    std::printf(
        "  faults (%s): %d crashed, %d runs with non-finite output, %d of %d safe stops "
        "explained; recovery p95 %s s over %d runs (%d within the window); contract %s\n",
        f["profile"].get<std::string>().c_str(), f["crashed"].get<int>(),
        f["nonfinite_runs"].get<int>(), f["safe_stops_explained"].get<int>(),
        f["safe_stops"].get<int>(),
        r["p95_s"].is_number() ? std::to_string(r["p95_s"].get<double>()).c_str() : "-",
        r["measured"].get<int>(), r["within_window"].get<int>(),
        f["contract_met"].get<bool>() ? "met" : "BROKEN");
  }
  std::fflush(stdout);
  return not_ok;
}

/// batch_summary.json of a batch a signal stopped: the runs that finished (those it stopped are
/// missing, so `complete` is false), and the signal. Nothing else is written (batch.csv and the figures are a finished batch's), and
/// the signals are no longer blocked here, so a second Ctrl-C ends this too, leaving the
/// previous file as it was (the write is atomic).
void writeStoppedSummary(const fs::path& dir, const BatchPlan& plan, int signal) {
  std::vector<RunRecord> records;
  for (int k = 0; k < plan.runCount(); ++k) records.push_back(readRunRecord(plan, dir.string(), k));
  Json summary = batchSummaryJson(plan, records);
  summary["stopped_by_signal"] = signal;
  if (plan.faults() != "none") summary["faults"] = faultCampaignJson(plan, records, dir.string());
  writeFileAtomically(dir / "batch_summary.json", summary.dump(2) + "\n");
  std::printf("batch: incomplete: %d of %d runs ok; wrote %s\n", summary["runs"]["ok"].get<int>(),
              plan.runCount(), (dir / "batch_summary.json").c_str());
}

/// Whether the batch's fault contract, if it has one, holds (after writeOutputs).
bool faultContractHolds(const fs::path& dir) {
  const Json s = readJsonFile(dir / "batch_summary.json");
  return !s.contains("faults") || s["faults"].value("contract_met", false);
}

std::string shardMarkerName(int index, int count) {
  return std::to_string(index) + "-of-" + std::to_string(count) + ".json";
}

/// "shard 2/4 (runs 6-11)" for every shard recorded in DIR/shards with some count N that has no
/// completion record and whose slice holds a missing run.
std::vector<std::string> missingShards(const fs::path& dir, const BatchPlan& plan,
                                       const std::vector<int>& missing) {
  std::set<int> counts;
  std::set<std::pair<int, int>> done;
  if (fs::is_directory(dir / "shards")) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir / "shards")) {
      int i = 0, n = 0;
      char tail = 0;
      if (std::sscanf(e.path().filename().c_str(), "%d-of-%d.jso%c", &i, &n, &tail) == 3 &&
          tail == 'n') {
        counts.insert(n);
        done.insert({i, n});
      }
    }
  }
  std::vector<std::string> out;
  for (int n : counts) {
    for (int i = 1; i <= n; ++i) {
      if (done.count({i, n})) continue;
      const RunRange r = plan.shard(i, n);
      const bool holds_missing = std::any_of(missing.begin(), missing.end(),
                                             [&](int k) { return k >= r.begin && k < r.end; });
      if (holds_missing && r.end > r.begin) {
        out.push_back("shard " + std::to_string(i) + "/" + std::to_string(n) + " (runs " +
                      std::to_string(r.begin) + "-" + std::to_string(r.end - 1) + ")");
      }
    }
  }
  return out;
}

/// The runs this invocation owns: all of them, or the slice of --shard I/N.
struct OwnedRuns {
  RunRange range;
  int shard_index = 0, shard_count = 0;  ///< 0 without --shard
};

OwnedRuns ownedRuns(const BatchPlan& plan, const std::string& shard) {
  OwnedRuns owned{{0, plan.runCount()}};
  if (!shard.empty()) {
    std::tie(owned.shard_index, owned.shard_count) = parseShard(shard);
    owned.range = plan.shard(owned.shard_index, owned.shard_count);
  }
  return owned;
}

/// The runs of `range` without a summary.json, in order.
std::vector<int> runsToDo(const fs::path& dir, RunRange range) {
  std::vector<int> to_do;
  for (int k = range.begin; k < range.end; ++k) {
    if (!fs::exists(fs::path(batchRunDir(dir.string(), k)) / "summary.json")) to_do.push_back(k);
  }
  return to_do;
}

void printBatchStart(const BatchPlan& plan, const std::string& shard, const OwnedRuns& owned,
                     int already_done, int to_do, int jobs, const fs::path& dir) {
  std::printf(
      "batch: %d runs (%d seeds x %d alternatives)%s, %d complete, %d to run, %d at a "
      "time, into %s\n",
      plan.runCount(), plan.seeds(), static_cast<int>(plan.alternatives().size()),
      owned.shard_count ? (", shard " + shard + ": runs " + std::to_string(owned.range.begin) +
                           "-" + std::to_string(owned.range.end - 1))
                              .c_str()
                        : "",
      already_done, to_do, jobs, dir.c_str());
  std::fflush(stdout);
}

/// The runs of one `fieldtrack batch` in flight: each in a child process of its own, at most
/// `jobs` at a time; records how each ended and forwards a stop signal to the running ones.
class BatchRunner {
 public:
  BatchRunner(const BatchPlan& plan, const fs::path& dir, int jobs,
              const std::vector<std::string>& wrapper, const std::vector<std::string>& self,
              const std::vector<std::string>& plugins, BatchProgress& progress,
              std::function<int(const std::vector<std::string>&)> run_in_child)
      : plan_(plan),
        dir_(dir),
        jobs_(jobs),
        wrapper_(wrapper),
        self_(self),
        plugins_(plugins),
        progress_(progress),
        run_in_child_(wrapper.empty() && childProgram().empty() && plugins.empty()
                          ? std::move(run_in_child)
                          : nullptr) {}

  /// Runs `to_do` until all have ended or a stop signal came and the running ones have ended.
  void run(const std::vector<int>& to_do) {
    to_do_ = &to_do;
    while ((pool_.stopSignal() == 0 && next_ < to_do.size()) || pool_.running() > 0) {
      startRuns();
      collectExits();
      forwardStop();
      progress_.tick();
    }
  }

  int stopSignal() const { return pool_.stopSignal(); }
  /// The runs that failed (their failure.json written).
  int failed() const { return failed_; }
  /// The runs that a rerun has to run: never started, or stopped by the signal.
  int left() const { return static_cast<int>(to_do_->size() - next_) + interrupted_; }

 private:
  void startRuns() {
    while (pool_.stopSignal() == 0 && next_ < to_do_->size() &&
           pool_.running() < static_cast<std::size_t>(jobs_)) {
      startRun((*to_do_)[next_++]);
    }
  }

  void startRun(int k) {
    const fs::path run_dir = batchRunDir(dir_.string(), k);
    fs::create_directories(run_dir);
    fs::remove(run_dir / "failure.json");
    removeTemporaryFiles(run_dir.string());  // from a batch killed outright (SIGKILL)
    try {
      writeFileAtomically(run_dir / "scenario.yaml", plan_.scenarioOf(k).toYaml(versionString()));
    } catch (const ScenarioError& e) {
      writeFailure(run_dir, plan_, k, e.what(), nullptr, "");
      progress_.note("run " + std::to_string(k) + " failed: " + e.what());
      progress_.runEnded(true);
      ++failed_;
      return;
    }
    ChildCommand c;
    c.argv = wrapper_;
    c.argv.insert(c.argv.end(), self_.begin(), self_.end());
    for (const std::string& a : {std::string("run"), (run_dir / "scenario.yaml").string(),
                                 std::string("--out"), run_dir.string()}) {
      c.argv.push_back(a);
    }
    for (const std::string& p : plugins_) {  // every run loads the batch's plug-ins
      c.argv.push_back("--plugin");
      c.argv.push_back(p);
    }
    c.env_overrides = kChildEnvironment;
    c.stdout_path = (run_dir / "stdout.txt").string();
    c.stderr_path = (run_dir / "stderr.txt").string();
    if (run_in_child_) {
      pool_.startForked(k, c, [&]() { return run_in_child_(c.argv); });
    } else {
      pool_.start(k, c);
    }
  }

  void collectExits() {
    for (const ChildExit& e : pool_.wait(kWaitSlice)) {
      const fs::path run_dir = batchRunDir(dir_.string(), e.id);
      const bool complete = fs::exists(run_dir / "summary.json");
      if (complete && !e.signaled && e.code == 0) {
        progress_.runEnded(false);
        continue;
      }
      // A run killed while it wrote its outputs leaves their temporary files; nothing else
      // writes to its folder now.
      removeTemporaryFiles(run_dir.string());
      const bool stopped = pool_.stopSignal() != 0 && e.signaled &&
                           (e.code == SIGINT || e.code == SIGTERM || e.code == SIGKILL);
      if (stopped) {
        ++interrupted_;  // not a failure: a rerun runs it again
        continue;
      }
      const std::string tail = stderrTail(run_dir / "stderr.txt");
      std::string reason = e.describe();
      if (!e.signaled && e.code == 0) reason += " without summary.json";
      if (!lastLine(tail).empty()) reason += ": " + lastLine(tail);
      fs::remove(run_dir / "summary.json");
      writeFailure(run_dir, plan_, e.id, reason, &e, tail);
      progress_.note("run " + std::to_string(e.id) + " failed: " + reason + " (see " +
                     (run_dir / "stderr.txt").string() + ")");
      progress_.runEnded(true);
      ++failed_;
    }
  }

  /// The first stop signal goes on to the children; a second one kills them.
  void forwardStop() {
    if (pool_.stopSignal() != 0 && !forwarded_) {
      forwarded_ = true;
      pool_.signalAll(pool_.stopSignal());
      progress_.note("stopping: " + std::string(strsignal(pool_.stopSignal())) + " forwarded to " +
                     std::to_string(pool_.running()) + " running runs; waiting for them");
    }
    if (pool_.stopCount() > 1 && !killed_) {
      killed_ = true;
      pool_.signalAll(SIGKILL);
    }
  }

  const BatchPlan& plan_;
  const fs::path& dir_;
  const int jobs_;
  const std::vector<std::string>& wrapper_;
  const std::vector<std::string>& self_;
  const std::vector<std::string>& plugins_;
  BatchProgress& progress_;
  /// Set: each run is forked from this process and calls it (BatchOptions::run_in_child).
  std::function<int(const std::vector<std::string>&)> run_in_child_;
  ProcessPool pool_;
  const std::vector<int>* to_do_ = nullptr;
  std::size_t next_ = 0;
  int interrupted_ = 0;
  int failed_ = 0;
  bool forwarded_ = false, killed_ = false;
};

void writeShardMarker(const fs::path& dir, const OwnedRuns& owned) {
  Json marker;
  marker["shard"] = owned.shard_index;
  marker["of"] = owned.shard_count;
  marker["first_run"] = owned.range.begin;
  marker["last_run"] = owned.range.end - 1;
  marker["fieldtrack_version"] = versionString();
  fs::create_directories(dir / "shards");
  writeFileAtomically(dir / "shards" / shardMarkerName(owned.shard_index, owned.shard_count),
                      marker.dump(2) + "\n");
}

}  // namespace

void setBatchChildProgram(std::vector<std::string> argv) { childProgram() = std::move(argv); }

int runBatch(const Scenario& base, const BatchOptions& options) {
  const BatchPlan plan(base, options.runs, options.vary, options.faults);
  const OwnedRuns owned = ownedRuns(plan, options.shard);
  if (options.jobs < 0) {
    throw ScenarioError("--jobs", "", "expected at least 1, found " + std::to_string(options.jobs));
  }
  const int jobs = options.jobs > 0 ? options.jobs : availableCpus();
  const std::vector<std::string> wrapper = wrapperWords();
  const std::vector<std::string> self = selfExecutable();

  const fs::path dir(options.out_dir);
  fs::create_directories(dir);
  const std::string what = "the batch directory " + dir.string();
  const DirectoryLock batch_lock(
      (dir / kLock).string(),
      owned.shard_count ? DirectoryLock::Mode::kShared : DirectoryLock::Mode::kExclusive, what);
  std::optional<DirectoryLock> shard_lock;
  if (owned.shard_count != 0) {
    fs::create_directories(dir / "shards");
    shard_lock.emplace(
        // Not named like a completion record (I-of-N.json), which missingShards() counts.
        (dir / "shards" /
         (std::to_string(owned.shard_index) + "-of-" + std::to_string(owned.shard_count) + ".lock"))
            .string(),
        DirectoryLock::Mode::kExclusive, "shard " + options.shard + " of " + what);
  }
  fs::create_directories(dir / "runs");
  checkOrWriteManifest(dir, plan);

  const std::vector<int> to_do = runsToDo(dir, owned.range);
  const int already_done = owned.range.end - owned.range.begin - static_cast<int>(to_do.size());
  printBatchStart(plan, options.shard, owned, already_done, static_cast<int>(to_do.size()), jobs,
                  dir);

  BatchProgress progress(stdout, ::isatty(STDOUT_FILENO) == 1, owned.range.end - owned.range.begin,
                         already_done, static_cast<int>(to_do.size()));
  int stop_signal = 0, left = 0, failed = 0;
  {
    // The runner's pool blocks SIGINT and SIGTERM while it lives; it ends here, so that the
    // summary below is stopped by a signal like any other program.
    BatchRunner runner(plan, dir, jobs, wrapper, self, options.plugins, progress,
                       options.run_in_child);
    runner.run(to_do);
    progress.finish();
    stop_signal = runner.stopSignal();
    left = runner.left();
    failed = runner.failed();
  }

  if (stop_signal != 0) {
    if (owned.shard_count == 0 && options.write_outputs) writeStoppedSummary(dir, plan, stop_signal);
    std::printf(
        "batch: stopped by signal %d (%s); %d runs left to run: rerun the same command "
        "to finish them\n",
        stop_signal, strsignal(stop_signal), left);
    std::fflush(stdout);
    return 128 + stop_signal;
  }
  if (owned.shard_count != 0) {
    writeShardMarker(dir, owned);
    std::printf("batch: shard %s done; merge the shards with: fieldtrack batch --merge %s\n",
                options.shard.c_str(), dir.c_str());
    if (failed > 0) {
      std::fprintf(stderr,
                   "fieldtrack batch: %d runs of shard %s failed (see their "
                   "failure.json); a rerun retries them\n",
                   failed, options.shard.c_str());
      return 1;
    }
    return 0;
  }
  if (!options.write_outputs) return 0;
  const NotOk not_ok = writeOutputs(dir, plan);
  if (!not_ok.failed.empty()) {
    std::fprintf(stderr,
                 "fieldtrack batch: %zu of %d runs failed (runs %s; see their failure.json); the "
                 "batch is not complete, and a rerun retries them\n",
                 not_ok.failed.size(), plan.runCount(), rangesText(not_ok.failed).c_str());
    return 1;
  }
  return faultContractHolds(dir) ? 0 : 1;
}

BatchPlan readBatchManifest(const std::string& dir) { return planFromManifest(dir); }

int mergeBatch(const std::string& dir_text) {
  const fs::path dir(dir_text);
  const BatchPlan plan = planFromManifest(dir);  // first: it names a directory that is no batch's
  const DirectoryLock lock((dir / kLock).string(), DirectoryLock::Mode::kExclusive,
                           "the batch directory " + dir.string());
  const NotOk not_ok = writeOutputs(dir, plan);
  if (!not_ok.failed.empty()) {
    std::fprintf(stderr, "fieldtrack batch --merge %s: %zu of %d runs failed (runs %s)\n",
                 dir.c_str(), not_ok.failed.size(), plan.runCount(),
                 rangesText(not_ok.failed).c_str());
  }
  const std::vector<int>& missing = not_ok.missing;
  if (missing.empty()) return not_ok.failed.empty() ? 0 : 1;
  std::string message = "fieldtrack batch --merge " + dir.string() + ": " +
                        std::to_string(missing.size()) + " of " + std::to_string(plan.runCount()) +
                        " runs missing (runs " + rangesText(missing) + ")";
  const std::vector<std::string> shards = missingShards(dir, plan, missing);
  if (!shards.empty()) {
    message += "; not finished: ";
    for (std::size_t i = 0; i < shards.size(); ++i) message += (i ? ", " : "") + shards[i];
  }
  std::fprintf(stderr, "%s; the outputs are marked incomplete\n", message.c_str());
  return 1;
}

}  // namespace ft
