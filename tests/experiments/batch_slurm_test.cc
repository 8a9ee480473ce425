// A batch through Slurm for real (docs/design.md, section 10): a single-node Slurm started here as
// root without systemd, a batch submitted by experiments/slurm/submit_batch.sh as a job array with
// the merge depending on it (afterany), waited for by polling squeue, and its result compared with
// the same batch run locally on the same seeds. Skipped, with the reason, without root or without
// slurm-wlm and munge (scripts/setup.sh installs them).
//
// The cluster is private: its own munge key, socket, pid and log (the socket's folder 0755, as
// munged demands); its own slurm.conf through SLURM_CONF with SlurmUser root, the loopback host,
// ports of its own, proctrack/linuxproc, task/none, no cgroup plugin (22.05's cgroup v2 plugin
// needs systemd), no accounting, select/cons_tres with CR_Core so that array tasks share the
// node. The daemons run in the foreground as this test's children, so they are stopped by their
// pids: `scontrol shutdown`, then munged.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "batch_test_support.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using testing::readFile;
using testing::shell;

constexpr auto kDaemonStartTimeout = std::chrono::seconds(20);
constexpr auto kJobsTimeout = std::chrono::seconds(60);
constexpr auto kStopTimeout = std::chrono::seconds(10);
constexpr auto kPoll = std::chrono::milliseconds(200);

/// The first of `names` not found on PATH or in /usr/sbin, or "".
std::string firstMissing(const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (shell("PATH=$PATH:/usr/sbin:/sbin command -v " + n).exit_code != 0) return n;
  }
  return "";
}

/// A TCP port on the loopback that nothing listens on now.
int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = -1;
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  close(s);
  return port;
}

/// Starts `argv` (found on PATH, /usr/sbin included) in the background, its output in `log`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> words = args;
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("PATH", (std::string(getenv("PATH") ? getenv("PATH") : "") + ":/usr/sbin:/sbin").c_str(),
           1);
    if (std::freopen(log.c_str(), "w", stdout) == nullptr || dup2(fileno(stdout), 2) < 0) {
      _exit(126);
    }
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// A daemon started by this test, in the foreground, as its child.
struct Daemon {
  pid_t pid = -1;

  /// True while it runs; reaps it once it has ended.
  bool running() {
    if (pid > 0 && waitpid(pid, nullptr, WNOHANG) != 0) pid = -1;
    return pid > 0;
  }
  /// Waits up to `timeout` for it to end, then kills it.
  void awaitEnd(std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (running() && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (running()) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      pid = -1;
    }
  }
};

std::string tail(const fs::path& p) {
  const std::string s = readFile(p);
  return s.size() > 2000 ? s.substr(s.size() - 2000) : s;
}

class SingleNodeSlurm {
 public:
  explicit SingleNodeSlurm(fs::path dir) : dir_(std::move(dir)) {}
  ~SingleNodeSlurm() { stop(); }

  /// Starts munged, slurmctld and slurmd; "" on success, else what went wrong with log tails.
  std::string start() {
    // slurmstepd daemonizes; as a subreaper this test inherits and reaps what it leaves.
    prctl(PR_SET_CHILD_SUBREAPER, 1);
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    for (const char* d : {"munge", "state", "spool", "log"}) fs::create_directories(dir_ / d);
    fs::permissions(dir_ / "munge", fs::perms::owner_all | fs::perms::group_read |
                                        fs::perms::group_exec | fs::perms::others_read |
                                        fs::perms::others_exec);
    const fs::path key = dir_ / "munge" / "munge.key";
    const auto k = shell("PATH=$PATH:/usr/sbin mungekey --create --keyfile=" + key.string());
    if (k.exit_code != 0) return "mungekey failed: " + k.output;
    socket_ = dir_ / "munge" / "munge.socket";
    munged_.pid = spawn(
        {"munged", "--foreground", "--key-file=" + key.string(), "--socket=" + socket_.string(),
         "--pid-file=" + (dir_ / "munge" / "munged.pid").string(),
         "--log-file=" + (dir_ / "log" / "munged.log").string(),
         "--seed-file=" + (dir_ / "munge" / "munged.seed").string()},
        dir_ / "log" / "munged.out");
    if (!waitFor([&] { return fs::exists(socket_) || !munged_.running(); }) || !munged_.running()) {
      return "munged did not start:\n" + tail(dir_ / "log" / "munged.out");
    }

    const std::string conf = slurmConf();
    if (conf.empty()) return "slurmd -C gave no node description";
    std::ofstream(dir_ / "slurm.conf") << conf;
    setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    slurmctld_.pid = spawn({"slurmctld", "-c", "-D"}, dir_ / "log" / "slurmctld.out");
    slurmd_.pid = spawn({"slurmd", "-D", "-N", "localhost"}, dir_ / "log" / "slurmd.out");
    const bool idle = waitFor([&] {
      return !slurmctld_.running() || !slurmd_.running() ||
             shell("sinfo -h -o %T").output.find("idle") != std::string::npos;
    });
    if (!idle || !slurmctld_.running() || !slurmd_.running()) {
      return "Slurm did not come up:\n--- slurmctld\n" + tail(dir_ / "log" / "slurmctld.out") +
             "\n--- slurmd\n" + tail(dir_ / "log" / "slurmd.out") + "\n--- sinfo\n" +
             shell("sinfo").output;
    }
    return "";
  }

  /// Cancels what is left, `scontrol shutdown`, then munged; each waited for by its pid (and
  /// killed where it hangs).
  void stop() {
    if (slurmctld_.running() || slurmd_.running()) {
      shell("scancel --user=root");
      shell("scontrol shutdown");
    }
    slurmctld_.awaitEnd(kStopTimeout);
    slurmd_.awaitEnd(kStopTimeout);
    unsetenv("SLURM_CONF");
    if (munged_.running()) kill(munged_.pid, SIGTERM);
    munged_.awaitEnd(kStopTimeout);
    while (waitpid(-1, nullptr, WNOHANG) > 0) {
    }
  }

 private:
  template <class Done>
  static bool waitFor(Done done) {
    const auto deadline = Clock::now() + kDaemonStartTimeout;
    while (Clock::now() < deadline) {
      if (done()) return true;
      std::this_thread::sleep_for(kPoll);
    }
    return false;
  }

  /// The node as slurmd sees this machine, renamed to localhost on the loopback.
  std::string slurmConf() const {
    const std::string node = shell("PATH=$PATH:/usr/sbin slurmd -C").output;
    std::smatch m;
    if (!std::regex_search(node, m, std::regex("NodeName=\\S+ (CPUs=[^\\n]*?) RealMemory"))) {
      return "";
    }
    const fs::path& d = dir_;
    std::string c;
    c += "ClusterName=fieldtrack-test\n";
    c += "SlurmctldHost=localhost(127.0.0.1)\n";
    c += "SlurmctldPort=" + std::to_string(freePort()) + "\n";
    c += "SlurmdPort=" + std::to_string(freePort()) + "\n";
    c += "SlurmUser=root\nSlurmdUser=root\n";
    c += "AuthType=auth/munge\nCredType=cred/munge\n";
    c += "AuthInfo=socket=" + socket_.string() + "\n";
    c += "StateSaveLocation=" + (d / "state").string() + "\n";
    c += "SlurmdSpoolDir=" + (d / "spool").string() + "\n";
    c += "SlurmctldPidFile=" + (d / "slurmctld.pid").string() + "\n";
    c += "SlurmdPidFile=" + (d / "slurmd.pid").string() + "\n";
    c += "SlurmctldLogFile=" + (d / "log" / "slurmctld.log").string() + "\n";
    c += "SlurmdLogFile=" + (d / "log" / "slurmd.log").string() + "\n";
    c += "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n";
    c += "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n";
    c += "JobCompType=jobcomp/none\n";
    c += "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n";
    c += "SchedulerType=sched/builtin\nMpiDefault=none\nSwitchType=switch/none\n";
    c += "ReturnToService=2\nMailProg=/bin/true\n";
    c += "NodeName=localhost NodeAddr=127.0.0.1 " + m[1].str() + " State=UNKNOWN\n";
    c += "PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
    return c;
  }

  fs::path dir_, socket_;
  Daemon munged_, slurmctld_, slurmd_;
};

TEST(BatchSlurm, JobArrayAndMergeEqualTheLocalBatch) {
  if (geteuid() != 0) GTEST_SKIP() << "starts a private Slurm and munge as root; not root";
  const std::string missing = firstMissing(
      {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol"});
  if (!missing.empty()) {
    GTEST_SKIP() << "'" << missing << "' not installed (slurm-wlm and munge; scripts/setup.sh)";
  }

  const fs::path root = testing::freshDir("ft_batch_slurm");
  SingleNodeSlurm slurm(root / "slurm");
  fs::create_directories(root / "slurm");
  const std::string failure = slurm.start();
  ASSERT_EQ(failure, "") << failure;

  // A plug-in's controller among the alternatives: every task and the merge load it.
  const std::string batch_args = std::string("--plugin ") + HOLD_PLUGIN +
                                 " --runs 3 --vary controller=nmpc,pure_pursuit,test_hold --seed 12"
                                 " --set duration_s=20";
  const auto submitted =
      shell(std::string(FIELDTRACK_SOURCE_DIR) + "/experiments/slurm/submit_batch.sh --parsable " +
            "--shards 2 --fieldtrack " + FIELDTRACK_EXE + " -- " + batch_args + " --out " +
            (root / "cluster").string());
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  std::smatch ids;
  ASSERT_TRUE(std::regex_search(submitted.output, ids, std::regex("(\\d+) (\\d+)")))
      << submitted.output;

  // The same batch locally while the cluster works.
  const auto local =
      testing::fieldtrack("batch " + batch_args + " --jobs 1 --out " + (root / "local").string());
  ASSERT_EQ(local.exit_code, 0) << local.output;

  const auto deadline = Clock::now() + kJobsTimeout;
  while (Clock::now() < deadline && !shell("squeue -h -o %i").output.empty()) {
    std::this_thread::sleep_for(kPoll);
  }
  ASSERT_TRUE(shell("squeue -h -o %i").output.empty()) << "jobs still queued:\n"
                                                       << shell("squeue").output;
  const std::string merge_state = shell("scontrol show job " + ids[2].str()).output;
  EXPECT_NE(merge_state.find("JobState=COMPLETED"), std::string::npos) << merge_state;
  for (int i = 1; i <= 2; ++i) {
    EXPECT_TRUE(fs::exists(root / "cluster" / "shards" / (std::to_string(i) + "-of-2.json")))
        << readFile(root / "cluster" / "slurm" / ("shard-" + std::to_string(i) + ".out"));
  }
  const fs::path cluster = root / "cluster";
  ASSERT_TRUE(fs::exists(cluster / "batch_summary.json"))
      << readFile(cluster / "slurm" / "merge.out");
  EXPECT_NE(readFile(cluster / "batch.csv").find("test_hold"), std::string::npos);
  EXPECT_EQ(testing::csvWithoutRealtimeFactor(readFile(cluster / "batch.csv")),
            testing::csvWithoutRealtimeFactor(readFile(root / "local" / "batch.csv")));
  EXPECT_EQ(testing::summaryWithoutTimings(readFile(cluster / "batch_summary.json")),
            testing::summaryWithoutTimings(readFile(root / "local" / "batch_summary.json")));
  EXPECT_EQ(readFile(cluster / "batch_error_samples.csv"),
            readFile(root / "local" / "batch_error_samples.csv"));
}

}  // namespace
}  // namespace ft
