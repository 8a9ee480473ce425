#include "experiments/bench_pair.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "experiments/process_pool.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStats[] = {"mean", "p50", "p99", "max"};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One `bench --json` of `binary`, waited for; its output parsed.
nlohmann::json runBench(const std::string& binary, const std::vector<std::string>& args,
                        const fs::path& scratch, int id) {
  ChildCommand c;
  c.argv = {binary, "bench", "--json"};
  c.argv.insert(c.argv.end(), args.begin(), args.end());
  c.stdout_path = (scratch / ("bench" + std::to_string(id) + ".json")).string();
  c.stderr_path = (scratch / ("bench" + std::to_string(id) + ".err")).string();
  ChildExit e;
  {
    ProcessPool pool;
    pool.start(id, c);
    std::vector<ChildExit> ended;
    while (ended.empty()) {
      ended = pool.wait(std::chrono::milliseconds(1000));
      if (pool.stopSignal() != 0) {
        pool.signalAll(SIGTERM);
        throw std::runtime_error("bench --pair: stopped by signal " +
                                 std::to_string(pool.stopSignal()));
      }
    }
    e = ended.front();
  }
  if (e.signaled || e.code != 0) {
    throw std::runtime_error("bench --pair: " + binary + " bench --json ended with " +
                             e.describe() + ": " + readFile(c.stderr_path));
  }
  try {
    return nlohmann::json::parse(readFile(c.stdout_path));
  } catch (const nlohmann::json::exception& ex) {
    throw std::runtime_error("bench --pair: " + binary +
                             " bench --json printed no JSON object: " + ex.what());
  }
}

nlohmann::ordered_json side(const std::string& binary, const nlohmann::json& first) {
  return {{"binary", binary},
          {"fieldtrack_version", first.value("fieldtrack_version", "")},
          {"build", first.value("build", "")}};
}

}  // namespace

nlohmann::ordered_json pairRatios(const std::vector<nlohmann::json>& a,
                                  const std::vector<nlohmann::json>& b) {
  if (a.empty() || a.size() != b.size()) {
    throw std::invalid_argument("pairRatios: " + std::to_string(a.size()) + " rounds of A and " +
                                std::to_string(b.size()) + " of B; expected the same, >= 1");
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [phase, unused] : a.front()["timing_us"].items()) {
    (void)unused;
    if (!b.front()["timing_us"].contains(phase)) continue;
    nlohmann::ordered_json p;
    for (const char* stat : kStats) {
      std::vector<double> ratios, va, vb;
      for (std::size_t r = 0; r < a.size(); ++r) {
        const double x = a[r]["timing_us"][phase][stat].get<double>();
        const double y = b[r]["timing_us"][phase][stat].get<double>();
        ratios.push_back(x / y);
        va.push_back(x);
        vb.push_back(y);
      }
      p[stat] = {{"ratio", median(ratios)}, {"a", median(va)}, {"b", median(vb)}};
    }
    out[phase] = p;
  }
  return out;
}

nlohmann::ordered_json benchPair(const BenchPairOptions& o) {
  if (o.rounds < 1) throw std::invalid_argument("bench --pair: --rounds must be >= 1");
  const fs::path scratch =
      fs::temp_directory_path() / ("fieldtrack-bench-pair-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::vector<nlohmann::json> a, b;
  nlohmann::ordered_json rounds = nlohmann::ordered_json::array();
  try {
    for (int r = 0; r < o.rounds; ++r) {
      // Alternating the order spreads a drift of the machine's speed over both sides.
      const bool a_first = r % 2 == 0;
      nlohmann::json ja, jb;
      if (a_first) {
        ja = runBench(o.binary_a, o.bench_args, scratch, 2 * r);
        jb = runBench(o.binary_b, o.bench_args, scratch, 2 * r + 1);
      } else {
        jb = runBench(o.binary_b, o.bench_args, scratch, 2 * r + 1);
        ja = runBench(o.binary_a, o.bench_args, scratch, 2 * r);
      }
      rounds.push_back({{"order", a_first ? "ab" : "ba"},
                        {"a_samples", ja["samples"]},
                        {"b_samples", jb["samples"]},
                        {"a", ja["timing_us"]},
                        {"b", jb["timing_us"]}});
      a.push_back(std::move(ja));
      b.push_back(std::move(jb));
    }
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  nlohmann::ordered_json j;
  j["a"] = side(o.binary_a, a.front());
  j["b"] = side(o.binary_b, b.front());
  j["rounds"] = o.rounds;
  j["ratio_a_over_b_median"] = pairRatios(a, b);
  j["per_round"] = rounds;
  return j;
}

std::string benchPairReport(const nlohmann::ordered_json& j) {
  std::string s = "A: " + j["a"]["fieldtrack_version"].get<std::string>() + " (" +
                  j["a"]["binary"].get<std::string>() + ")\nB: " +
                  j["b"]["fieldtrack_version"].get<std::string>() + " (" +
                  j["b"]["binary"].get<std::string>() + ")\n" + std::to_string(j["rounds"].get<int>()) +
                  " rounds alternating AB/BA; medians over the rounds [us]\n";
  s += "  phase                  A p50    B p50  A/B p50    A p99    B p99  A/B p99  A/B max\n";
  for (const auto& [phase, p] : j["ratio_a_over_b_median"].items()) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-20s %8.2f %8.2f %8.3f %8.2f %8.2f %8.3f %8.3f\n",
                  phase.c_str(), p["p50"]["a"].get<double>(), p["p50"]["b"].get<double>(),
                  p["p50"]["ratio"].get<double>(), p["p99"]["a"].get<double>(),
                  p["p99"]["b"].get<double>(), p["p99"]["ratio"].get<double>(),
                  p["max"]["ratio"].get<double>());
    s += buf;
  }
  return s;
}

}  // namespace ft
