// The policies' batch choice. Within a batch the counts stay those of its start; the index policies
// count the batch's earlier picks as pulls already taken (without a reward), so that a batch spreads
// over the contenders instead of repeating one arm — and the batch depends only on the counts.
#include "policies.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/streams.h"
#include "pushgrasp/planner/posterior.h"

namespace pushgrasp {

double BanditState::PosteriorMean(int k) const {
  return BetaPosterior::From(static_cast<double>(successes[k]), static_cast<double>(pulls[k])).Mean();
}

BetaPosterior Selector::Posterior(const BanditState& s, int k) const {
  return BetaPosterior::From(static_cast<double>(s.successes[k]), static_cast<double>(s.pulls[k]));
}

double CertificateLevel(int arms, double pulls, double delta) {
  return std::log(arms * std::numbers::pi * std::numbers::pi * std::max(pulls, 1.0) * std::max(pulls, 1.0) /
                  (3 * delta));
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Round robin over the active arms, continuing where the last batch stopped.
class RoundRobin : public Selector {
 public:
  void Select(const BanditState& state, int n, tbb::task_arena&, std::vector<int>* picks) override {
    for (int i = 0; i < n; ++i) {
      while (!state.active[next_]) next_ = (next_ + 1) % state.size();
      picks->push_back(next_);
      next_ = (next_ + 1) % state.size();
    }
  }

 private:
  int next_ = 0;
};

// Picks the arm with the highest index, refreshing only the picked arm's index after each pick.
// Arms never pulled (counting pending picks) come first, in index order.
class IndexPolicy : public Selector {
 public:
  void Select(const BanditState& state, int n, tbb::task_arena&, std::vector<int>* picks) override {
    const int arms = state.size();
    pending_.assign(arms, 0);
    index_.resize(arms);
    for (int k = 0; k < arms; ++k) index_[k] = Index(state, k, 0);
    for (int i = 0; i < n; ++i) {
      int best = 0;
      for (int k = 1; k < arms; ++k)
        if (index_[k] > index_[best]) best = k;
      picks->push_back(best);
      index_[best] = Index(state, best, ++pending_[best]);
    }
  }

 protected:
  // The arm's index with `pending` picks not yet rewarded; +inf for an arm with no pull at all.
  virtual double Index(const BanditState& state, int k, std::int64_t pending) const = 0;

 private:
  std::vector<std::int64_t> pending_;
  std::vector<double> index_;
};

class Ucb1 : public IndexPolicy {
  double Index(const BanditState& s, int k, std::int64_t pending) const override {
    if (s.pulls[k] == 0) return pending == 0 ? kInfinity : -kInfinity;  // wait for its first reward
    const double n = static_cast<double>(s.pulls[k]);
    const double t = static_cast<double>(s.samples) + 1;
    return s.successes[k] / n + std::sqrt(2 * std::log(t) / (n + pending));
  }
};

// Bayes-UCB (Kaufmann, Cappé, Garivier 2012) with c = 0: the 1 − 1/t quantile. Pending picks add
// pseudo-counts at the posterior mean, which narrows the posterior without moving it.
class BayesUcb : public IndexPolicy {
  double Index(const BanditState& s, int k, std::int64_t pending) const override {
    if (s.pulls[k] == 0) return pending == 0 ? kInfinity : -kInfinity;  // wait for its first reward
    BetaPosterior p = BetaPosterior::From(static_cast<double>(s.successes[k]), static_cast<double>(s.pulls[k]));
    const double m = p.Mean();
    p.alpha += pending * m;
    p.beta += pending * (1 - m);
    const double t = static_cast<double>(s.samples) + 2;
    return p.Quantile(1 - 1 / t);
  }
};

// KL-LUCB (Kaufmann, Kalyanakrishnan 2013): pull the leader h and the rival l = argmax_{k != h} U_k,
// with U_k the KL upper bound at the certificate's level. Pending picks count in n_k.
class Lucb : public Selector {
 public:
  explicit Lucb(double delta) : delta_(delta) {}
  void Select(const BanditState& s, int n, tbb::task_arena&, std::vector<int>* picks) override {
    const int arms = s.size();
    std::vector<std::int64_t> pending(arms, 0);
    std::vector<double> upper(arms);
    const auto refresh = [&](int k) {
      const double pulls = static_cast<double>(s.pulls[k] + pending[k]);
      const double mean = s.pulls[k] > 0 ? static_cast<double>(s.successes[k]) / s.pulls[k] : 0.5;
      upper[k] = pulls == 0 ? kInfinity : KlUpperBound(mean, pulls, CertificateLevel(arms, pulls, delta_));
    };
    for (int k = 0; k < arms; ++k) refresh(k);
    bool leader_turn = true;  // alternate: the leader, then its rival
    for (int i = 0; i < n; ++i) {
      int k = -1;
      for (int j = 0; j < arms && k < 0; ++j)  // first every arm once, in index order
        if (s.pulls[j] + pending[j] == 0) k = j;
      if (k < 0) {
        if (leader_turn || arms == 1) {
          k = s.leader;
        } else {
          for (int j = 0; j < arms; ++j)
            if (j != s.leader && (k < 0 || upper[j] > upper[k])) k = j;
        }
        leader_turn = !leader_turn;
      }
      picks->push_back(k);
      ++pending[k];
      refresh(k);
    }
  }

 private:
  double delta_;
};

struct Neighbour {
  int arm;
  double weight;  // in (0, 1]: the share of its counts that is borrowed
};

// Each arm's neighbours and their weights exp(−d²/2) by the distance d of Arms::Coordinates, or
// twin_weight·exp(−d_t²/2) by the distance d_t to the other arm's twin (Arms::TwinCoordinates) if that
// is larger; those of at least kMinWeight (d < 3). No neighbours at all unless every arm has
// coordinates of one length; no twins unless every arm has twin coordinates of that length too.
std::vector<std::vector<Neighbour>> FindNeighbours(const Arms& arms, double twin_weight) {
  constexpr double kMinWeight = 0.01;
  const int count = arms.size();
  std::vector<std::vector<double>> at(count), twin(count);
  bool twins = twin_weight > 0;
  for (int k = 0; k < count; ++k) {
    at[k] = arms.Coordinates(k);
    if (at[k].empty() || at[k].size() != at[0].size()) return std::vector<std::vector<Neighbour>>(count);
    twin[k] = arms.TwinCoordinates(k);
    twins = twins && twin[k].size() == at[k].size();
  }
  const auto squared_distance = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d2 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
    return d2;
  };
  std::vector<std::vector<Neighbour>> neighbours(count);
  for (int k = 0; k < count; ++k)
    for (int j = 0; j < count; ++j) {
      if (j == k) continue;
      double w = std::exp(-squared_distance(at[k], at[j]) / 2);
      if (twins) w = std::max(w, twin_weight * std::exp(-squared_distance(at[k], twin[j]) / 2));
      if (w >= kMinWeight) neighbours[k].push_back({j, w});
    }
  return neighbours;
}

// Thompson sampling: pull i of a batch goes to the argmax of one draw from each arm's posterior, the
// draws keyed by (seed, batch, pull i, arm) so that they are the same on every run and thread count.
// Top-two (Russo 2016): with probability 1/2 (a keyed coin) the pull goes instead to the challenger,
// the argmax of fresh draws that differs from the first draw's; so the leader and its strongest rival
// share the pulls and no arm needs a pull of its own first. With neighbours (neighbour_thompson) each
// arm's posterior borrows their evidence (bandit.h), except in the draws of a keyed share
// kOwnDrawShare of the pulls, which use the arms' own posteriors: borrowed evidence can make a good arm
// among poor neighbours look poor for good, and these draws keep sampling it as plain Thompson would,
// so the policy still finds the best arm in the end (without them, 6 of 20 seeds on the triangle at
// 25 mm / 20° never reached a candidate within 0.02 of the best in 60,000 pulls).
class Thompson : public Selector {
 public:
  Thompson(std::uint64_t seed, bool top_two, std::vector<std::vector<Neighbour>> neighbours, double neighbour_weight)
      : seed_(seed), top_two_(top_two), neighbours_(std::move(neighbours)), neighbour_weight_(neighbour_weight) {}

  void Select(const BanditState& s, int n, tbb::task_arena& arena, std::vector<int>* picks) override {
    constexpr double kOwnDrawShare = 0.2;  // benchmarked: at 0.1 that triangle still had a seed unsolved; 0.5 slows
    constexpr int kRedraws = 64;  // challenger draws before settling for the first draw's runner-up
    const int arms = s.size();
    std::vector<BetaPosterior> borrowed(arms), own(arms);
    for (int k = 0; k < arms; ++k) borrowed[k] = Posterior(s, k), own[k] = Selector::Posterior(s, k);
    const bool borrows = neighbour_weight_ > 0 &&
                         std::any_of(neighbours_.begin(), neighbours_.end(), [](const auto& n) { return !n.empty(); });
    // Each posterior's arms by the upper bound of their draws, highest first: a pick draws them in this
    // order and stops at the first arm whose bound is below the best draw, since no arm after it can
    // win. The pick is the argmax over all arms, ties to the lower index, as if every arm were drawn.
    struct Order {
      std::vector<double> bound;
      std::vector<int> arms;
    };
    const auto order_of = [&](const std::vector<BetaPosterior>& posterior) {
      Order o{std::vector<double>(arms), std::vector<int>(arms)};
      for (int k = 0; k < arms; ++k) o.bound[k] = BetaDrawUpperBound(posterior[k].alpha, posterior[k].beta), o.arms[k] = k;
      std::stable_sort(o.arms.begin(), o.arms.end(), [&](int a, int b) { return o.bound[a] > o.bound[b]; });
      return o;
    };
    const Order borrowed_order = order_of(borrowed), own_order = borrows ? order_of(own) : Order{};
    // The argmax of draw `redraw` for pull i, skipping arm `skip`. Redraw r > 0 has its own stream.
    const auto argmax = [&](int i, int redraw, int skip) {
      const bool own_draw = borrows && CounterUniform(seed_, kThompsonOwnStream, static_cast<std::uint64_t>(s.batch),
                                                      static_cast<std::uint64_t>(i)) < kOwnDrawShare;
      const std::vector<BetaPosterior>& posterior = own_draw ? own : borrowed;
      const Order& order = own_draw ? own_order : borrowed_order;
      int best = -1;
      double best_draw = -1;
      for (const int k : order.arms) {
        if (order.bound[k] < best_draw) break;
        if (k == skip) continue;
        const std::uint64_t dimension = (static_cast<std::uint64_t>(i) * arms + k) * 2048;
        const double draw = DrawBeta(posterior[k].alpha, posterior[k].beta, seed_,
                                     kThompsonStream + (static_cast<std::uint64_t>(redraw) << 16),
                                     static_cast<std::uint64_t>(s.batch), dimension);
        if (draw > best_draw || (draw == best_draw && k < best)) best = k, best_draw = draw;
      }
      return best;
    };
    std::vector<int> chosen(n);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& range) {
        for (int i = range.begin(); i < range.end(); ++i) {
          const int leader = argmax(i, 0, -1);
          chosen[i] = leader;
          if (!top_two_ || arms == 1 ||
              CounterUniform(seed_, kThompsonCoinStream, static_cast<std::uint64_t>(s.batch), static_cast<std::uint64_t>(i)) < 0.5)
            continue;
          int challenger = leader;
          for (int r = 1; r <= kRedraws && challenger == leader; ++r) challenger = argmax(i, r, -1);
          chosen[i] = challenger != leader ? challenger : argmax(i, 0, leader);
        }
      });
    });
    picks->insert(picks->end(), chosen.begin(), chosen.end());
  }

  // Own counts plus the neighbours' weighted counts, scaled down to at most neighbour_weight pulls.
  BetaPosterior Posterior(const BanditState& s, int k) const override {
    BetaPosterior p = Selector::Posterior(s, k);
    double pulls = 0, successes = 0;
    for (const auto& [j, w] : neighbours_[k]) pulls += w * s.pulls[j], successes += w * s.successes[j];
    if (pulls == 0 || neighbour_weight_ == 0) return p;
    const double scale = std::min(neighbour_weight_, pulls) / pulls;
    p.alpha += scale * successes;
    p.beta += scale * (pulls - successes);
    return p;
  }

  void Dependents(int k, std::vector<int>* arms) const override {
    arms->push_back(k);
    for (const auto& [j, w] : neighbours_[k]) arms->push_back(j);
  }

 private:
  std::uint64_t seed_;
  bool top_two_;
  std::vector<std::vector<Neighbour>> neighbours_;  // per arm; all empty for plain Thompson
  double neighbour_weight_;
};

}  // namespace

std::unique_ptr<Selector> MakeRoundRobin() { return std::make_unique<RoundRobin>(); }
std::unique_ptr<Selector> MakeUcb1() { return std::make_unique<Ucb1>(); }
std::unique_ptr<Selector> MakeBayesUcb() { return std::make_unique<BayesUcb>(); }
std::unique_ptr<Selector> MakeLucb(double delta) { return std::make_unique<Lucb>(delta); }

std::unique_ptr<Selector> MakeThompson(std::uint64_t seed, bool top_two, int arms) {
  return std::make_unique<Thompson>(seed, top_two, std::vector<std::vector<Neighbour>>(arms), 0);
}
std::unique_ptr<Selector> MakeNeighbourThompson(std::uint64_t seed, const Arms& arms, double twin_weight,
                                                double neighbour_weight) {
  return std::make_unique<Thompson>(seed, false, FindNeighbours(arms, twin_weight), neighbour_weight);
}

}  // namespace pushgrasp
