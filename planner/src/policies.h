// The policies' batch choice (private to the planner): given the counts at the start of a batch, the
// arms of its n pulls, in order.
#pragma once

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "pushgrasp/planner/arms.h"
#include "pushgrasp/planner/posterior.h"

namespace pushgrasp {

struct BanditState {
  std::vector<std::int64_t> pulls, successes;
  std::vector<char> active;  // pruning drops arms; every other policy keeps all active
  std::int64_t samples = 0;  // pulls in all
  std::int64_t batch = 0;    // batches done (the 0-based index of the one being chosen)
  int leader = 0;            // the recommended arm at the start of the batch
  std::vector<double> score;  // what the recommendation maximises (bandit.h), kept current per arm

  int size() const { return static_cast<int>(pulls.size()); }
  double PosteriorMean(int k) const;
};

// The per-arm exploration level β(n) = log(K·π²·n²/(3δ)) of the certificate (bandit.h).
double CertificateLevel(int arms, double pulls, double delta);
// Whether the certificate holds for these counts (bandit.h), with h = `leader`.
bool Certified(const std::vector<std::int64_t>& pulls, const std::vector<std::int64_t>& successes, int leader,
               double epsilon, double delta);

class Selector {
 public:
  virtual ~Selector() = default;
  // Appends n arm indices to `picks`. `arena` runs any parallel work (Thompson's draws).
  virtual void Select(const BanditState& state, int n, tbb::task_arena& arena, std::vector<int>* picks) = 0;
  // The posterior of arm k that the policy and the recommendation use: the arm's own Beta(1 + s, 1 + f)
  // unless the policy shares evidence between neighbours.
  virtual BetaPosterior Posterior(const BanditState& state, int k) const;
  // Appends the arms whose Posterior depends on arm k's counts: k itself, and any neighbours.
  virtual void Dependents(int k, std::vector<int>* arms) const { arms->push_back(k); }
};

// The policies (bandit.h's Policy says which one Rank makes; the policies do not know its options).
std::unique_ptr<Selector> MakeRoundRobin();  // uniform and pruning
std::unique_ptr<Selector> MakeUcb1();
std::unique_ptr<Selector> MakeBayesUcb();
std::unique_ptr<Selector> MakeLucb(double delta);
// Thompson sampling over `arms` arms; `top_two`: top-two Thompson.
std::unique_ptr<Selector> MakeThompson(std::uint64_t seed, bool top_two, int arms);
// Thompson sampling whose arms borrow up to `neighbour_weight` pulls' worth of evidence from their
// neighbours among `arms` (twins counted by `twin_weight`).
std::unique_ptr<Selector> MakeNeighbourThompson(std::uint64_t seed, const Arms& arms, double twin_weight,
                                                double neighbour_weight);

}  // namespace pushgrasp
