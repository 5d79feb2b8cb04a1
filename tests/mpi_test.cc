// End-to-end tests under mpirun (built only with PUSHGRASP_WITH_MPI): evaluate, sweep and rank give
// one process's results bit for bit at 2 and 3 processes, and a process that fails ends the job with
// a non-zero exit and a message instead of a hang.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::PushgraspCommand;
using testing::Quote;
using testing::RunCommand;

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";
constexpr int kTimeoutSeconds = 120;  // far above any of these runs: reaching it means a hang
constexpr int kTimedOut = 124;        // timeout(1)'s exit code

// `timeout mpirun -np N` in front of a program, for the CI's root user and its two cores.
std::string Mpirun(int processes) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  return "timeout " + std::to_string(kTimeoutSeconds) + " " + Quote(PUSHGRASP_MPIEXEC) + " --oversubscribe -np " +
         std::to_string(processes) + " ";
}

CliRun Pushgrasp(const std::vector<std::string>& args, int processes = 0) {
  return RunCommand(PushgraspCommand(args, processes > 0 ? Mpirun(processes) : ""));
}

std::string ReadFile(const fs::path& path) {
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

// The JSON without the keys that differ between identical runs (timing, threads, processes) and the
// record, whose argv names the thread count and output paths.
nlohmann::json WithoutTiming(const std::string& text) {
  nlohmann::json json = nlohmann::json::parse(text);
  for (const char* key : {"threads", "processes", "seconds", "samples_per_second", "record"}) json.erase(key);
  return json;
}

class Mpi : public testing::TempDirTest {
 protected:
  // A launcher script: process 1 runs `one`, every other process `others` (shell command lines).
  std::string Wrapper(const std::string& one, const std::string& others) {
    const fs::path path = dir_ / "wrapper.sh";
    std::ofstream(path) << "#!/bin/sh\nif [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then\n  " << one << "\nfi\n"
                        << others << "\n";
    fs::permissions(path, fs::perms::owner_all);
    return path.string();
  }
};

TEST_F(Mpi, EvaluateMatchesOneProcessWithItsSamples) {
  // 1000 samples: 15 full blocks and a short one, dealt unevenly over 2 and 3 processes.
  const std::vector<std::string> args = {"evaluate", kDefault, "--samples", "1000", "--threads", "1", "--json"};
  auto with_csv = [&](const std::string& name) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--samples-out", (dir_ / name).string()});
    return a;
  };
  const CliRun one = Pushgrasp(with_csv("one.csv"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int processes : {2, 3}) {
    SCOPED_TRACE(processes);
    const std::string csv = std::to_string(processes) + ".csv";
    const CliRun many = Pushgrasp(with_csv(csv), processes);
    ASSERT_EQ(many.exit_code, 0) << many.err;
    EXPECT_EQ(nlohmann::json::parse(many.out)["processes"], processes);
    EXPECT_EQ(WithoutTiming(many.out), WithoutTiming(one.out));  // one JSON line: the root's only
    EXPECT_EQ(ReadFile(dir_ / csv), ReadFile(dir_ / "one.csv"));
  }
  // Without --samples-out (no records gathered), and with 2 threads in each process, the same numbers.
  std::vector<std::string> hybrid = args;
  hybrid[5] = "2";  // --threads
  const CliRun threaded = Pushgrasp(hybrid, 2);
  ASSERT_EQ(threaded.exit_code, 0) << threaded.err;
  EXPECT_EQ(nlohmann::json::parse(threaded.out)["threads"], 2);
  EXPECT_EQ(WithoutTiming(threaded.out), WithoutTiming(one.out));
}

TEST_F(Mpi, EvaluateOverSeveralPassesMatchesOneProcess) {
  // Past one pass of 512 blocks (32768 samples); a position std of 10 part sizes makes most samples
  // misses, which cost next to nothing.
  const std::vector<std::string> args = {"evaluate", kDefault, "--samples", "40000", "--threads", "1",
                                         "--set", "uncertainty.position_std=3000", "--json"};
  const CliRun one = Pushgrasp(args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliRun many = Pushgrasp(args, 3);
  ASSERT_EQ(many.exit_code, 0) << many.err;
  EXPECT_EQ(WithoutTiming(many.out), WithoutTiming(one.out));
}

TEST_F(Mpi, SweepMatchesOneProcess) {
  // 100 samples a cell: a block of 64 and one of 36 per cell.
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"sweep", kDefault, "--out", (dir_ / out).string(), "--positions", "2,10,40",
                                    "--orientations-deg", "5,30", "--samples", "100", "--threads", "1", "--json"};
  };
  const CliRun one = Pushgrasp(args("one"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int processes : {2, 3}) {
    SCOPED_TRACE(processes);
    const std::string out = std::to_string(processes);
    const CliRun many = Pushgrasp(args(out), processes);
    ASSERT_EQ(many.exit_code, 0) << many.err;
    EXPECT_EQ(WithoutTiming(many.out), WithoutTiming(one.out));
    EXPECT_EQ(WithoutTiming(ReadFile(dir_ / out / "sweep.json")), WithoutTiming(ReadFile(dir_ / "one" / "sweep.json")));
    EXPECT_EQ(ReadFile(dir_ / out / "sweep.csv"), ReadFile(dir_ / "one" / "sweep.csv"));
  }
}

TEST_F(Mpi, RankMatchesOneProcessWithItsTrace) {
  const auto args = [&](const std::string& trace, const std::string& policy) {
    return std::vector<std::string>{"rank", kDefault, "--policy", policy, "--budget", "300", "--batch", "12",
                                    "--prune-interval", "60", "--threads", "1", "--trace", (dir_ / trace).string(),
                                    "--json", "--set", "plan.robustness_samples=100"};
  };
  for (const std::string policy : {"thompson", "pruning", "neighbour_thompson"}) {
    SCOPED_TRACE(policy);
    const CliRun one = Pushgrasp(args(policy + "1.csv", policy));
    ASSERT_EQ(one.exit_code, 0) << one.err;
    for (int processes : {2, 3}) {
      SCOPED_TRACE(processes);
      const std::string trace = policy + std::to_string(processes) + ".csv";
      const CliRun many = Pushgrasp(args(trace, policy), processes);
      ASSERT_EQ(many.exit_code, 0) << many.err;
      EXPECT_EQ(WithoutTiming(many.out), WithoutTiming(one.out));
      EXPECT_EQ(ReadFile(dir_ / trace), ReadFile(dir_ / (policy + "1.csv")));
    }
  }
}

// The event engine's fallbacks are counted on every process's share of the pulls and summed (on a
// part and a step budget that fall back on most samples: tests/fixtures/fallbacks/).
TEST_F(Mpi, RankCountsEveryProcesssFallbacks) {
  const std::string fixtures = std::string(PUSHGRASP_SOURCE_DIR) + "/tests/fixtures/fallbacks/";
  const std::vector<std::string> args = {"rank", fixtures + "c_part.yaml", "--candidates", fixtures + "own_grasp.csv",
                                         "--budget", "200", "--threads", "1", "--json", "--set",
                                         "simulation.engine=events", "--set", "plan.robustness_samples=100"};
  const CliRun one = Pushgrasp(args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_GT(nlohmann::json::parse(one.out)["fallbacks"].get<long long>(), 0);
  const CliRun two = Pushgrasp(args, 2);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(WithoutTiming(two.out), WithoutTiming(one.out));
}

TEST_F(Mpi, RankTimeLimitStopsEveryProcessTogether) {
  // Each process's own clock would stop it at its own batch and leave the others waiting.
  const CliRun run = Pushgrasp(
      {"rank", kDefault, "--budget", "100000000", "--time-limit", "1", "--threads", "1", "--json", "--set",
       "plan.robustness_samples=100"}, 3);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["stop_reason"], "time_limit");
}

TEST_F(Mpi, PlanMatchesOneProcessWithItsFiles) {
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"plan",  kDefault, "--budget", "600", "--threads", "1", "--set",
                                    "refine.max_evaluations=12", "--set", "refine.samples=100", "--set",
                                    "plan.top=2", "--out", (dir_ / out).string(), "--json"};
  };
  const CliRun one = Pushgrasp(args("one"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto without_seconds = [](nlohmann::json j) {
    j.erase("seconds");
    j.erase("threads");
    j.erase("processes");
    j.erase("command_line");  // names the --out directory, which differs
    j.erase("record");        // so does its argv
    return j;
  };
  for (int processes : {2, 3}) {
    SCOPED_TRACE(processes);
    const std::string out = "np" + std::to_string(processes);
    const CliRun many = Pushgrasp(args(out), processes);
    ASSERT_EQ(many.exit_code, 0) << many.err;
    EXPECT_EQ(without_seconds(nlohmann::json::parse(many.out)), without_seconds(nlohmann::json::parse(one.out)));
    EXPECT_EQ(without_seconds(nlohmann::json::parse(ReadFile(dir_ / out / "plan.json"))),
              without_seconds(nlohmann::json::parse(ReadFile(dir_ / "one" / "plan.json"))));
    EXPECT_TRUE(fs::exists(dir_ / out / "report.html"));
  }
}

TEST_F(Mpi, TradeoffMatchesOneProcessWithItsFiles) {
  // A 2 × 2 grid with the inverse query: every level's ranking, validation and report are collectives.
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"tradeoff", kDefault, "--out", (dir_ / out).string(), "--positions", "5,30",
                                    "--orientations-deg", "5,30", "--budget", "150", "--validation-samples",
                                    "200", "--target", "0.9", "--threads", "1", "--set",
                                    "candidates.angle_step_deg=45"};
  };
  const CliRun one = Pushgrasp(args("one"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto without_seconds = [](nlohmann::json j) {
    j.erase("seconds");
    j.erase("record");  // its argv names the --out directory, which differs
    for (nlohmann::json& t : j["targets"]) t.erase("seconds");
    return j;
  };
  const CliRun many = Pushgrasp(args("np2"), 2);
  ASSERT_EQ(many.exit_code, 0) << many.err;
  EXPECT_EQ(ReadFile(dir_ / "np2" / "tradeoff.csv"), ReadFile(dir_ / "one" / "tradeoff.csv"));
  EXPECT_EQ(without_seconds(nlohmann::json::parse(ReadFile(dir_ / "np2" / "tradeoff.json"))),
            without_seconds(nlohmann::json::parse(ReadFile(dir_ / "one" / "tradeoff.json"))));
  for (const char* file : {"tradeoff.html", "tradeoff_frontier.png", "tradeoff_heatmap.svg", "tradeoff_winners.png"})
    EXPECT_TRUE(fs::exists(dir_ / "np2" / file)) << file;
  // Only the committed files: no temporary is left behind by either process.
  for (const auto& entry : fs::directory_iterator(dir_ / "np2"))
    EXPECT_NE(entry.path().filename().string().front(), '.') << entry.path();
}

TEST_F(Mpi, PlanTimeLimitStopsEveryProcessTogether) {
  // The ranking and the refinement both stop on the root's clock.
  const CliRun run = Pushgrasp({"plan", kDefault, "--budget", "100000000", "--time-limit", "2", "--threads", "1",
                                "--set", "refine.samples=2000", "--set", "plan.top=1", "--json"},
                               3);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["ranking"]["stop_reason"], "time_limit");
  EXPECT_EQ(j["refinement"]["stop"], "maxtime_reached");  // 60 evaluations of 2000 samples take longer
  EXPECT_EQ(j["processes"], 3);
}

TEST_F(Mpi, BadConfigOnOneProcessEndsTheJob) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "units: mm\npart: [\n";
  const std::string good = PushgraspCommand({"evaluate", kDefault, "--samples", "200", "--threads", "1"});
  const std::string failing = PushgraspCommand({"evaluate", bad.string()});
  // Process 1 fails at once (the others are still computing), or only after the others have reached
  // the first collective and wait there.
  for (const std::string& delay : {std::string(), std::string("sleep 2; ")}) {
    SCOPED_TRACE(delay);
    const CliRun run = RunCommand(Mpirun(3) + Quote(Wrapper(delay + "exec " + failing, "exec " + good)));
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("pushgrasp: error: " + bad.string()), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("(process 1 of 3)"), std::string::npos) << run.err;
  }
}

// `serve` is one process (pushgrasp-serve would start a server in every one): under mpirun it is an
// input error on every process, and no server starts.
TEST_F(Mpi, ServeIsAnInputErrorUnderSeveralProcesses) {
  const CliRun run = Pushgrasp({"serve", "--port", "0"}, 2);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("pushgrasp: error: serve runs as one process, not under mpirun or srun"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.out.find("http://"), std::string::npos) << run.out;
}

// pushgrasp starts without MPI's libraries; started by a launcher it runs pushgrasp-mpi, the same
// program with MPI, from its own folder (every test here runs through it), and without it fails
// naming it. (The launcher is told by its variables: a plain run sets none.)
TEST_F(Mpi, PushgraspRunsPushgraspMpiTheOnlyProgramWithMpi) {
  EXPECT_EQ(RunCommand("ldd " + Quote(PUSHGRASP_BINARY)).out.find("libmpi"), std::string::npos);
  const std::string with_mpi = (fs::path(PUSHGRASP_BINARY).parent_path() / "pushgrasp-mpi").string();
  EXPECT_NE(RunCommand("ldd " + Quote(with_mpi)).out.find("libmpi"), std::string::npos);

  const fs::path alone = dir_ / "pushgrasp";
  fs::copy_file(PUSHGRASP_BINARY, alone);
  fs::permissions(alone, fs::perms::owner_all);
  EXPECT_EQ(RunCommand(Quote(alone.string()) + " --version").exit_code, 0);
  const CliRun launched = RunCommand("OMPI_COMM_WORLD_SIZE=2 " + Quote(alone.string()) + " --version");
  EXPECT_EQ(launched.exit_code, 1);
  EXPECT_NE(launched.err.find("pushgrasp: error: " + (dir_ / "pushgrasp-mpi").string()), std::string::npos)
      << launched.err;
  EXPECT_EQ(launched.out, "");
}

TEST_F(Mpi, DifferentJobOnOneProcessEndsTheJob) {
  // A valid config that differs (another file on one node, say) must not mix into the result: another
  // sample count, or another friction in the scene.
  const std::string job = PushgraspCommand({"evaluate", kDefault, "--threads", "1"});
  for (const std::string other : {" --samples 500", " --samples 400 --set gripper.friction=0.4"}) {
    SCOPED_TRACE(other);
    const CliRun run = RunCommand(Mpirun(2) + Quote(Wrapper("exec " + job + other, "exec " + job + " --samples 400")));
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("process 1 of 2 was given a different job"), std::string::npos) << run.err;
  }
}

TEST_F(Mpi, KilledProcessEndsTheJob) {
  // Process 1 is killed seconds into a run that would take minutes.
  const std::string job = PushgraspCommand({"evaluate", kDefault, "--samples", "1000000", "--threads", "1"});
  const CliRun run = RunCommand(Mpirun(2) + Quote(Wrapper("(sleep 3; kill -KILL $$) & exec " + job, "exec " + job)));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.exit_code, kTimedOut) << "the job hung";
  EXPECT_NE(run.err.find("signal 9"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pushgrasp
