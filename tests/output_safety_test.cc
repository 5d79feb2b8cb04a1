// Outputs never replace what is not ours (issue 32): devices and FIFOs are written into, links written
// through, read-only files and inputs refused, unwritable places refused before the work; messages name
// the user's path; signals and a full stdout end with the promised codes; mistyped flags get a
// suggestion. End-to-end through the built binary. The tests run as root in CI, which bypasses
// permissions: unwritable places are /proc and /sys (no new files there even for root) and paths under
// a regular file; a full disk is a file-size limit (ulimit -f); /dev/null and /dev/full are copies of
// their nodes in the test's directory, so that a regression cannot replace the machine's.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp::testing {
namespace {

namespace fs = std::filesystem;

class OutputSafety : public TempDirTest {
 protected:
  static std::string Config() { return std::string(PUSHGRASP_SOURCE_DIR) + "/configs/square.yaml"; }
  static std::string Drawing(const std::string& name) {
    return std::string(PUSHGRASP_SOURCE_DIR) + "/tests/fixtures/cad/" + name;
  }
  static std::string Read(const std::string& path) {
    std::stringstream text;
    text << std::ifstream(path, std::ios::binary).rdbuf();
    return text.str();
  }
  static std::size_t Lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }
  // `args` run with TMPDIR in the test's directory, so that the temporaries behind a device or FIFO
  // output can be counted.
  CliRun Run(const std::vector<std::string>& args, const std::string& redirect = "") const {
    return RunCommand("TMPDIR=" + Quote(dir_.string()) + " " + PushgraspCommand(args) + redirect);
  }
  // The hidden temporaries an output set left behind, in the test's directory and below.
  int Temporaries() const {
    int count = 0;
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      if (entry.path().filename().string().find(".pushgrasp-") != std::string::npos) ++count;
    return count;
  }
  // A character device node `name` in the test's directory with the numbers of /dev/`name` (null:
  // 1,3; full: 1,7), so that a regression replaces that copy, not the machine's; where nodes cannot
  // be made (not root), /dev/`name` itself, which such a user cannot replace anyway.
  std::string Device(const std::string& name, unsigned minor) const {
    const std::string node = Path(name);
    return mknod(node.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0 ? node : "/dev/" + name;
  }
  static bool IsCharacterDevice(const std::string& path) {
    struct stat info {};
    return stat(path.c_str(), &info) == 0 && S_ISCHR(info.st_mode);
  }
};

TEST_F(OutputSafety, DevicesAreWrittenIntoNotReplaced) {
  const std::string null = Device("null", 3), full = Device("full", 7);
  ASSERT_TRUE(IsCharacterDevice(null) && IsCharacterDevice(full));
  CliRun run = Run({"evaluate", Config(), "--samples", "50", "--samples-out", null});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(IsCharacterDevice(null));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"evaluate", Config(), "--samples", "50", "--samples-out", full},
        std::vector<std::string>{"candidates", Config(), "--out", full}}) {
    run = Run(args);
    EXPECT_EQ(run.exit_code, 1) << args[0] << ": " << run.err;
    EXPECT_NE(run.err.find("pushgrasp: error: cannot write " + full + ": No space left on device"), std::string::npos)
        << run.err;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
    EXPECT_TRUE(IsCharacterDevice(full));
  }
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputSafety, AFifosReaderGetsTheWholeOutput) {
  const std::string file = Path("candidates.csv"), fifo = Path("fifo.csv"), got = Path("got.csv");
  ASSERT_EQ(Run({"candidates", Config(), "--out", file}).exit_code, 0);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const CliRun run = RunCommand("(timeout 60 cat " + Quote(fifo) + " > " + Quote(got) + " & reader=$!; TMPDIR=" +
                                Quote(dir_.string()) + " " + PushgraspCommand({"candidates", Config(), "--out", fifo}) +
                                "; code=$?; wait $reader; exit $code)");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_GT(Lines(Read(file)), 10u);
  EXPECT_EQ(Read(got), Read(file));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputSafety, ALinkIsWrittenThroughAndStays) {
  fs::create_directories(Path("data"));
  fs::create_directories(Path("links"));
  const std::string real = Write("data/samples.csv", "old\n");
  const std::string link = Path("links/samples.csv"), dangling = Path("links/new.csv");
  fs::create_symlink("../data/samples.csv", link);  // relative to the link's directory
  fs::create_symlink("../data/new.csv", dangling);
  for (const std::string& out : {link, dangling}) {
    const CliRun run = Run({"evaluate", Config(), "--samples", "20", "--samples-out", out});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::is_symlink(out)) << out;
  }
  EXPECT_EQ(fs::read_symlink(link), "../data/samples.csv");
  EXPECT_EQ(Lines(Read(real)), 21u);  // the header and 20 samples
  EXPECT_EQ(Lines(Read(Path("data/new.csv"))), 21u);
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputSafety, AReadOnlyFileOrASocketIsRefused) {
  const std::string target = Write("samples.csv", "keep\n");
  fs::permissions(target, fs::perms(0444));
  CliRun run = Run({"evaluate", Config(), "--samples", "20", "--samples-out", target});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--samples-out " + target + ": is read-only"), std::string::npos) << run.err;
  EXPECT_EQ(Read(target), "keep\n");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms(0444));
  // One of a plan's files, refused before the plan is made (a budget that would take hours).
  fs::create_directories(Path("plan"));
  const std::string report = Write("plan/report.html", "old report\n");
  fs::permissions(report, fs::perms(0444));
  run = RunCommand("timeout 120 " + PushgraspCommand({"plan", Config(), "--budget", "100000000", "--out", Path("plan")}));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--out " + report + ": is read-only"), std::string::npos) << run.err;
  EXPECT_EQ(Read(report), "old report\n");
  // A socket.
  const std::string socket_path = Path("socket.csv");
  const int listener = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  std::copy(socket_path.begin(), socket_path.end(), address.sun_path);
  ASSERT_EQ(bind(listener, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  run = Run({"evaluate", Config(), "--samples", "20", "--samples-out", socket_path});
  close(listener);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--samples-out " + socket_path + ": is a block device or a socket"), std::string::npos) << run.err;
  EXPECT_TRUE(fs::is_socket(socket_path));
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputSafety, AnOutputThatIsAnInputIsRefusedAlsoThroughALink) {
  const std::string dxf = Path("bracket.dxf"), svg = Path("bracket.svg");
  fs::copy_file(Drawing("filleted_plate_in.dxf"), dxf);
  fs::copy_file(Drawing("slot_bracket.svg"), svg);
  const std::string link = Path("bracket.yaml"), hard = Path("hard.yaml");
  fs::create_symlink(dxf, link);
  fs::create_hard_link(dxf, hard);
  const std::string dxf_text = Read(dxf), svg_text = Read(svg);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"part", dxf, "--out", dxf},
                                               std::vector<std::string>{"part", dxf, "--out", link},
                                               std::vector<std::string>{"part", dxf, "--out", hard},
                                               std::vector<std::string>{"part", svg, "--picture", svg}}) {
    const CliRun run = Run(args);
    EXPECT_EQ(run.exit_code, 2) << args[2] << " " << args[3] << ": " << run.err;
    EXPECT_NE(run.err.find(args[2] + " " + args[3] + ": is an input of this run"), std::string::npos) << run.err;
  }
  EXPECT_EQ(Read(dxf), dxf_text);
  EXPECT_EQ(Read(svg), svg_text);
  // The part file a scenario reads, through a link.
  const std::string part = Write("part.yaml", "vertices: [[0, 0], [50, 0], [50, 30], [0, 30]]\n");
  const std::string config = Write("scenario.yaml", "part:\n  file: part.yaml\ngrasp: {angle_deg: 0, opening: 100}\n");
  fs::create_symlink(part, Path("samples.csv"));
  const CliRun run = Run({"evaluate", config, "--samples", "10", "--samples-out", Path("samples.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("is an input of this run"), std::string::npos) << run.err;
  EXPECT_EQ(Read(part), "vertices: [[0, 0], [50, 0], [50, 30], [0, 30]]\n");
  // The one-step form's gripper file is an input too.
  const std::string gripper_text = "jaw_length: 60\njaw_thickness: 10\nmax_opening: 200\n";
  const std::string gripper = Write("gripper.yaml", gripper_text);
  const CliRun one_step = Run({"evaluate", part, "--gripper", gripper, "--set", "grasp={angle_deg: 0}", "--samples", "10", "--samples-out", gripper});
  EXPECT_EQ(one_step.exit_code, 2) << one_step.err;
  EXPECT_NE(one_step.err.find("--samples-out " + gripper + ": is an input of this run"), std::string::npos) << one_step.err;
  EXPECT_EQ(Read(gripper), gripper_text);
  // The part command still writes where it may.
  EXPECT_EQ(Run({"part", dxf, "--out", Path("out.yaml"), "--picture", Path("out.svg")}).exit_code, 0);
  EXPECT_NE(Read(Path("out.yaml")).find("vertices: [["), std::string::npos);
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputSafety, SignalsEndWith128PlusTheSignalAndOneLine) {
  for (const auto& [signal, code] : {std::pair<std::string, int>{"TERM", 143}, {"INT", 130}}) {
    // Appends, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that operator+.
    std::string command = "(";
    command.append(PushgraspCommand({"plan", Config(), "--out", Path("plan"), "--budget", "100000000"}))
        .append(" & pid=$!; sleep 1; kill -" + signal + " $pid; wait $pid)");
    const CliRun run = RunCommand(command);
    EXPECT_EQ(run.exit_code, code) << signal << ": " << run.err;
    EXPECT_EQ(run.err, "pushgrasp: error: interrupted; no output file was written or replaced\n") << signal;
  }
  EXPECT_FALSE(fs::exists(Path("plan/plan.json")));
  EXPECT_EQ(Temporaries(), 0);
}

// On a terminal (script(1) gives one) the interrupt line replaces the progress line, not below it.
TEST_F(OutputSafety, OnATerminalTheInterruptLineClearsTheProgressLine) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1) to make a terminal";
  std::string inner = PushgraspCommand({"plan", Config(), "--budget", "100000000"});
  inner.append(" & pid=$!; sleep 1.5; kill -INT $pid; wait $pid");
  const CliRun run = RunCommand("timeout 60 script -qec " + Quote(inner) + " /dev/null");
  const std::size_t at = run.out.find("\r\033[Kpushgrasp: error: interrupted;");
  ASSERT_TRUE(at != std::string::npos && at > 0) << run.out;
  EXPECT_EQ(run.out.substr(at - 1, 1), ")") << run.out;  // the end of "plan: rank: N/M samples (P%)"
  EXPECT_EQ(run.out.find("\npushgrasp: error: interrupted"), std::string::npos) << run.out;
}

TEST_F(OutputSafety, AFullStdoutIsAnErrorAlsoForHelpAndVersion) {
  const std::string expected = "pushgrasp: error: cannot write the result to standard output: No space left on device\n";
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"}, std::vector<std::string>{"--version"},
                                               std::vector<std::string>{"evaluate", "--help"},
                                               std::vector<std::string>{"simulate", Config(), "--json"}}) {
    const CliRun run = Run(args, " >/dev/full");
    EXPECT_EQ(run.exit_code, 1) << args[0];
    EXPECT_EQ(run.err, expected) << args[0];
  }
  EXPECT_EQ(Run({"--version"}).exit_code, 0);
}

// A full disk, made by a file-size limit (SIGXFSZ ignored, so writes fail with EFBIG), and a place
// where no file can be created: every message names the path the user gave.
TEST_F(OutputSafety, WriteErrorsNameTheUsersPathNotTheTemporary) {
  const std::vector<std::vector<std::string>> runs = {
      {"evaluate", Config(), "--samples", "300", "--samples-out", Path("samples.csv")},
      {"sweep", Config(), "--samples", "10", "--positions", "1", "--orientations-deg", "5", "--out", Path("sweep")},
      {"plan", Config(), "--budget", "200", "--out", Path("plan")},
      {"render", Config(), "--out", Path("picture.png")},
      {"render", Config(), "--out", Path("animation.svg"), "--animate"},
  };
  const std::vector<std::string> named = {Path("samples.csv"), Path("sweep/sweep."), Path("plan/report.html"),
                                          Path("picture.png"), Path("animation.svg")};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string command = "(trap '' XFSZ; ulimit -f 2; ";
    const CliRun run = RunCommand(command.append(PushgraspCommand(runs[i])).append(" >/dev/null)"));
    EXPECT_NE(run.exit_code, 0) << runs[i][0];
    EXPECT_NE(run.err.find("pushgrasp: error: "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(named[i]), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find(".pushgrasp-"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
  }
  for (const std::string& out : {std::string("/proc/samples.csv"), std::string("/sys/samples.csv")}) {
    const CliRun run = Run({"evaluate", Config(), "--samples", "10", "--samples-out", out});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("--samples-out " + out + ": cannot create a file in "), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find(".pushgrasp-"), std::string::npos) << run.err;
  }
  EXPECT_EQ(Temporaries(), 0);
}

// Each run would take hours (candidates: seconds) if it did its work first; refused at once, it ends
// well within the limit.
TEST_F(OutputSafety, UnwritablePlacesAreRefusedBeforeTheWork) {
  const std::string file = Write("file", "a regular file\n");
  const std::string huge = "1000000000000";
  const std::vector<std::vector<std::string>> runs = {
      {"plan", Config(), "--budget", "100000000", "--out", "/proc"},
      {"plan", Config(), "--budget", "100000000", "--out", file + "/plan"},
      {"sweep", Config(), "--samples", huge, "--out", "/sys"},
      {"tradeoff", Config(), "--budget", "100000000", "--out", "/proc"},
      {"evaluate", Config(), "--samples", huge, "--samples-out", "/proc/samples.csv"},
      {"rank", Config(), "--budget", "100000000", "--trace", "/proc/trace.csv"},
      {"rank", Config(), "--budget", "100000000", "--picture", file + "/rank.svg"},
      // The largest grid candidates takes (36,000 x 27 proposals): seconds, not hours.
      {"candidates", Config(), "--angle-step-deg", "0.01", "--offsets", "27", "--out", "/proc/candidates.csv"},
      {"render", Config(), "--samples", "64", "--out", "/sys/picture.svg"},
      {"part", Drawing("filleted_plate_in.dxf"), "--out", "/proc/part.yaml"},
  };
  for (const std::vector<std::string>& args : runs) {
    const CliRun run = RunCommand("timeout 120 " + PushgraspCommand(args));
    EXPECT_EQ(run.exit_code, 2) << args[0] << " " << args.back() << ": " << run.err;
    EXPECT_NE(run.err.find(" " + args.back() + ": cannot "), std::string::npos) << run.err;
  }
  if (geteuid() != 0) {  // permissions only bind a user other than root
    fs::create_directories(Path("locked"));
    fs::permissions(Path("locked"), fs::perms(0555));
    const CliRun run = RunCommand("timeout 120 " + PushgraspCommand({"plan", Config(), "--budget", "100000000", "--out", Path("locked")}));
    EXPECT_EQ(run.exit_code, 2) << run.err;
    fs::permissions(Path("locked"), fs::perms(0755));
  }
}

TEST_F(OutputSafety, MistypedFlagsAndCommandsGetTheClosestOne) {
  CliRun run = Pushgrasp({"evaluate", Config(), "--sampels", "50"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--sampels: did you mean --samples?"), std::string::npos) << run.err;
  run = Pushgrasp({"plan", Config(), "--bugdet=5", "--otu", Path("p")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--bugdet: did you mean --budget?"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--otu: did you mean --out?"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("p")));
  run = Pushgrasp({"part", Drawing("filleted_plate_in.dxf"), "--pictur", Path("p.svg")});
  EXPECT_NE(run.err.find("--pictur: did you mean --picture?"), std::string::npos) << run.err;
  run = Pushgrasp({"--verison"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--verison: did you mean --version?"), std::string::npos) << run.err;
  run = Pushgrasp({"evalute", Config()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown command 'evalute' (did you mean 'evaluate'?)"), std::string::npos) << run.err;
  // Nothing near: no guess.
  run = Pushgrasp({"evaluate", Config(), "--zzzzzz"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.find("did you mean"), std::string::npos) << run.err;
  run = Pushgrasp({"qqqqqq", Config()});
  EXPECT_EQ(run.err.find("did you mean"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pushgrasp::testing
