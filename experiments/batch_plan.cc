#include "experiments/batch_plan.h"

#include "experiments/fault_profile.h"

#include <algorithm>
#include <charconv>
#include <system_error>

namespace ft {
namespace {

constexpr int kSeedBits = 53;

}  // namespace

BatchPlan::BatchPlan(Scenario base, int seeds, const std::vector<std::string>& vary_args,
                     std::string faults)
    : base_(std::move(base)), seeds_(seeds), faults_(std::move(faults)) {
  drawFaultProfile(faults_, 0, "");  // an unknown profile is refused before anything runs
  if (seeds < 1 || seeds > kMaxBatchRuns) {
    throw ScenarioError(
        "--runs", "",
        "expected 1 to " + std::to_string(kMaxBatchRuns) + " runs, found " + std::to_string(seeds));
  }
  std::vector<std::string> seen;
  for (const std::string& arg : vary_args) {
    VarySpec spec = parseVarySpec(arg, base_);
    for (const std::string& key : spec.keys) {
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        throw ScenarioError("--vary " + arg, key, "key '" + key + "' is varied twice");
      }
      seen.push_back(key);
    }
    specs_.push_back(std::move(spec));
  }

  // The run count, checked in 64 bits before anything of its size is built.
  long long runs = seeds;
  std::string lists;
  for (const VarySpec& spec : specs_) {
    if (spec.isDrawn()) continue;
    runs *= static_cast<long long>(spec.values.size());
    lists += " x " + std::to_string(spec.values.size()) + " (--vary " + spec.keys.front() + ")";
    if (runs > kMaxBatchRuns) {
      throw ScenarioError("--runs", "",
                          "--runs " + std::to_string(seeds) + lists + " is more than " +
                              std::to_string(kMaxBatchRuns) +
                              " runs, the most one batch holds; split it into several batches");
    }
  }

  // The cross product of the comma lists, the last list varying fastest.
  alternatives_ = {Alternative{}};
  for (const VarySpec& spec : specs_) {
    if (spec.isDrawn()) continue;
    std::vector<Alternative> crossed;
    for (const Alternative& alt : alternatives_) {
      for (const std::vector<std::string>& values : spec.values) {
        Alternative next = alt;
        for (std::size_t i = 0; i < spec.keys.size(); ++i) {
          next.settings.emplace_back(spec.keys[i], values[i]);
        }
        crossed.push_back(std::move(next));
      }
    }
    alternatives_ = std::move(crossed);
  }
  for (Alternative& alt : alternatives_) {
    for (const auto& [key, value] : alt.settings) {
      alt.label += (alt.label.empty() ? "" : ";") + key + "=" + value;
    }
    if (alt.label.empty()) alt.label = "base";
  }
}

std::uint64_t BatchPlan::batchSeed() const {
  return static_cast<std::uint64_t>(base_.getInt("seed"));
}

int BatchPlan::runCount() const { return seeds_ * static_cast<int>(alternatives_.size()); }

int BatchPlan::seedIndexOf(int run) const { return run / static_cast<int>(alternatives_.size()); }

int BatchPlan::alternativeOf(int run) const { return run % static_cast<int>(alternatives_.size()); }

long long BatchPlan::seedOf(int seed_index) const {
  const std::uint64_t s =
      deriveSeed(batchSeed(), "batch.run." + std::to_string(seed_index)) >> (64 - kSeedBits);
  return static_cast<long long>(s);
}

std::vector<std::string> BatchPlan::variedKeys() const {
  std::vector<std::string> keys;
  for (const bool drawn : {false, true}) {
    for (const VarySpec& spec : specs_) {
      if (spec.isDrawn() == drawn) keys.insert(keys.end(), spec.keys.begin(), spec.keys.end());
    }
  }
  return keys;
}

std::vector<std::string> BatchPlan::variedValues(int run) const {
  const Scenario sc = scenarioOf(run);
  std::vector<std::string> values;
  for (const std::string& key : variedKeys()) values.push_back(sc.text(key));
  return values;
}

Scenario BatchPlan::scenarioOf(int run) const {
  Scenario sc = base_;
  const long long seed = seedOf(seedIndexOf(run));
  sc.set("seed", std::to_string(seed), "batch run " + std::to_string(run));
  for (const auto& [key, value] : alternatives_[alternativeOf(run)].settings) {
    sc.set(key, value, "--vary " + key);
  }
  for (const VarySpec& spec : specs_) {
    if (!spec.isDrawn()) continue;
    RandomStream stream(static_cast<std::uint64_t>(seed), "batch.vary." + spec.keys.front());
    sc.set(spec.keys.front(), drawVaryValue(spec, stream), "--vary " + spec.text);
  }
  for (const auto& [key, value] :
       drawFaultProfile(faults_, static_cast<std::uint64_t>(seed), sc.getString("controller"))) {
    sc.set(key, value, "--faults " + faults_);
  }
  return sc;
}

RunRange BatchPlan::shard(int index, int count) const {
  const long long runs = runCount();
  return {static_cast<int>((index - 1) * runs / count), static_cast<int>(index * runs / count)};
}

std::pair<int, int> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  int index = 0, count = 0;
  bool ok = slash != std::string::npos;
  if (ok) {
    const char* begin = text.data();
    const char* mid = begin + slash;
    const char* end = begin + text.size();
    const auto a = std::from_chars(begin, mid, index);
    const auto b = std::from_chars(mid + 1, end, count);
    ok = a.ec == std::errc() && a.ptr == mid && b.ec == std::errc() && b.ptr == end;
  }
  if (!ok || count < 1 || index < 1 || index > count) {
    throw ScenarioError("--shard", "",
                        "expected I/N with 1 <= I <= N (e.g. 2/4), found '" + text + "'");
  }
  return {index, count};
}

}  // namespace ft
