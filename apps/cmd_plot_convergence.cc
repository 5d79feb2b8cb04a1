// `pushgrasp plot-convergence`: the ranking benchmark's convergence table (bench/rank_convergence.csv:
// scenario,policy,samples,regret_median,regret_q1,regret_q3) as a line chart — one panel per
// scenario, one line per policy with its quartile band, samples on a log axis.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "output_files.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/line_chart.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/text.h"

namespace pushgrasp {
namespace {

struct PlotConvergenceArgs {
  std::string csv;
  std::vector<std::string> outs;
};

constexpr const char* kColumns[] = {"scenario", "policy", "samples", "regret_median", "regret_q1", "regret_q3"};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

struct Point {
  double samples, median, q1, q3;
};

LineChart ReadConvergence(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open the file");
  std::string line;
  if (!std::getline(file, line)) throw InputError(path + ":1: empty file; expected the header " + "scenario,policy,samples,regret_median,regret_q1,regret_q3");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitCsv(line);
  std::size_t index[6];
  for (int c = 0; c < 6; ++c) {
    const auto it = std::find(header.begin(), header.end(), kColumns[c]);
    if (it == header.end())
      throw InputError(path + ":1: missing column " + kColumns[c] +
                       "; the header must name scenario,policy,samples,regret_median,regret_q1,regret_q3");
    index[c] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<std::string> scenarios;
  std::map<std::string, std::vector<std::string>> policies;  // per scenario, in order of appearance
  std::map<std::pair<std::string, std::string>, std::vector<Point>> points;
  for (int number = 2; std::getline(file, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsv(line);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (fields.size() != header.size())
      throw InputError(where + std::to_string(fields.size()) + " fields, the header has " + std::to_string(header.size()));
    double values[4];
    for (int c = 2; c < 6; ++c) {
      const std::string& text = fields[index[c]];
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), values[c - 2]);
      if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(values[c - 2]))
        throw InputError(where + kColumns[c] + ": '" + Excerpt(text) + "' is not a finite number");
    }
    if (!(values[0] > 0)) throw InputError(where + "samples: must be > 0 (a log axis), got " + fields[index[2]]);
    // Quartiles: the band goes from q1 to q3 and holds the median.
    if (!(values[2] <= values[1] && values[1] <= values[3]))
      throw InputError(where + "regret_q1, regret_median, regret_q3: must be in order (q1 <= median <= q3), got " +
                       fields[index[4]] + ", " + fields[index[3]] + ", " + fields[index[5]]);
    const std::string& scenario = fields[index[0]];
    const std::string& policy = fields[index[1]];
    if (std::find(scenarios.begin(), scenarios.end(), scenario) == scenarios.end()) scenarios.push_back(scenario);
    std::vector<std::string>& names = policies[scenario];
    if (std::find(names.begin(), names.end(), policy) == names.end()) names.push_back(policy);
    points[{scenario, policy}].push_back({values[0], values[1], values[2], values[3]});
  }
  if (scenarios.empty()) throw InputError(path + ": no rows after the header");

  LineChart chart;
  chart.title = "Ranking: simple regret of the recommendation against samples";
  chart.subtitle = "median over benchmark seeds, band from the first to the third quartile  ·  " + path;
  for (const std::string& scenario : scenarios) {
    ChartPanel panel;
    panel.title = "scenario " + scenario;
    panel.x_label = "samples (log scale)";
    panel.y_label = "simple regret (best true quality − recommended's)";
    panel.log_x = true;
    for (const std::string& policy : policies[scenario]) {
      std::vector<Point>& p = points[{scenario, policy}];
      std::stable_sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.samples < b.samples; });
      LineSeries series;
      series.name = policy;
      for (const Point& q : p) {
        series.x.push_back(q.samples);
        series.y.push_back(q.median);
        series.low.push_back(q.q1);
        series.high.push_back(q.q3);
      }
      panel.series.push_back(std::move(series));
    }
    chart.panels.push_back(std::move(panel));
  }
  return chart;
}

int RunPlotConvergence(const PlotConvergenceArgs& args) {
  for (const std::string& out : args.outs) RequireImageFormat("--out", out);
  const LineChart chart = ReadConvergence(args.csv);
  if (!WritesOutput()) return kExitOk;  // under mpirun one picture, by the root
  OutputSet outputs({args.csv});
  for (const std::string& out : args.outs) WriteLineChart(chart, outputs.Add("--out", out));
  outputs.Commit();
  for (const std::string& out : args.outs) std::printf("wrote %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

void AddPlotConvergenceCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<PlotConvergenceArgs>();
  CLI::App* command = app.add_subcommand(
      "plot-convergence", "draw the ranking benchmark's regret-vs-samples table (bench/rank_convergence.csv)");
  command->add_option("CSV", args->csv, "columns scenario,policy,samples,regret_median,regret_q1,regret_q3")
      ->required();
  command->add_option("--out", args->outs, "the chart; .png, .svg or .pdf (repeatable)")
      ->type_name("FILE")
      ->required()
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->callback([args, action] { *action = [args] { return RunPlotConvergence(*args); }; });
}

}  // namespace pushgrasp
