// End-to-end tests of the picture commands: `render`, `rank --picture` and `plot-convergence`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using pushgrasp::testing::CliRun;
using pushgrasp::testing::Pushgrasp;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

class PictureCli : public testing::TempDirTest {};

// Exit code 2, one `pushgrasp: error:` line containing `what`, nothing on stdout.
void ExpectInputError(const CliRun& run, const std::string& what) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("pushgrasp: error: "));
  EXPECT_THAT(run.err, HasSubstr(what));
  EXPECT_EQ(Count(run.err, "\n"), 1u) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST_F(PictureCli, RenderSamplesAreTheEvaluationsSamples) {
  // Wide uncertainty, so that some of the 6 samples fail.
  const std::vector<std::string> wide = {"--set", "uncertainty.position_std=45", "--set",
                                         "uncertainty.orientation_std_deg=30"};
  std::vector<std::string> render = {"render", kDefault, "--out", Path("s.svg"), "--samples", "6"};
  render.insert(render.end(), wide.begin(), wide.end());
  const CliRun run = Pushgrasp(render);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> evaluate = {"evaluate", kDefault, "--samples", "6", "--samples-out", Path("s.csv")};
  evaluate.insert(evaluate.end(), wide.begin(), wide.end());
  ASSERT_EQ(Pushgrasp(evaluate).exit_code, 0);

  // `sample I ...: OUTCOME` per sample, successes first; the same outcomes as evaluate's rows.
  std::map<int, std::string> rendered;
  std::istringstream lines(run.out);
  bool failure_seen = false;
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("sample ")) continue;
    const std::string outcome = line.substr(line.rfind(": ") + 2);
    rendered[std::stoi(line.substr(7))] = outcome;
    if (outcome != "force_closure") failure_seen = true;
    EXPECT_FALSE(failure_seen && outcome == "force_closure") << "a success after a failure: " << run.out;
  }
  ASSERT_EQ(rendered.size(), 6u) << run.out;
  std::istringstream csv(ReadFile(Path("s.csv")));
  std::string row;
  std::getline(csv, row);  // header: index,dx,dy,dtheta_deg,outcome,weight
  int failures = 0;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(std::getline(csv, row));
    std::vector<std::string> fields;
    std::stringstream split(row);
    for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
    EXPECT_EQ(rendered[std::stoi(fields[0])], fields[4]) << row;
    failures += fields[4] != "force_closure";
  }
  EXPECT_GT(failures, 0) << "no failure among the samples: the test would not see the ordering";
  EXPECT_LT(failures, 6);
  EXPECT_THAT(ReadFile(Path("s.svg")), StartsWith("<?xml"));
  EXPECT_THAT(run.out, HasSubstr("wrote " + Path("s.svg")));
}

TEST_F(PictureCli, RenderWritesEachFormat) {
  const CliRun png = Pushgrasp({"render", kDefault, "--out", Path("p.png"), "--pose-error", "0,5,-10"});
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_THAT(png.out, StartsWith("pose error   dx 0, dy 5 mm, dtheta -10 deg: "));
  EXPECT_EQ(ReadFile(Path("p.png")).substr(0, 8), "\x89PNG\r\n\x1a\n");
  ASSERT_EQ(Pushgrasp({"render", kDefault, "--out", Path("p.pdf")}).exit_code, 0);
  EXPECT_EQ(ReadFile(Path("p.pdf")).substr(0, 5), "%PDF-");
  EXPECT_EQ(Count(ReadFile(Path("p.pdf")), "/Type /Page %"), 1u);

  const CliRun frames = Pushgrasp({"render", kDefault, "--out", Path("f.png"), "--animate"});
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  EXPECT_THAT(frames.out, HasSubstr(Path("f_000.png")));
  EXPECT_TRUE(fs::exists(Path("f_001.png")));
}

TEST_F(PictureCli, AnimationFramesAreWrittenAsOneOutputSet) {
  const CliRun frames = Pushgrasp({"render", kDefault, "--out", Path("a.png"), "--animate", "--pose-error", "0,5,10"});
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  int written = 0;
  for (const auto& entry : fs::directory_iterator(Path(""))) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(name.front(), '.') << "a temporary left behind: " << name;
    if (name.rfind("a_", 0) == 0) {
      ++written;
      EXPECT_EQ(ReadFile(entry.path()).substr(0, 8), "\x89PNG\r\n\x1a\n") << name;
    }
  }
  EXPECT_GT(written, 2);
  EXPECT_THAT(frames.out, HasSubstr("wrote " + std::to_string(written) + " frames"));
  // A directory that does not exist: refused before any frame is drawn, nothing written.
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("none/a.svg"), "--animate"}), "--out");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("none/a.pdf"), "--animate"}), "--out");
  EXPECT_FALSE(fs::exists(Path("none")));
}

TEST_F(PictureCli, RenderRejectsBadFlags) {
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.jpg")}), "--out " + Path("p.jpg") + ": must end in .png, .svg or .pdf");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.svg"), "--samples", "0"}), "--samples 0");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.svg"), "--samples", "65"}), "from 1 to 64");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.svg"), "--samples", "3", "--pose-error", "0,1,0"}),
                   "--samples and --pose-error");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.svg"), "--samples", "3", "--animate"}), "--animate");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("p.svg"), "--pose-error", "1,2"}), "--pose-error 1,2");
  ExpectInputError(Pushgrasp({"render", kDefault, "--out", Path("no/such/dir/p.svg")}), "cannot write");
  EXPECT_FALSE(fs::exists(Path("p.svg")));
}

TEST_F(PictureCli, RankPictureDrawsTheGraspMap) {
  const CliRun run = Pushgrasp({"rank", kDefault, "--budget", "600", "--picture", Path("map.svg"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, StartsWith("{"));  // the JSON alone on stdout
  const std::string svg = ReadFile(Path("map.svg"));
  // The part's convex pieces, each one filled path (the tape dispenser has several).
  EXPECT_GE(Count(svg, "fill:rgb(83.529412%,87.058824%,91.764706%)"), 2u);
  // One stroked line per candidate, and the best's black outline under its line.
  const std::size_t candidates = Count(run.out, "\"pulls\"");
  EXPECT_GT(candidates, 100u);
  EXPECT_GE(Count(svg, "stroke-linecap:round"), candidates + 1);
  ExpectInputError(Pushgrasp({"rank", kDefault, "--picture", Path("map.gif")}), "--picture");
}

TEST_F(PictureCli, PlotConvergenceDrawsALinePerPolicy) {
  std::ofstream(Path("c.csv")) << "scenario,policy,samples,regret_median,regret_q1,regret_q3\n"
                                  "default,uniform,16,0.2,0.1,0.3\ndefault,uniform,160,0.1,0.05,0.2\n"
                                  "default,uniform,1600,0.01,0,0.02\ndefault,lucb,16,0.2,0.1,0.3\n"
                                  "default,lucb,160,0.02,0,0.05\ndefault,lucb,1600,0,0,0\n"
                                  "wide,uniform,16,0.3,0.2,0.4\nwide,uniform,1600,0.1,0.05,0.15\n"
                                  "wide,lucb,16,0.3,0.2,0.4\nwide,lucb,1600,0.02,0.01,0.03\n";
  const CliRun run =
      Pushgrasp({"plot-convergence", Path("c.csv"), "--out", Path("c.svg"), "--out", Path("c.png")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "wrote " + Path("c.svg") + "\nwrote " + Path("c.png") + "\n");
  const std::string svg = ReadFile(Path("c.svg"));
  EXPECT_EQ(Count(svg, "fill-opacity:0.18"), 4u);  // a quartile band per scenario and policy
  EXPECT_EQ(ReadFile(Path("c.png")).substr(0, 8), "\x89PNG\r\n\x1a\n");

  std::ofstream(Path("bad.csv")) << "scenario,policy,samples,regret_median,regret_q1\n";
  ExpectInputError(Pushgrasp({"plot-convergence", Path("bad.csv"), "--out", Path("b.svg")}),
                   Path("bad.csv") + ":1: missing column regret_q3");
  std::ofstream(Path("bad2.csv")) << "scenario,policy,samples,regret_median,regret_q1,regret_q3\n"
                                     "default,uniform,16,0.2,0.1,0.3\ndefault,uniform,160,x,0.05,0.2\n";
  ExpectInputError(Pushgrasp({"plot-convergence", Path("bad2.csv"), "--out", Path("b.svg")}),
                   Path("bad2.csv") + ":3: regret_median: 'x' is not a finite number");
  std::ofstream(Path("bad3.csv")) << "scenario,policy,samples,regret_median,regret_q1,regret_q3\n"
                                     "default,uniform,0,0.2,0.1,0.3\n";
  ExpectInputError(Pushgrasp({"plot-convergence", Path("bad3.csv"), "--out", Path("b.svg")}),
                   Path("bad3.csv") + ":2: samples: must be > 0");
  EXPECT_FALSE(fs::exists(Path("b.svg")));
}

}  // namespace
}  // namespace pushgrasp
