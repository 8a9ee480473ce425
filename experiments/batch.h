#pragma once
// `fieldtrack batch` (docs/design.md, section 10): many runs of one scenario, each a child
// process (`fieldtrack run DIR/runs/<k>/scenario.yaml --out DIR/runs/<k>`), `jobs` at a time, into
// one batch directory; then batch.csv and batch_summary.json over them.
//
// Resumable: a run whose summary.json exists is complete and never run again; a rerun of the same
// command runs the rest (failed runs included, as a crash may not recur). DIR/batch_manifest.json
// records the options that define the runs (the resolved base scenario, --runs, --vary); a rerun
// into DIR with other options is refused, naming the difference. SIGINT or SIGTERM is forwarded
// to the running children; the batch waits for them and exits 128 + the signal, and what finished
// stays finished. A second signal kills the children outright.
//
// Shards: `--shard I/N` runs the I-th of N contiguous slices of the run indices and records its
// completion in DIR/shards/I-of-N.json; `batch --merge DIR` then writes the outputs from every
// run directory, naming the runs and shards that are missing.

#include <functional>
#include <string>
#include <vector>

#include "experiments/batch_plan.h"
#include "experiments/scenario.h"

namespace ft {

struct BatchOptions {
  int runs = 0;                   ///< seeds; runs = seeds x alternatives
  std::vector<std::string> vary;  ///< the --vary arguments, "key=SPEC"
  int jobs = 0;                   ///< children at a time; 0 = the CPUs this process may use
  std::string shard;              ///< "" or "I/N"
  std::string out_dir;
  std::vector<std::string> plugins;  ///< plug-ins every run loads (absolute paths)
  std::string faults = "none";       ///< the fault profile (fault_profile.h)
  /// false: the runs only, without batch.csv, batch_summary.json and the figures (a caller
  /// that summarizes the runs itself, e.g. `fieldtrack budget`)
  bool write_outputs = true;
  /// When set, and no wrapper, child program or plug-in is in force, each run's child is forked
  /// from this process and calls it with the run's argv (`EXE run SCENARIO --out DIR`) rather than
  /// exec'ing EXE: the child skips loading and relocating the executable's libraries, most of a
  /// run's start-up (docs/design.md, section 10). The command line sets it to its own main.
  std::function<int(const std::vector<std::string>& argv)> run_in_child;
};

/// Runs (or resumes) the batch of `base` into options.out_dir. Returns the exit status: 0 when
/// every run of the slice has ended (failed runs are recorded, not fatal), 128 + signal when
/// stopped, 1 when a fault campaign's contract is broken (fault_campaign.h). Bad options throw
/// ScenarioError before anything is written.
int runBatch(const Scenario& base, const BatchOptions& options);

/// Writes batch.csv, batch_summary.json and batch_error_samples.csv of the batch in `dir` from its
/// manifest and run directories. Returns 0 when no run is missing; 1 otherwise, after writing
/// the outputs marked incomplete and naming the missing runs and shards on stderr.
int mergeBatch(const std::string& dir);

/// The program every child of a batch runs, with its leading arguments, before `run SCENARIO
/// --out DIR`: empty (the default) for this executable (/proc/self/exe). The Python module sets
/// `python3 -m fieldtrack --import MODULE...`, so that a child can run the Python components the
/// batch's parent registered. argv[0] is a path (no PATH search).
void setBatchChildProgram(std::vector<std::string> argv);

/// The plan that DIR/batch_manifest.json records, as `batch --merge DIR` reads it (loading the
/// plug-ins it names). Throws ScenarioError naming the manifest when it is missing, malformed or
/// holds an invalid plan, std::runtime_error naming it when it cannot be read or is not JSON, and
/// PluginError for a plug-in it names that does not load. Writes nothing.
BatchPlan readBatchManifest(const std::string& dir);

/// Environment variable whose value (words split at spaces) is put before the `fieldtrack run`
/// command of every child, e.g. "nice -n 10" or "valgrind -q".
inline constexpr const char* kBatchWrapperEnv = "FIELDTRACK_BATCH_WRAPPER";

}  // namespace ft
