// fieldtrack: the command line (DESIGN.md section 8).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "experiments/batch.h"
#include "experiments/bench.h"
#include "experiments/plugin.h"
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
  long long seed = 0;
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
  app->add_option("--preset", a.preset, "preset: paper, dry, mud, hard");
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
}

/// Renders DIR/video.mp4 from the record and says so.
void makeVideo(const std::string& dir, VideoArgs a) {
  a.options.backend = *ft::glBackendFromName(a.backend);
  const ft::VideoStats v = ft::writeRunVideo(dir, a.options);
  std::printf("wrote %s/video.mp4: %d frames %dx%d at %g fps in %.1f s (%.1f frames/s; %s)\n",
              dir.c_str(), v.frames, a.options.width_px, a.options.height_px, a.options.fps,
              v.total_s, v.total_s > 0 ? v.frames / v.total_s : 0.0, v.renderer.c_str());
}

ft::Scenario resolveScenario(const ScenarioArgs& a) {
  ft::Scenario sc = ft::Scenario::defaults();
  if (!a.preset.empty()) sc.applyPreset(a.preset);
  if (!a.file.empty()) sc.mergeYamlFile(a.file);
  for (const std::string& s : a.sets) sc.set(s);
  // Through the registry, so a seed out of range gets the same error as --set seed=N.
  if (a.seed_option != nullptr && a.seed_option->count() > 0) {
    sc.set("seed", std::to_string(a.seed), "--seed");
  }
  return sc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fieldtrack: MHE and NMPC path tracking of a tractor under wheel slip"};
  app.require_subcommand(1);
  app.set_version_flag("--version", ft::versionString());

  ScenarioArgs run_args;
  std::string out_dir;
  bool figures = false, video = false;
  CLI::App* run = app.add_subcommand("run", "run one closed-loop scenario into a run directory");
  addScenarioOptions(run, run_args);
  run->add_option("--out", out_dir, "run directory to write")->required();
  run->add_flag("--figures", figures, "also write the paper's figures into DIR/figures");
  run->add_flag("--video", video, "also write the video into DIR/video.mp4 (from the record)");
  VideoArgs run_video;

  ScenarioArgs bench_args;
  bool bench_json = false;
  int bench_samples = 1000;
  CLI::App* bench = app.add_subcommand("bench", "solver phase timings on the paper's problem");
  addScenarioOptions(bench, bench_args);
  bench->add_flag("--json", bench_json, "print one JSON object");
  bench->add_option("--samples", bench_samples, "closed-loop samples to time (at least)")
      ->check(CLI::Range(1, 10000000));

  std::vector<std::string> keys_plugins, components_plugins;
  CLI::App* keys = app.add_subcommand("keys", "list every scenario key");
  addPluginOption(keys, keys_plugins);
  CLI::App* components = app.add_subcommand(
      "components", "list the registered plants, estimators, controllers, references and soils");
  addPluginOption(components, components_plugins);

  std::string figures_dir;
  CLI::App* figures_cmd = app.add_subcommand(
      "figures", "re-render the figures of a recorded run or batch from its files");
  figures_cmd->add_option("dir", figures_dir, "run directory")->required();

  std::string video_dir;
  VideoArgs video_args;
  CLI::App* video_cmd = app.add_subcommand(
      "video", "render the video of a recorded run (DIR/video.mp4) from its files");
  video_cmd->add_option("dir", video_dir, "run directory")->required();
  addVideoOptions(video_cmd, video_args);

  ScenarioArgs batch_args;
  ft::BatchOptions batch_options;
  std::string batch_merge;
  CLI::App* batch = app.add_subcommand(
      "batch",
      "many runs of a scenario in parallel, each replayable from its run directory, summarized "
      "over seeds; --merge DIR summarizes the shards written into DIR");
  addScenarioOptions(batch, batch_args);
  batch
      ->add_option("--runs", batch_options.runs,
                   "number of seeds; every alternative of --vary runs on every seed")
      ->check(CLI::Range(1, 10000000));
  batch->add_option("--jobs", batch_options.jobs, "runs at a time (default: the available cores)")
      ->check(CLI::Range(1, 4096));
  batch
      ->add_option("--vary", batch_options.vary,
                   "key=uniform(a,b) | normal(m,s) (truncated to the key's range) | "
                   "choice(v1,v2,...) drawn per seed, or key=v1,v2,... alternatives crossed with "
                   "the seeds (k1+k2=v1+w1,v2+w2 sets keys together); repeatable")
      ->allow_extra_args(false);
  batch->add_option("--shard", batch_options.shard,
                    "run only the I-th of N slices of the runs, I/N (1-based), into --out");
  batch->add_option("--out", batch_options.out_dir, "batch directory to write (and resume)");
  batch->add_option("--merge", batch_merge,
                    "write batch.csv and batch_summary.json from the runs in this batch directory");

  ScenarioArgs tune_args;
  int tune_seeds = 5, tune_rounds = 10;
  CLI::App* tune = app.add_subcommand(
      "tune",
      "tune the gains of a baseline (--set controller=pure_pursuit|stanley) by coordinate search");
  addScenarioOptions(tune, tune_args);
  tune->add_option("--seeds", tune_seeds, "seeds per evaluation (median)")
      ->check(CLI::Range(1, 1000));
  tune->add_option("--rounds", tune_rounds, "at most this many sweeps over the gains")
      ->check(CLI::Range(1, 100));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    for (const std::vector<std::string>* list :
         {&run_args.plugins, &bench_args.plugins, &tune_args.plugins, &batch_args.plugins,
          &keys_plugins, &components_plugins}) {
      for (const std::string& p : *list) ft::loadPlugin(p);
    }
    batch_options.plugins.clear();
    for (const ft::LoadedPlugin& p : ft::loadedPlugins()) batch_options.plugins.push_back(p.path);
    if (*run) {
      const ft::Scenario sc = resolveScenario(run_args);
      const ft::RunResult r = ft::runScenario(sc);
      ft::writeRunDirectory(out_dir, sc, r);
      if (figures) ft::writeRunFigures(out_dir);
      std::cout << ft::runReport(sc, r) << "wrote " << out_dir << "\n";
      // The video is rendered after the closed loop, from the files just written.
      if (video) makeVideo(out_dir, run_video);
      return 0;
    }
    if (*bench) {
      const ft::Scenario sc = resolveScenario(bench_args);
      const auto j = ft::benchPhases(sc, bench_samples);
      if (bench_json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << ft::benchReport(j);
      }
      return 0;
    }
    if (*tune) {
      const ft::Scenario sc = resolveScenario(tune_args);
      const ft::TuneResult t = ft::tuneController(sc, tune_seeds, tune_rounds);
      std::printf("tuning %s over %d seeds: %.4f m -> %.4f m in %d evaluations\n",
                  sc.getString("controller").c_str(), tune_seeds, t.initial_objective_m,
                  t.objective_m, t.evaluations);
      for (const std::string& l : t.log) std::printf("  %s\n", l.c_str());
      for (const auto& [k, v] : t.gains) std::printf("  --set %s=%g\n", k.c_str(), v);
      return 0;
    }
    if (*batch) {
      if (!batch_merge.empty()) {
        if (batch->count("--runs") + batch->count("--out") + batch->count("--vary") +
                batch->count("--shard") + batch->count("--set") + batch->count("--preset") +
                batch->count("--seed") + batch->count("scenario") >
            0) {
          std::cerr << "fieldtrack batch: --merge DIR takes no other options (the batch's own "
                       "are in DIR/batch_manifest.json)\n";
          return 2;
        }
        return ft::mergeBatch(batch_merge);
      }
      if (batch_options.runs == 0 || batch_options.out_dir.empty()) {
        std::cerr << "fieldtrack batch: --runs N and --out DIR are required (or --merge DIR)\n";
        return 2;
      }
      return ft::runBatch(resolveScenario(batch_args), batch_options);
    }
    if (*figures_cmd) {
      if (std::filesystem::exists(std::filesystem::path(figures_dir) / "batch.csv")) {
        ft::writeBatchFigures(figures_dir);
      } else {
        ft::writeRunFigures(figures_dir);
      }
      std::cout << "wrote " << figures_dir << "/figures\n";
      return 0;
    }
    if (*video_cmd) {
      makeVideo(video_dir, video_args);
      return 0;
    }
    if (*keys) {
      std::cout << ft::Scenario::keysTable();
      return 0;
    }
    if (*components) {
      std::cout << ft::componentsTable();
      return 0;
    }
  } catch (const ft::PluginError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const ft::ScenarioError& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fieldtrack: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
