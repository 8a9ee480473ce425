// The command line's limits and guards (docs/outputs.md, "Limits"): input that once crashed the
// program, hung it or made it write nonsense now gets an error naming the file and line or the
// option, a non-zero exit, and nothing half-written; every valid input has a bounded cost.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "batch_test_support.h"

namespace {

namespace fs = std::filesystem;
using ft::testing::readFile;

struct Result {
  int exit_code;
  std::string output;
  double cpu_s;  ///< CPU time of the command (a loaded machine makes wall time meaningless)
};

double childrenCpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Result fieldtrack(const std::string& args) {
  const double start = childrenCpu_s();
  const ft::testing::CommandResult r = ft::testing::fieldtrack(args);
  return {r.exit_code, r.output, childrenCpu_s() - start};
}

fs::path tempDir(const std::string& name) { return ft::testing::freshDir("ft_limits_" + name); }

void writeFile(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& ls) {
  std::string out;
  for (const std::string& l : ls) out += l + "\n";
  return out;
}

/// Replaces field `column` (0-based) of line `line` (0-based, the header is 0) of a CSV text.
std::string withField(const std::string& csv, std::size_t line, std::size_t column,
                      const std::string& value) {
  std::vector<std::string> ls = lines(csv);
  std::vector<std::string> fields;
  std::istringstream in(ls.at(line));
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  fields.at(column) = value;
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + fields[i];
  ls[line] = row;
  return joined(ls);
}

std::size_t columnOf(const std::string& csv, const std::string& name) {
  std::istringstream in(lines(csv).at(0));
  std::size_t c = 0;
  for (std::string f; std::getline(in, f, ','); ++c) {
    if (f == name) return c;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// A short kinematic run, the record the renderer tests start from.
fs::path recordedRun(const std::string& name) {
  const fs::path run = tempDir(name) / "run";
  const Result r = fieldtrack("run --preset kinematic --set duration_s=10 --out " + run.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return run;
}

bool holdsVideoFile(const fs::path& dir) {
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("video", 0) == 0) return true;
  }
  return false;
}

// printf 'x,y\n0,0\n1e308,0\n-1e308,0\n' once gave SIGSEGV (Bullet) or "vector::reserve".
TEST(CliLimits, AReferencePointAt1e308IsRejectedWithItsLine) {
  const fs::path dir = tempDir("far");
  writeFile(dir / "r.csv", "x,y\n0,0\n1e308,0\n-1e308,0\n");
  for (const char* preset : {"paper", "kinematic"}) {
    const Result r =
        fieldtrack(std::string("run --preset ") + preset +
                   " --set reference.kind=file --set reference.file=" + (dir / "r.csv").string() +
                   " --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 2) << preset << ": " << r.output;
    EXPECT_NE(r.output.find((dir / "r.csv").string() + ":3: expected x within +-100000 m"),
              std::string::npos)
        << preset << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << preset;
  }
}

TEST(CliLimits, AReferenceLongerThanARunIsRefusedUnlessDurationIsSet) {
  const fs::path dir = tempDir("long");
  writeFile(dir / "r.csv", "x,y\n0,0\n50000,0\n100000,0\n");  // 100 km: 66,667 s at 1.5 m/s
  const std::string ref =
      " --set reference.kind=file --set reference.file=" + (dir / "r.csv").string();
  const Result r = fieldtrack("run --preset kinematic" + ref + " --out " + (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("duration_s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the reference lasts 66667 s (100000 m), beyond a run's cap of 3600 s"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "a"));
  const Result part = fieldtrack("run --preset kinematic" + ref + " --set duration_s=5 --out " +
                                 (dir / "b").string());
  EXPECT_EQ(part.exit_code, 0) << part.output;
  // On the Bullet tractor the field around it is beyond the terrain's cap, whatever the duration.
  const Result bullet =
      fieldtrack("run" + ref + " --set duration_s=5 --out " + (dir / "c").string());
  EXPECT_EQ(bullet.exit_code, 2) << bullet.output;
  EXPECT_NE(bullet.output.find("beyond the terrain's cap of 25 ha"), std::string::npos)
      << bullet.output;
}

// 50 strips of 1 km at 100 m spacing was a bare std::bad_alloc (747 MB per km^2 of terrain).
TEST(CliLimits, AFieldBeyondTheTerrainCapIsRefusedNamingItsSize) {
  const fs::path dir = tempDir("field");
  const Result r = fieldtrack(
      "run --set reference.strips=50 --set reference.strip_length_m=1000 --set "
      "reference.strip_spacing_m=100 --out " +
      (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the field around the reference is"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("beyond the terrain's cap of 25 ha"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// One nan, inf or 1e308 in a position column once crashed the renderer (SIGSEGV) and left
// video.tmp.mp4 behind.
TEST(CliLimits, VideoRejectsANonFinitePositionWithItsLineAndWritesNothing) {
  const fs::path run = recordedRun("video");
  const std::string csv = readFile(run / "samples.csv");
  const std::size_t c = columnOf(csv, "true_x_m");
  for (const char* bad : {"nan", "inf", "1e308"}) {
    writeFile(run / "samples.csv", withField(csv, 7, c, bad));
    const Result r = fieldtrack("video " + run.string() + " --width 64 --height 48");
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.output.find((run / "samples.csv").string() + ":8:" + std::to_string(c + 1) +
                            ": expected a finite number within +-1e+06 in column 'true_x_m', "
                            "found '" +
                            bad + "'"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(holdsVideoFile(run)) << bad;
  }
}

TEST(CliLimits, AnUnknownX264PresetIsRefusedNamingTheOptionAndWritesNothing) {
  const fs::path recorded = recordedRun("preset_video");
  const Result video = fieldtrack("video " + recorded.string() + " --x264-preset turbo");
  EXPECT_NE(video.exit_code, 0) << video.output;
  EXPECT_NE(video.output.find("--x264-preset"), std::string::npos) << video.output;
  EXPECT_NE(video.output.find("turbo"), std::string::npos) << video.output;
  EXPECT_FALSE(holdsVideoFile(recorded));
}

TEST(CliLimits, FiguresRejectATimeReversedOrTruncatedRecord) {
  const fs::path run = recordedRun("figures");
  const std::string csv = readFile(run / "samples.csv");
  // Rows 5 and 6 swapped: time runs back at line 7.
  std::vector<std::string> ls = lines(csv);
  std::swap(ls[5], ls[6]);
  writeFile(run / "samples.csv", joined(ls));
  Result r = fieldtrack("figures " + run.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find((run / "samples.csv").string() + ":7:1: expected 't_s' to increase"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(run / "figures"));
  // Cut after line 20 of 51: summary.json counts 51 samples.
  ls = lines(csv);
  ls.resize(21);
  writeFile(run / "samples.csv", joined(ls));
  r = fieldtrack("figures " + run.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("samples.csv: expected 51 samples as " + (run / "summary.json").string() +
                          " records, found 20"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(run / "figures"));
}

TEST(CliLimits, AnOutThatIsNoDirectoryIsRefusedBeforeTheSimulation) {
  const fs::path dir = tempDir("out");
  writeFile(dir / "file", "x");
  // An hour on the kinematic plant takes many CPU seconds: the refusal comes first.
  const Result r =
      fieldtrack("run --preset kinematic --set duration_s=3600 --out " + (dir / "file").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: " + (dir / "file").string() + " exists and is not a directory"),
            std::string::npos)
      << r.output;
  EXPECT_LT(r.cpu_s, 2.0);
  const Result under =
      fieldtrack("run --preset kinematic --out " + (dir / "file" / "run").string());
  EXPECT_EQ(under.exit_code, 2) << under.output;
  EXPECT_NE(under.output.find("is not a directory"), std::string::npos) << under.output;
  const Result batch = fieldtrack("batch --runs 1 --out " + (dir / "file").string());
  EXPECT_EQ(batch.exit_code, 2) << batch.output;
  EXPECT_EQ(readFile(dir / "file"), "x");
}

TEST(CliLimits, ARerunIntoARunDirectoryClearsWhatItReplaces) {
  const fs::path run = tempDir("rerun") / "run";
  ASSERT_EQ(fieldtrack("run --preset kinematic --set duration_s=10 --figures --out " + run.string())
                .exit_code,
            0);
  ASSERT_TRUE(fs::exists(run / "figures"));
  writeFile(run / "video.mp4", "stale");
  const Result r = fieldtrack("run --preset kinematic --set duration_s=12 --out " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(run / "figures")) << "stale figures of the previous run";
  EXPECT_FALSE(fs::exists(run / "video.mp4")) << "a stale video of the previous run";
  EXPECT_TRUE(fs::exists(run / "summary.json"));
}

TEST(CliLimits, IntegerOptionsBeyondTheirRangeAreRejectedNotClamped) {
  const fs::path dir = tempDir("seed");
  const Result seed = fieldtrack("run --seed 99999999999999999999 --out " + (dir / "a").string());
  EXPECT_EQ(seed.exit_code, 2) << seed.output;
  EXPECT_NE(seed.output.find("seed"), std::string::npos) << seed.output;
  EXPECT_NE(seed.output.find("99999999999999999999"), std::string::npos) << seed.output;
  EXPECT_FALSE(fs::exists(dir / "a"));
  for (const char* args :
       {"batch --runs 99999999999999999999 --out D",
        "batch --runs 1 --jobs 99999999999999999999 --out D",
        "bench --samples 99999999999999999999", "tune --seeds 99999999999999999999",
        "video D --width 99999999999999999999"}) {
    std::string a = args;
    const std::size_t d = a.find(" D");
    if (d != std::string::npos) a.replace(d, 2, " " + (dir / "b").string());
    const Result r = fieldtrack(a);
    EXPECT_NE(r.exit_code, 0) << a << ": " << r.output;
    EXPECT_NE(r.output.find("99999999999999999999"), std::string::npos) << a << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "b"));
}

// A batch of 10,000,000 seeds x 215 alternatives overflowed an int and hung in the summary.
TEST(CliLimits, ABatchBeyondTheRunCapIsRefusedAtOnce) {
  const fs::path dir = tempDir("batch");
  std::string values = "0";
  for (int v = 1; v <= 214; ++v) values += "," + std::to_string(v);
  const Result r = fieldtrack("batch --runs 100000 --vary nmpc.weight_x=" + values + " --out " +
                              (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--runs 100000 x 215 (--vary nmpc.weight_x) is more than 100000 runs"),
            std::string::npos)
      << r.output;
  EXPECT_LT(r.cpu_s, 5.0);
  EXPECT_FALSE(fs::exists(dir / "b"));
  const Result many = fieldtrack("batch --runs 10000000 --out " + (dir / "c").string());
  EXPECT_NE(many.exit_code, 0);
  EXPECT_NE(many.output.find("--runs"), std::string::npos) << many.output;
}

// A full disk (a 64 KiB tmpfs; mounting one needs CAP_SYS_ADMIN, skipped without it) says so,
// names the file, and leaves the previous run directory as it was.
TEST(CliLimits, AFullDiskSaysNoSpaceLeftAndKeepsThePreviousRun) {
  const fs::path mount = tempDir("full");
  if (std::system(
          ("mount -t tmpfs -o size=64k tmpfs " + mount.string() + " 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here";
  }
  const fs::path run = mount / "run";
  const Result small =
      fieldtrack("run --preset kinematic --set duration_s=2 --out " + run.string());
  const std::string summary = readFile(run / "summary.json"),
                    samples = readFile(run / "samples.csv");
  const Result big = fieldtrack("run --preset kinematic --set duration_s=60 --out " + run.string());
  const bool same =
      readFile(run / "summary.json") == summary && readFile(run / "samples.csv") == samples;
  std::size_t entries = 0;
  for (auto it = fs::directory_iterator(run); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(std::system(("umount " + mount.string()).c_str()), 0);
  ASSERT_EQ(small.exit_code, 0) << small.output;
  EXPECT_EQ(big.exit_code, 1) << big.output;
  EXPECT_NE(big.output.find("cannot write " + run.string() + "/"), std::string::npos) << big.output;
  EXPECT_NE(big.output.find("No space left on device"), std::string::npos) << big.output;
  EXPECT_TRUE(same) << "the previous run's files changed";
  EXPECT_EQ(entries, 4u) << "a temporary file was left behind";
}

}  // namespace
