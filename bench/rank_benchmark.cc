// Sample efficiency of the bandit policies on a scenario's candidate set (issue 5): how many samples
// each policy needs until its recommendation is within `tolerance` of the best candidate's true quality
// and stays there. Not a timing benchmark, so a plain program rather than Google Benchmark.
//
// The true qualities come from one large uniform run: every candidate with the same `samples_per_arm`
// pose errors (stream seed 1000), which is also an outcome table. Each benchmark seed then runs the
// planner's own Rank() on arms that replay that table with the pose errors in a seed-specific random
// order — pull j of every arm is table column perm_s(j) (common random numbers kept) — so a run costs
// milliseconds instead of a fresh simulation. Arms pulled more than samples_per_arm times wrap around.
// Writes one CSV row per (policy, seed) and the true qualities; bench/rank_bench.py summarises.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/simulator_arms.h"

namespace pushgrasp {
namespace {

struct Settings {
  std::string config, name = "default", true_out, cache, out, regret_out;
  std::vector<Policy> policies = {Policy::kUniform, Policy::kPruning,  Policy::kUcb1,   Policy::kBayesUcb,
                                  Policy::kThompson, Policy::kLucb, Policy::kTopTwo, Policy::kNeighbourThompson};
  std::vector<std::string> sets;
  int samples_per_arm = 2000, seeds = 20;
  std::int64_t budget = 100000;
  double tolerance = 0.02, epsilon = 0.02, delta = 0.1;
  double neighbour_weight = PlannerOptions{}.neighbour_weight, twin_weight = PlannerOptions{}.twin_weight;
  double shortlist = -1;  // >= 0: rank only the candidates within this of the best (a genie's short list)
  bool lower_bound = true;  // --recommend mean|lower_bound, as `pushgrasp rank --recommend`
};

// Replays the outcome table; pull j of arm k is column perm[j mod N] of row k. The coordinates and twin
// coordinates are the candidates' own, as SimulatorArms gives them.
class TableArms : public Arms {
 public:
  TableArms(const std::vector<std::uint8_t>& table, const std::vector<std::vector<double>>& coordinates,
            const std::vector<std::vector<double>>& twins, int columns, std::uint64_t seed)
      : table_(table), coordinates_(coordinates), twins_(twins), arms_(static_cast<int>(coordinates.size())),
        columns_(columns),
        perm_(columns) {
    std::iota(perm_.begin(), perm_.end(), 0);
    std::mt19937_64 random(seed);
    std::shuffle(perm_.begin(), perm_.end(), random);
  }
  int size() const override { return arms_; }
  bool Pull(int arm, std::int64_t pull) const override {
    return table_[static_cast<std::size_t>(arm) * columns_ + perm_[pull % columns_]] != 0;
  }
  std::vector<double> Coordinates(int arm) const override { return coordinates_[arm]; }
  std::vector<double> TwinCoordinates(int arm) const override { return twins_[arm]; }

 private:
  const std::vector<std::uint8_t>& table_;
  const std::vector<std::vector<double>>& coordinates_, twins_;
  int arms_, columns_;
  std::vector<int> perm_;
};

int Main(int argc, char** argv) {
  Settings s;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--config") s.config = value;
    else if (key == "--set") s.sets.push_back(value);
    else if (key == "--name") s.name = value;
    else if (key == "--true-out") s.true_out = value;
    else if (key == "--cache") s.cache = value;
    else if (key == "--out") s.out = value;
    else if (key == "--regret-out") s.regret_out = value;
    else if (key == "--policies") {
      s.policies.clear();
      for (std::size_t at = 0; at <= value.size();) {
        const std::size_t comma = std::min(value.find(',', at), value.size());
        const auto policy = PolicyFromString(value.substr(at, comma - at));
        if (!policy) {
          std::cerr << "rank_benchmark: --policies: unknown policy " << value.substr(at, comma - at) << "\n";
          return 2;
        }
        s.policies.push_back(*policy);
        at = comma + 1;
      }
    }
    else if (key == "--samples-per-arm") s.samples_per_arm = std::stoi(value);
    else if (key == "--seeds") s.seeds = std::stoi(value);
    else if (key == "--budget") s.budget = std::stoll(value);
    else if (key == "--delta") s.delta = std::stod(value);
    else if (key == "--neighbour-weight") s.neighbour_weight = std::stod(value);
    else if (key == "--twin-weight") s.twin_weight = std::stod(value);
    else if (key == "--shortlist") s.shortlist = std::stod(value);
    else if (key == "--recommend") s.lower_bound = value != "mean";
    else {
      std::cerr << "rank_benchmark: unknown option " << key << "\n";
      return 2;
    }
  }
  if (s.config.empty() || s.out.empty() || s.true_out.empty() || s.cache.empty()) {
    std::cerr << "usage: rank_benchmark --config FILE [--set K=V]... --name NAME --true-out FILE.csv "
                 "--cache FILE.bin --out FILE.csv [--samples-per-arm N] [--seeds S] [--budget B] [--delta D]\n";
    return 2;
  }
  const Scenario scenario = LoadScenario(s.config, s.sets);
  const std::vector<Candidate> candidates =
      GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  const int arms = static_cast<int>(candidates.size()), columns = s.samples_per_arm;

  // The outcome table: cached, as it is the expensive part (arms × columns push-grasps).
  std::vector<std::uint8_t> table(static_cast<std::size_t>(arms) * columns);
  std::ifstream cached(s.cache, std::ios::binary);
  int cached_arms = 0, cached_columns = 0;
  if (cached && cached.read(reinterpret_cast<char*>(&cached_arms), sizeof cached_arms) &&
      cached.read(reinterpret_cast<char*>(&cached_columns), sizeof cached_columns) && cached_arms == arms &&
      cached_columns == columns && cached.read(reinterpret_cast<char*>(table.data()), table.size())) {
    std::cerr << s.name << ": outcome table from " << s.cache << "\n";
  } else {
    std::cerr << s.name << ": simulating " << arms << " x " << columns << " push-grasps...\n";
    std::vector<Grasp> grasps;
    for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    const SimulatorArms simulated(scene, grasps, scenario.uncertainty, Sampler::kRandom, 1000);
    tbb::parallel_for(std::size_t{0}, table.size(), [&](std::size_t i) {
      table[i] = simulated.Pull(static_cast<int>(i / columns), static_cast<std::int64_t>(i % columns)) ? 1 : 0;
    });
    std::ofstream out(s.cache, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&arms), sizeof arms);
    out.write(reinterpret_cast<const char*>(&columns), sizeof columns);
    out.write(reinterpret_cast<const char*>(table.data()), table.size());
  }

  std::vector<double> quality(arms);
  {
    std::ofstream out(s.true_out);
    out << "# true qualities: " << columns << " samples per candidate, uniform, pose-error seed 1000; "
        << s.config;
    for (const std::string& set : s.sets) out << " --set " << set;
    out << "\nid,angle_deg,center_x,center_y,opening,samples,successes,quality\n";
    for (int k = 0; k < arms; ++k) {
      const int successes = std::accumulate(table.begin() + static_cast<std::ptrdiff_t>(k) * columns,
                                            table.begin() + static_cast<std::ptrdiff_t>(k + 1) * columns, 0);
      quality[k] = static_cast<double>(successes) / columns;
      const Candidate& c = candidates[k];
      out << c.id << "," << c.angle_deg << "," << c.center.x() << "," << c.center.y() << "," << c.opening << ","
          << columns << "," << successes << "," << quality[k] << "\n";
    }
  }
  const double best = *std::max_element(quality.begin(), quality.end());

  // The arms the planner sees: every candidate, or with --shortlist only those the genie knows to be
  // within D of the best.
  std::vector<std::uint8_t> rows;
  std::vector<double> row_quality;
  std::vector<std::string> ids;
  std::vector<std::vector<double>> coordinates, twins;
  for (int k = 0; k < arms; ++k) {
    if (s.shortlist >= 0 && quality[k] < best - s.shortlist) continue;
    rows.insert(rows.end(), table.begin() + static_cast<std::ptrdiff_t>(k) * columns,
                table.begin() + static_cast<std::ptrdiff_t>(k + 1) * columns);
    row_quality.push_back(quality[k]);
    ids.push_back(candidates[k].id);
    const Grasp grasp = candidates[k].ToGrasp();
    coordinates.push_back(GraspCoordinates(scenario.part.centroid, grasp, scenario.uncertainty));
    twins.push_back(TwinGraspCoordinates(scenario.part.centroid, grasp, scenario.uncertainty));
  }
  table.swap(rows);
  quality.swap(row_quality);
  // Simple regret against samples, at log-spaced counts (10 a decade from 16 to the budget): the regret
  // of the recommendation after the last batch that ended at or before the count. A run that stopped
  // earlier keeps its final answer.
  std::vector<std::int64_t> checkpoints;
  for (int i = 0;; ++i) {
    const auto count = static_cast<std::int64_t>(std::llround(16 * std::pow(10.0, i / 10.0)));
    if (count > s.budget) break;
    if (checkpoints.empty() || count > checkpoints.back()) checkpoints.push_back(count);
  }
  std::ofstream regret_out;
  if (!s.regret_out.empty()) {
    regret_out.open(s.regret_out);
    regret_out << "scenario,policy,seed,samples,regret\n";
  }

  std::ofstream out(s.out);
  out << "scenario,policy,seed,budget,samples_needed,converged,stop_reason,samples,recommended,"
         "recommended_quality,best_quality,certified,wrong\n";
  for (Policy policy : s.policies) {
    for (int seed = 1; seed <= s.seeds; ++seed) {
      PlannerOptions options;  // the defaults, as `pushgrasp rank` uses them
      options.policy = policy;
      options.budget = s.budget;
      options.seed = static_cast<std::uint64_t>(seed);
      options.epsilon = s.epsilon;
      options.delta = s.delta;
      options.recommend_lower_bound = s.lower_bound;
      options.neighbour_weight = s.neighbour_weight;
      options.twin_weight = s.twin_weight;
      std::int64_t needed = -1;  // the samples at the first batch of the final good stretch
      std::vector<std::pair<std::int64_t, double>> regret;  // (samples, regret) after each batch
      options.trace = [&](const BatchRecord& r) {
        const bool good = quality[r.recommended] >= best - s.tolerance;
        if (!good) needed = -1;
        else if (needed < 0) needed = r.samples;
        regret.push_back({r.samples, best - quality[r.recommended]});
      };
      const TableArms table_arms(table, coordinates, twins, columns, static_cast<std::uint64_t>(seed) * 7919);
      const RankSummary summary = Rank(table_arms, options, {.threads = 2});
      const double q = quality[summary.recommended];
      const bool wrong = summary.stop_reason == StopReason::kCertified && q < best - s.epsilon;
      out << s.name << "," << ToString(policy) << "," << seed << "," << s.budget << "," << needed << ","
          << (needed >= 0 ? 1 : 0) << "," << ToString(summary.stop_reason) << "," << summary.samples << ","
          << ids[summary.recommended] << "," << q << "," << best << "," << (summary.certified ? 1 : 0)
          << "," << (wrong ? 1 : 0) << "\n";
      if (regret_out.is_open()) {
        std::size_t at = 0;
        for (const std::int64_t count : checkpoints) {
          while (at + 1 < regret.size() && regret[at + 1].first <= count) ++at;
          if (regret.empty() || regret[at].first > count) continue;  // no batch done yet
          regret_out << s.name << "," << ToString(policy) << "," << seed << "," << count << "," << regret[at].second
                     << "\n";
        }
      }
    }
    std::cerr << s.name << ": " << ToString(policy) << " done\n";
  }
  return 0;
}

}  // namespace
}  // namespace pushgrasp

int main(int argc, char** argv) { return pushgrasp::Main(argc, argv); }
