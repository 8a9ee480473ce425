// fieldtrack: the command line (docs/design.md, section 10). cliMain() is the whole program; the
// executable (fieldtrack_main.cc) and the Python module (`python3 -m fieldtrack`) call it.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "experiments/batch.h"
#include "experiments/batch_plan.h"
#include "experiments/bench.h"
#include "experiments/bench_pair.h"
#include "experiments/budget.h"
#include "experiments/cli.h"
#include "experiments/plugin.h"
#include "experiments/replay.h"
#include "experiments/report.h"
#include "experiments/run.h"
#include "experiments/run_directory.h"
#include "experiments/tune.h"
#include "experiments/video.h"
#include "render/batch_figures.h"
#include "render/figures.h"

namespace {

struct ScenarioArgs {
  std::vector<std::string> plugins;
  std::string file;
  std::string preset;
  std::vector<std::string> sets;
  /// As text: the seed key's own parser reads it, so that a seed out of range is an error rather
  /// than a value clamped on the way in.
  std::string seed;
  CLI::Option* seed_option = nullptr;  ///< given on the command line?
};

void addPluginOption(CLI::App* app, std::vector<std::string>& plugins) {
  app->add_option("--plugin", plugins,
                  "load a plug-in (a shared library) that registers components (repeatable)")
      ->allow_extra_args(false);
}

void addScenarioOptions(CLI::App* app, ScenarioArgs& a) {
  addPluginOption(app, a.plugins);
  app->add_option("scenario", a.file, "scenario YAML file (default: the built-in paper scenario)");
  app->add_option("--preset", a.preset,
                  "preset: paper, dry, mud, hard, kinematic (fieldtrack keys lists them)");
  app->add_option("--set", a.sets, "override a scenario key: --set key=value (repeatable)")
      ->allow_extra_args(false);
  a.seed_option = app->add_option("--seed", a.seed, "random seed (same as --set seed=N)");
}

/// The options of `fieldtrack video` (and their defaults for `run --video`).
struct VideoArgs {
  ft::VideoOptions options;
  std::string backend = "osmesa";
};

void addVideoOptions(CLI::App* app, VideoArgs& a) {
  app->add_option("--width", a.options.width_px, "frame width [px], even")
      ->check(CLI::Range(16, 8192));
  app->add_option("--height", a.options.height_px, "frame height [px], even")
      ->check(CLI::Range(16, 8192));
  app->add_option("--fps", a.options.fps, "frames per second of simulated time")
      ->check(CLI::Range(1.0, 240.0));
  app->add_option("--backend", a.backend, "off-screen OpenGL: osmesa or egl (surfaceless)")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  app->add_option("--msaa", a.options.msaa_samples,
                  "multisamples per pixel (1 = none; on llvmpipe 2 costs as much as 4)")
      ->check(CLI::Range(1, 16));
  app->add_flag("!--no-edge-aa", a.options.edge_antialiasing,
                "skip the edge blend that anti-aliases a 1-sample frame on the CPU");
  app->add_option("--x264-preset", a.options.x264_preset,
                  "x264's preset (a slower one writes a smaller file)")
      ->check(CLI::IsMember(
          std::vector<std::string>(std::begin(ft::kX264Presets), std::end(ft::kX264Presets))))
      ->capture_default_str();
  app->add_option("--x264-threads", a.options.x264_threads,
                  "x264's threads (0 = x264 chooses, 1.5 per core)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
}

/// Renders DIR/video.mp4 from the record and says so.
void makeVideo(const std::string& dir, VideoArgs a) {
  a.options.backend = *ft::glBackendFromName(a.backend);
  const ft::VideoStats v = ft::writeRunVideo(dir, a.options);
  std::printf("wrote %s/video.mp4: %d frames %dx%d at %g fps in %.1f s (%.1f frames/s; %s)\n",
              dir.c_str(), v.frames, a.options.width_px, a.options.height_px, a.options.fps,
              v.total_s, v.total_s > 0 ? v.frames / v.total_s : 0.0, v.renderer.c_str());
  if (v.frames > 0) {
    const double ms = 1e3 / v.frames;
    std::printf("  wall ms a frame: scene %.1f (GL thread), overlay %.1f, encode %.1f\n",
                v.scene_s * ms, v.overlay_s * ms, v.encode_s * ms);
  }
}

ft::Scenario resolveScenario(const ScenarioArgs& a) {
  ft::Scenario sc = ft::Scenario::defaults();
  if (!a.preset.empty()) sc.applyPreset(a.preset);
  if (!a.file.empty()) sc.mergeYamlFile(a.file);
  for (const std::string& s : a.sets) sc.set(s);
  // Through the registry, so a seed out of range gets the same error as --set seed=N.
  if (a.seed_option != nullptr && a.seed_option->count() > 0) {
    sc.set("seed", a.seed, "--seed");
  }
  return sc;
}

// ---- The subcommands: each one's options, how it is added, and what it does -------------------

struct RunCommand {
  CLI::App* app = nullptr;
  ScenarioArgs scenario;
  std::string out_dir;
  bool figures = false, video = false, log_measurements = false;
  VideoArgs video_args;  ///< the defaults of `fieldtrack video`
};

void add(CLI::App& root, RunCommand& c) {
  c.app = root.add_subcommand("run", "run one closed-loop scenario into a run directory");
  addScenarioOptions(c.app, c.scenario);
  c.app->add_option("--out", c.out_dir, "run directory to write")->required();
  c.app->add_flag("--figures", c.figures, "also write the paper's figures into DIR/figures");
  c.app->add_flag("--video", c.video, "also write the video into DIR/video.mp4 (from the record)");
  c.app->add_flag("--log-measurements", c.log_measurements,
                  "also write DIR/measurements.csv, what the estimator saw, for fieldtrack replay");
}

int execute(const RunCommand& c) {
  const ft::Scenario sc = resolveScenario(c.scenario);
  ft::checkRunDirectoryWritable(c.out_dir, "--out");
  const ft::RunResult r = ft::runScenario(sc);
  ft::writeRunDirectory(c.out_dir, sc, r, ft::RunDirectoryOptions{c.log_measurements});
  if (c.figures) ft::writeRunFigures(c.out_dir);
  std::cout << ft::runReport(sc, r) << "wrote " << c.out_dir << "\n";
  // The video is rendered after the closed loop, from the files just written.
  if (c.video) makeVideo(c.out_dir, c.video_args);
  return 0;
}

struct ReplayCommand {
  CLI::App* app = nullptr;
  std::string log;
  ScenarioArgs scenario;
  ft::ReplayOptions options;
  std::string out_dir;
};

void add(CLI::App& root, ReplayCommand& c) {
  c.app = root.add_subcommand(
      "replay",
      "run the scenario's estimator over a measurement log (a run's measurements.csv or a "
      "tractor's log, docs/outputs.md) into a directory of a run's schema");
  c.app->add_option("log", c.log, "measurement log (CSV)")->required();
  addScenarioOptions(c.app, c.scenario);
  c.app
      ->add_option("--max-gap", c.options.max_gap_s,
                   "longest stretch of missing rows filled with invalid-fix samples [s]")
      ->check(CLI::Range(0.0, 3600.0));
  c.app->add_option("--out", c.out_dir, "directory to write")->required();
}

int execute(const ReplayCommand& c) {
  // Everything is read, checked and computed before DIR is touched.
  const ft::Scenario sc = resolveScenario(c.scenario);
  const ft::MeasurementLog log = ft::readMeasurementLog(c.log);
  const ft::ReplayResult r = ft::replayLog(log, sc, c.options);
  ft::writeReplayDirectory(c.out_dir, sc, r, log, c.log, c.scenario.file);
  std::printf("replayed %zu rows (%d filled, %d invalid fixes) of %s through %s; wrote %s\n",
              r.log_rows, r.filled_samples, r.invalid_fixes, c.log.c_str(),
              r.run.estimator_name.c_str(), c.out_dir.c_str());
  return 0;
}

struct BenchCommand {
  CLI::App* app = nullptr;
  ScenarioArgs scenario;
  bool json = false;
  int samples = 1000;
  std::string pair;  ///< the other fieldtrack executable; empty: time this one in-process
  int rounds = 5;
};

/// The scenario options as given, for a child `bench` that must time the same problem.
std::vector<std::string> scenarioArgv(const ScenarioArgs& a) {
  std::vector<std::string> v;
  for (const std::string& p : a.plugins) v.insert(v.end(), {"--plugin", p});
  if (!a.file.empty()) v.push_back(a.file);
  if (!a.preset.empty()) v.insert(v.end(), {"--preset", a.preset});
  for (const std::string& s : a.sets) v.insert(v.end(), {"--set", s});
  if (a.seed_option != nullptr && a.seed_option->count() > 0) v.insert(v.end(), {"--seed", a.seed});
  return v;
}

void add(CLI::App& root, BenchCommand& c) {
  c.app = root.add_subcommand("bench", "solver phase timings on the paper's problem");
  addScenarioOptions(c.app, c.scenario);
  c.app->add_flag("--json", c.json, "print one JSON object");
  c.app->add_option("--samples", c.samples, "closed-loop samples to time (at least)")
      ->check(CLI::Range(1, 10000000));
  auto* pair = c.app->add_option("--pair", c.pair,
                                 "another fieldtrack executable: time both, alternating, and "
                                 "print the ratios this/other (medians over the rounds)")
                   ->check(CLI::ExistingFile);
  c.app->add_option("--rounds", c.rounds, "rounds of --pair (each runs both once)")
      ->check(CLI::Range(1, 1000))
      ->needs(pair);
}

int execute(const BenchCommand& c) {
  if (!c.pair.empty()) {
    // Both sides are child processes, so neither has the other's warm caches or heap.
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
    if (self.filename().string().rfind("python", 0) == 0) {
      std::cerr << "fieldtrack bench --pair: run it from the fieldtrack executable, not from "
                   "python3 -m fieldtrack (A is the running executable)\n";
      return 2;
    }
    ft::BenchPairOptions o;
    o.binary_a = self.string();
    o.binary_b = std::filesystem::absolute(c.pair).string();
    o.bench_args = scenarioArgv(c.scenario);
    o.bench_args.insert(o.bench_args.end(), {"--samples", std::to_string(c.samples)});
    o.rounds = c.rounds;
    const auto j = ft::benchPair(o);
    std::cout << (c.json ? j.dump(2) + "\n" : ft::benchPairReport(j));
    return 0;
  }
  const auto j = ft::benchPhases(resolveScenario(c.scenario), c.samples);
  std::cout << (c.json ? j.dump(2) + "\n" : ft::benchReport(j));
  return 0;
}

struct ListCommand {
  CLI::App* app = nullptr;
  std::vector<std::string> plugins;
};

void add(CLI::App& root, ListCommand& keys, ListCommand& components) {
  keys.app = root.add_subcommand("keys", "list every scenario key");
  addPluginOption(keys.app, keys.plugins);
  components.app = root.add_subcommand(
      "components", "list the registered plants, estimators, controllers, references and soils");
  addPluginOption(components.app, components.plugins);
}

struct DirCommand {
  CLI::App* app = nullptr;
  std::string dir;
  VideoArgs video;
  std::vector<std::string> plugins;  ///< `video` rebuilds the field from the run's scenario
};

void add(CLI::App& root, DirCommand& figures, DirCommand& video) {
  figures.app = root.add_subcommand(
      "figures", "re-render the figures of a recorded run or batch from its files");
  figures.app->add_option("dir", figures.dir, "run directory")->required();
  video.app = root.add_subcommand(
      "video", "render the video of a recorded run (DIR/video.mp4) from its files");
  video.app->add_option("dir", video.dir, "run directory")->required();
  addVideoOptions(video.app, video.video);
  addPluginOption(video.app, video.plugins);
}

int executeFigures(const DirCommand& c) {
  if (std::filesystem::exists(std::filesystem::path(c.dir) / "batch.csv")) {
    ft::writeBatchFigures(c.dir);
  } else {
    ft::writeRunFigures(c.dir);
  }
  std::cout << "wrote " << c.dir << "/figures\n";
  return 0;
}

/// A batch's run in a child forked from the batch (ft::BatchOptions::run_in_child).
int runInChild(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  return ft::cliMain(static_cast<int>(copy.size()), argv.data());
}

struct BatchCommand {
  CLI::App* app = nullptr;
  ScenarioArgs scenario;
  ft::BatchOptions options;
  std::string merge;
};

void add(CLI::App& root, BatchCommand& c) {
  c.app = root.add_subcommand(
      "batch",
      "many runs of a scenario in parallel, each replayable from its run directory, summarized "
      "over seeds; --merge DIR summarizes the shards written into DIR");
  addScenarioOptions(c.app, c.scenario);
  c.app
      ->add_option("--runs", c.options.runs,
                   "number of seeds; every alternative of --vary runs on every seed (seeds x "
                   "alternatives at most " +
                       std::to_string(ft::kMaxBatchRuns) + ")")
      ->check(CLI::Range(1, ft::kMaxBatchRuns));
  c.app->add_option("--jobs", c.options.jobs, "runs at a time (default: the available cores)")
      ->check(CLI::Range(1, 4096));
  c.app
      ->add_option("--vary", c.options.vary,
                   "key=uniform(a,b) | normal(m,s) (truncated to the key's range) | "
                   "choice(v1,v2,...) drawn per seed, or key=v1,v2,... alternatives crossed with "
                   "the seeds (k1+k2=v1+w1,v2+w2 sets keys together); repeatable")
      ->allow_extra_args(false);
  c.app->add_option("--faults", c.options.faults,
                    "fault profile: none, or random (per run, a combination of sensor, actuator, "
                    "solver and start faults drawn from the run's seed and written into its "
                    "scenario)");
  c.app->add_option("--shard", c.options.shard,
                    "run only the I-th of N slices of the runs, I/N (1-based), into --out");
  c.app->add_option("--out", c.options.out_dir, "batch directory to write (and resume)");
  c.app->add_option("--merge", c.merge,
                    "write batch.csv and batch_summary.json from the runs in this batch directory");
}

int execute(BatchCommand& c) {
  CLI::App* b = c.app;
  if (!c.merge.empty()) {
    if (b->count("--runs") + b->count("--out") + b->count("--vary") + b->count("--shard") +
            b->count("--faults") + b->count("--set") + b->count("--preset") + b->count("--seed") +
            b->count("scenario") + b->count("--plugin") >
        0) {
      std::cerr << "fieldtrack batch: --merge DIR takes no other options (the batch's own "
                   "are in DIR/batch_manifest.json)\n";
      return 2;
    }
    return ft::mergeBatch(c.merge);
  }
  if (c.options.runs == 0 || c.options.out_dir.empty()) {
    std::cerr << "fieldtrack batch: --runs N and --out DIR are required (or --merge DIR)\n";
    return 2;
  }
  ft::checkRunDirectoryWritable(c.options.out_dir, "--out");
  // Every run loads the plug-ins this process loaded.
  for (const ft::LoadedPlugin& p : ft::loadedPlugins()) c.options.plugins.push_back(p.path);
  c.options.run_in_child = runInChild;
  return ft::runBatch(resolveScenario(c.scenario), c.options);
}

struct BudgetCommand {
  CLI::App* app = nullptr;
  ScenarioArgs scenario;
  ft::BudgetOptions options;
};

void add(CLI::App& root, BudgetCommand& c) {
  c.app = root.add_subcommand(
      "budget",
      "an error budget: paired runs on the same seeds, each removing one error source (bumps, "
      "each sensor's noise, antenna sway, GPS dropouts, steering lag, wheel-speed loop, soil "
      "patches, estimation), and all of them together");
  addScenarioOptions(c.app, c.scenario);
  c.options.seeds = 20;
  c.app->add_option("--seeds", c.options.seeds, "seeds; every row runs on every seed")
      ->check(CLI::Range(1, 100000));
  c.app->add_option("--jobs", c.options.jobs, "runs at a time (default: the available cores)")
      ->check(CLI::Range(1, 4096));
  c.app->add_option("--out", c.options.out_dir, "budget directory to write (and resume)")
      ->required();
}

int execute(BudgetCommand& c) {
  for (const ft::LoadedPlugin& p : ft::loadedPlugins()) c.options.plugins.push_back(p.path);
  c.options.run_in_child = runInChild;
  return ft::runBudget(resolveScenario(c.scenario), c.options);
}

struct TuneCommand {
  CLI::App* app = nullptr;
  ScenarioArgs scenario;
  int seeds = 5, rounds = 10;
  std::vector<std::string> keys;
  bool json = false;
};

void add(CLI::App& root, TuneCommand& c) {
  c.app = root.add_subcommand(
      "tune", "tune the gains a controller registers (--set controller=NAME) by coordinate search");
  addScenarioOptions(c.app, c.scenario);
  c.app->add_option("--seeds", c.seeds, "seeds per evaluation (median)")
      ->check(CLI::Range(1, 1000));
  c.app->add_option("--rounds", c.rounds, "at most this many sweeps over the gains")
      ->check(CLI::Range(1, 100));
  c.app
      ->add_option("--keys", c.keys,
                   "the keys to search, comma-separated, instead of the controller's own")
      ->delimiter(',');
  c.app->add_flag("--json", c.json,
                  "print one JSON object: the search's rounds, convergence, scores, gains and "
                  "steps, with the resolved scenario");
}

int execute(const TuneCommand& c) {
  const ft::Scenario sc = resolveScenario(c.scenario);
  const ft::TuneResult t = ft::tuneController(sc, c.seeds, c.rounds, c.keys);
  if (c.json) {
    std::cout << ft::tuneJson(sc, c.seeds, c.rounds, t).dump(2) << "\n";
    return 0;
  }
  std::printf("tuning %s over %d seeds: %.4f m -> %.4f m in %d evaluations, %d round%s\n",
              sc.getString("controller").c_str(), c.seeds, t.initial_objective_m, t.objective_m,
              t.evaluations, t.rounds, t.rounds == 1 ? "" : "s");
  for (const ft::TuneMove& m : t.moves) {
    std::printf("  %s %g -> %g: %.4f m -> %.4f m\n", m.key.c_str(), m.from, m.to,
                m.objective_before_m, m.objective_after_m);
  }
  if (t.converged) {
    std::printf("  converged: no step of any gain improves the score\n");
  } else {
    std::printf(
        "  not converged: stopped at --rounds %d with a gain still moving; more rounds may "
        "improve the score\n",
        c.rounds);
  }
  for (const auto& [k, v] : t.gains) std::printf("  --set %s=%g\n", k.c_str(), v);
  return 0;
}

/// Every subcommand of the command line.
struct Commands {
  RunCommand run;
  ReplayCommand replay;
  BenchCommand bench;
  ListCommand keys, components;
  DirCommand figures, video;
  BatchCommand batch;
  BudgetCommand budget;
  TuneCommand tune;

  explicit Commands(CLI::App& root) {
    add(root, run);
    add(root, replay);
    add(root, bench);
    add(root, keys, components);
    add(root, figures, video);
    add(root, batch);
    add(root, budget);
    add(root, tune);
  }

  /// Loads the plug-ins the chosen subcommand names, before any scenario is made.
  void loadPlugins() const {
    for (const std::vector<std::string>* list :
         {&run.scenario.plugins, &replay.scenario.plugins, &bench.scenario.plugins,
          &tune.scenario.plugins, &batch.scenario.plugins, &budget.scenario.plugins, &keys.plugins,
          &components.plugins, &video.plugins}) {
      for (const std::string& p : *list) ft::loadPlugin(p);
    }
  }

  int execute() {
    if (*run.app) return ::execute(run);
    if (*replay.app) return ::execute(replay);
    if (*bench.app) return ::execute(bench);
    if (*tune.app) return ::execute(tune);
    if (*batch.app) return ::execute(batch);
    if (*budget.app) return ::execute(budget);
    if (*figures.app) return executeFigures(figures);
    if (*video.app) {
      makeVideo(video.dir, video.video);
      return 0;
    }
    if (*keys.app) std::cout << ft::Scenario::keysTable();
    if (*components.app) std::cout << ft::componentsTable();
    return 0;
  }
};

}  // namespace

int ft::cliMain(int argc, char** argv) {
  CLI::App app{"fieldtrack: MHE and NMPC path tracking of a tractor under wheel slip"};
  app.require_subcommand(1);
  app.set_version_flag("--version", ft::versionString());
  Commands commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    commands.loadPlugins();
    return commands.execute();
  } catch (const ft::PluginError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const ft::ScenarioError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const ft::MeasurementLogError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const ft::ReplayError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 1;
  }
}
