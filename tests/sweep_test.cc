// End-to-end tests of `pushgrasp evaluate` and `pushgrasp sweep`: the JSON keys, bit-identical JSON for
// 1 and 2 threads, --samples-out rows that `simulate` reproduces, the sweep's grid, files and picture,
// and exit code 2 for every bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"

#include "cli_runner.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using pushgrasp::testing::CliRun;
using pushgrasp::testing::Pushgrasp;
using pushgrasp::testing::Quote;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";
const std::vector<std::string> kWide = {"--set", "uncertainty.position_std=40", "--set",
                                        "uncertainty.orientation_std_deg=30"};
const std::vector<std::string> kOutcomes = {"force_closure", "jaw_lands_on_part", "missed",
                                            "pushed_out",    "no_force_closure",  "not_settled"};

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("pushgrasp_sweep_test_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

nlohmann::json JsonOf(const CliRun& run) {
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path, std::string* header) {
  std::ifstream file(path);
  std::getline(file, *header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(file, line);) {
    std::vector<std::string> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The heatmap draws every cell as one solid-colour filled <path> (heatmap.h).
int SvgCells(const std::string& svg) {
  int cells = 0;
  for (std::size_t at = 0; (at = svg.find("<path", at)) != std::string::npos; ++at) {
    const std::size_t end = svg.find('>', at);
    const std::string element = svg.substr(at, end - at);
    cells += element.find("fill:rgb(") != std::string::npos;
  }
  return cells;
}

// Exit code 2, one `pushgrasp: error:` line naming `flag`, nothing on stdout.
void ExpectBadInput(const std::vector<std::string>& args, const std::string& flag) {
  const CliRun run = Pushgrasp(args);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("pushgrasp: error: "));
  EXPECT_THAT(run.err, HasSubstr(flag));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(EvaluateCli, JsonHasEveryKey) {
  const nlohmann::json j = JsonOf(Pushgrasp({"evaluate", kDefault, "--samples", "20", "--json"}));
  for (const char* key :
       {"quality", "ci_low", "ci_high", "mean", "pdf_weighted", "samples", "outcomes", "threads", "seconds",
        "samples_per_second", "estimator", "sampler", "seed", "accuracy"})
    EXPECT_TRUE(j.contains(key)) << key;
  int total = 0;
  for (const std::string& name : kOutcomes) {
    ASSERT_TRUE(j["outcomes"].contains(name)) << name;
    total += j["outcomes"][name].get<int>();
  }
  EXPECT_EQ(j["outcomes"].size(), kOutcomes.size());
  EXPECT_EQ(total, 20);
  EXPECT_EQ(j["samples"], 20);
  EXPECT_EQ(j["estimator"], "mean");
  EXPECT_EQ(j["quality"], j["mean"]);
  EXPECT_LE(j["ci_low"].get<double>(), j["quality"].get<double>());
  EXPECT_GE(j["ci_high"].get<double>(), j["quality"].get<double>());
  EXPECT_GE(j["threads"].get<int>(), 1);
}

TEST(EvaluateCli, DefaultsComeFromTheConfig) {
  const nlohmann::json j = JsonOf(Pushgrasp({"evaluate", kDefault, "--json"}));
  EXPECT_EQ(j["samples"], 100);  // evaluation.samples
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["sampler"], "random");
  EXPECT_EQ(j["accuracy"], "default");
  const nlohmann::json k = JsonOf(Pushgrasp({"evaluate", kDefault, "--set", "evaluation.samples=37", "--set",
                                             "evaluation.seed=4", "--estimator", "pdf_weighted", "--json"}));
  EXPECT_EQ(k["samples"], 37);
  EXPECT_EQ(k["seed"], 4);
  EXPECT_EQ(k["quality"], k["pdf_weighted"]);
  const CliRun human = Pushgrasp({"evaluate", kDefault, "--samples", "10"});
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_THAT(human.out, HasSubstr("quality"));
  EXPECT_THAT(human.out, HasSubstr("pushed_out"));
  EXPECT_EQ(human.err, "");  // no progress line: stderr is not a terminal here
}

TEST(EvaluateCli, JsonBitIdenticalForOneAndTwoThreads) {
  for (const char* sampler : {"random", "sobol"}) {
    SCOPED_TRACE(sampler);
    const std::vector<std::string> args =
        Concat({"evaluate", kDefault, "--samples", "300", "--sampler", sampler, "--json"}, kWide);
    nlohmann::json one = JsonOf(Pushgrasp(Concat(args, {"--threads", "1"})));
    nlohmann::json two = JsonOf(Pushgrasp(Concat(args, {"--threads", "2"})));
    EXPECT_EQ(one["threads"], 1);
    EXPECT_EQ(two["threads"], 2);
    for (const char* timing : {"threads", "seconds", "samples_per_second", "record"}) {  // record.argv: --threads
      one.erase(timing);
      two.erase(timing);
    }
    EXPECT_EQ(one.dump(), two.dump());  // dump prints doubles round-trip exact
    EXPECT_GT(one["outcomes"]["pushed_out"].get<int>(), 0);
  }
}

TEST(EvaluateCli, SamplesOutRowsReproduceWithSimulate) {
  const fs::path dir = TempDir("samples_out");
  const fs::path csv = dir / "samples.csv";
  const nlohmann::json j = JsonOf(Pushgrasp(
      Concat({"evaluate", kDefault, "--samples", "200", "--samples-out", csv.string(), "--json"}, kWide)));
  std::string header;
  const auto rows = ReadCsv(csv, &header);
  EXPECT_EQ(header.substr(0, 37), "index,dx,dy,dtheta_deg,outcome,weight");
  ASSERT_EQ(rows.size(), 200u);
  std::map<std::string, int> counts;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_GE(rows[i].size(), 6u);
    EXPECT_EQ(rows[i][0], std::to_string(i));
    ++counts[rows[i][4]];
    const double weight = std::stod(rows[i][5]);
    EXPECT_GT(weight, 0);
    EXPECT_LE(weight, 1);
  }
  for (const std::string& name : kOutcomes) EXPECT_EQ(counts[name], j["outcomes"][name].get<int>()) << name;

  // A few rows of every outcome that occurs, failures included.
  std::map<std::string, int> checked;
  for (const auto& row : rows) {
    if (checked[row[4]] >= 3) continue;
    ++checked[row[4]];
    const std::string pose = row[1] + "," + row[2] + "," + row[3];
    const CliRun run = Pushgrasp(Concat({"simulate", kDefault, "--pose-error", pose, "--json"}, kWide));
    EXPECT_EQ(JsonOf(run)["outcome"], row[4]) << "row " << row[0] << ": " << pose;
  }
  EXPECT_GE(checked.size(), 3u);  // success and at least two kinds of failure
  fs::remove_all(dir);
}

TEST(EvaluateCli, BadInputExitsTwo) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--samples", "0"}, "--samples"},
      {{"--samples", ""}, "--samples"},
      {{"--samples=-5"}, "--samples"},
      {{"--samples", "ten"}, "--samples"},
      {{"--threads", "0"}, "--threads"},
      {{"--threads", "-2"}, "--threads"},
      {{"--seed", "-1"}, "--seed"},
      {{"--estimator", "median"}, "--estimator"},
      {{"--sampler", "halton"}, "--sampler"},
      {{"--accuracy", "fast"}, "--accuracy"},
      {{"--set", "uncertainty.position_std=-1"}, "uncertainty.position_std"},
      {{"--set", "uncertainty.orientation_std_deg=.nan"}, "uncertainty.orientation_std_deg"},
      {{"--set", "uncertainty.along_axis_std=.inf"}, "uncertainty.along_axis_std"},
      {{"--set", "evaluation.samples=0"}, "evaluation.samples"},
  };
  for (const auto& [args, flag] : cases) {
    SCOPED_TRACE(flag);
    ExpectBadInput(Concat({"evaluate", kDefault}, args), flag);
  }
  ExpectBadInput({"evaluate", kDefault, "--estimator", "median"}, "mean or pdf_weighted");
  ExpectBadInput({"evaluate", kDefault, "--sampler", "halton"}, "random or sobol");
}

TEST(SweepCli, WritesCsvJsonAndPictures) {
  const fs::path dir = TempDir("files");
  const CliRun run = Pushgrasp({"sweep", kDefault, "--out", dir.string(), "--positions", "0,10,40",
                                "--orientations-deg", "5:25:2", "--samples", "12"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("max"));
  EXPECT_THAT(run.out, HasSubstr("min"));
  EXPECT_THAT(run.out, HasSubstr("position_std"));

  std::string header;
  const auto rows = ReadCsv(dir / "sweep.csv", &header);
  EXPECT_EQ(header, "position_std,orientation_std_deg,quality,ci_low,ci_high,mean,pdf_weighted,samples,along_axis_std");
  ASSERT_EQ(rows.size(), 6u);
  const std::vector<std::pair<double, double>> expected = {{0, 5},   {0, 25}, {10, 5},
                                                           {10, 25}, {40, 5}, {40, 25}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 9u);
    EXPECT_EQ(rows[i][8], "0");
    EXPECT_EQ(std::stod(rows[i][0]), expected[i].first) << i;
    EXPECT_EQ(std::stod(rows[i][1]), expected[i].second) << i;
    EXPECT_EQ(rows[i][7], "12");
    const double quality = std::stod(rows[i][2]);
    EXPECT_LE(std::stod(rows[i][3]), quality);
    EXPECT_GE(std::stod(rows[i][4]), quality);
  }

  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "sweep.json"));
  ASSERT_EQ(j["cells"].size(), 6u);
  EXPECT_EQ(j["samples"], 72);
  for (const char* key : {"min", "max", "positions", "orientations_deg", "seconds", "threads"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_LE(j["min"]["quality"].get<double>(), j["max"]["quality"].get<double>());
  for (const auto& cell : j["cells"]) EXPECT_EQ(cell["outcomes"].size(), kOutcomes.size());

  const std::string svg = ReadFile(dir / "sweep.svg");
  EXPECT_THAT(svg, StartsWith("<?xml"));
  EXPECT_EQ(SvgCells(svg), 6);
  EXPECT_EQ(ReadFile(dir / "sweep.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  fs::remove_all(dir);
}

TEST(SweepCli, DefaultGridIsThePapers) {
  const fs::path dir = TempDir("paper_grid");
  const double d = LoadScenario(kDefault).part.diameter;
  const nlohmann::json j =
      JsonOf(Pushgrasp({"sweep", kDefault, "--out", dir.string(), "--samples", "1", "--json"}));
  ASSERT_EQ(j["positions"].size(), 10u);
  ASSERT_EQ(j["orientations_deg"].size(), 10u);
  EXPECT_NEAR(j["positions"][0].get<double>(), 0.055 * d, 1e-9);
  EXPECT_NEAR(j["positions"][9].get<double>(), 1.11 * d, 1e-9);
  EXPECT_NEAR(j["orientations_deg"][0].get<double>(), 5, 1e-12);
  EXPECT_NEAR(j["orientations_deg"][6].get<double>(), 41.6667, 1e-4);  // the paper's minimum, 41.7°
  EXPECT_NEAR(j["orientations_deg"][9].get<double>(), 60, 1e-12);
  std::string header;
  EXPECT_EQ(ReadCsv(dir / "sweep.csv", &header).size(), 100u);
  EXPECT_EQ(SvgCells(ReadFile(dir / "sweep.svg")), 100);
  // --json prints what sweep.json holds.
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir / "sweep.json")), j);
  fs::remove_all(dir);
}

TEST(SweepCli, GridSyntax) {
  const fs::path dir = TempDir("grid_syntax");
  const std::vector<std::pair<std::string, std::vector<double>>> cases = {
      {"1:3:3", {1, 2, 3}}, {"2:2:1", {2}},       {" 1, 2.5 ", {1, 2.5}},
      {"0", {0}},           {"3:1:3", {3, 2, 1}}, {"+4,1e1", {4, 10}}};
  for (const auto& [text, values] : cases) {
    SCOPED_TRACE(text);
    const nlohmann::json j = JsonOf(Pushgrasp({"sweep", kDefault, "--out", dir.string(), "--positions", text,
                                               "--orientations-deg", "10", "--samples", "1", "--json"}));
    EXPECT_EQ(j["positions"].get<std::vector<double>>(), values);
    EXPECT_EQ(j["cells"].size(), values.size());
  }
  fs::remove_all(dir);
}

TEST(SweepCli, SameResultsForOneAndTwoThreads) {
  const fs::path dir = TempDir("threads");
  const std::vector<std::string> args = {
      "sweep", kDefault,    "--out", dir.string(), "--positions", "20,60", "--orientations-deg",
      "10,40", "--samples", "70",    "--json"};
  nlohmann::json one = JsonOf(Pushgrasp(Concat(args, {"--threads", "1"})));
  nlohmann::json two = JsonOf(Pushgrasp(Concat(args, {"--threads", "2"})));
  for (const char* timing : {"threads", "seconds", "samples_per_second", "record"}) {  // record.argv: --threads
    one.erase(timing);
    two.erase(timing);
  }
  EXPECT_EQ(one.dump(), two.dump());
  fs::remove_all(dir);
}

// --along-axis is a third axis (fastest in the rows), one heatmap per value; --target draws contours,
// labels cells with the digits it needs and warns when the samples cannot resolve it.
TEST(SweepCli, AlongAxisTargetAndRange) {
  const fs::path dir = TempDir("along");
  const CliRun run = Pushgrasp({"sweep", kDefault, "--out", dir.string(), "--positions", "5,20", "--orientations-deg",
                                "5", "--along-axis", "0,15", "--samples", "60", "--target", "0.99", "--range", "0.5:1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("60 samples per cell cannot resolve the target 0.99"));
  EXPECT_THAT(run.err, HasSubstr("--samples 381"));
  std::string header;
  const auto rows = ReadCsv(dir / "sweep.csv", &header);
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> expected = {{"5", "0"}, {"5", "15"}, {"20", "0"}, {"20", "15"}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i][0], expected[i].first);
    EXPECT_EQ(rows[i][8], expected[i].second);
  }
  // The along-axis error changes the outcomes (the same normals, scaled by 0 or 15).
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "sweep.json"));
  EXPECT_NE(j["cells"][2]["outcomes"], j["cells"][3]["outcomes"]);
  EXPECT_TRUE(fs::exists(dir / "sweep_along1.svg"));
  // Isotropic: the along-axis std of every cell is its position std.
  const nlohmann::json iso = JsonOf(Pushgrasp({"sweep", kDefault, "--out", dir.string(), "--positions", "5,20",
                                               "--orientations-deg", "5", "--samples", "60", "--json", "--set",
                                               "uncertainty.isotropic=true"}));
  EXPECT_EQ(iso["cells"][0]["along_axis_std"], 5);
  EXPECT_EQ(iso["cells"][1]["along_axis_std"], 20);
  fs::remove_all(dir);
}

TEST(SweepCli, BadInputExitsTwo) {
  const fs::path dir = TempDir("bad");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--positions", ""}, "--positions"},
      {{"--positions", "1:2:0"}, "--positions"},
      {{"--positions", "1:2"}, "--positions"},
      {{"--positions", "1:2:3:4"}, "--positions"},
      {{"--positions", "1:2:x"}, "--positions"},
      {{"--positions", "a,b"}, "--positions"},
      {{"--positions", "1,,2"}, "--positions"},
      {{"--positions=-1"}, "--positions"},
      {{"--positions", "1,-2"}, "--positions"},
      {{"--positions", "nan"}, "--positions"},
      {{"--orientations-deg", "5:inf:3"}, "--orientations-deg"},
      {{"--orientations-deg", "x"}, "--orientations-deg"},
      {{"--samples", "0"}, "--samples"},
      {{"--threads", "0"}, "--threads"},
      {{"--sampler", "grid"}, "--sampler"},
      {{"--estimator", "max"}, "--estimator"},
      {{"--range", "0.9"}, "--range"},
      {{"--range", "1:0.5"}, "--range"},
      {{"--range", "0:1.5"}, "--range"},
      {{"--range", "0.5x:1"}, "--range"},
      {{"--target", "1"}, "--target"},
      {{"--along-axis", "-3"}, "--along-axis"},
      {{"--along-axis", "5", "--set", "uncertainty.isotropic=true"}, "--along-axis"},
  };
  for (const auto& [args, flag] : cases) {
    SCOPED_TRACE(flag + " " + (args.size() > 1 ? args[1] : args[0]));
    ExpectBadInput(Concat({"sweep", kDefault, "--out", dir.string()}, args), flag);
  }
  ExpectBadInput({"sweep", kDefault}, "--out");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pushgrasp
