// NLopt refinement of one candidate (refine.h): bounds from the neighbours, the fixed-error objective,
// and the NLopt run with its failures turned into clear errors.
#include "pushgrasp/planner/refine.h"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "box_maximizer.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/stop_condition.h"

namespace pushgrasp {
namespace {

struct AlgorithmName {
  const char* name;
  nlopt::algorithm algorithm;
};
// Derivative-free only: the objective has no gradient.
constexpr std::array<AlgorithmName, 9> kAlgorithms = {{
    {"LN_SBPLX", nlopt::LN_SBPLX},
    {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
    {"LN_COBYLA", nlopt::LN_COBYLA},
    {"LN_BOBYQA", nlopt::LN_BOBYQA},
    {"LN_NEWUOA_BOUND", nlopt::LN_NEWUOA_BOUND},
    {"LN_PRAXIS", nlopt::LN_PRAXIS},
    {"GN_DIRECT", nlopt::GN_DIRECT},
    {"GN_DIRECT_L", nlopt::GN_DIRECT_L},
    {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
}};

std::string StopName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    default: return "nlopt_result_" + std::to_string(static_cast<int>(result));
  }
}

double NormalizeDeg(double deg) {
  double a = std::fmod(deg, 360.0);
  return a < 0 ? a + 360 : a;
}

// The nearest values below and above `x` among `values` (excluding x within `tolerance`), each side
// mirroring the other when it has none; `fallback` when neither has.
Range BetweenNeighbours(double x, const std::vector<double>& values, double tolerance, double fallback) {
  double below = -1, above = -1;  // distances, -1: none
  for (double v : values) {
    const double d = std::abs(v - x);
    if (d <= tolerance) continue;
    double& side = v < x ? below : above;
    if (side < 0 || d < side) side = d;
  }
  if (below < 0) below = above;
  if (above < 0) above = below;
  if (below < 0) below = above = fallback;
  return {x - below, x + above};
}

}  // namespace

std::string RefineAlgorithmNames() {
  std::string names;
  for (const AlgorithmName& a : kAlgorithms) names += (names.empty() ? "" : ", ") + std::string(a.name);
  return names;
}

std::vector<std::string> RefineAlgorithms() {
  std::vector<std::string> names;
  for (const AlgorithmName& a : kAlgorithms) names.emplace_back(a.name);
  return names;
}

bool IsRefineAlgorithm(const std::string& name) {
  return std::any_of(kAlgorithms.begin(), kAlgorithms.end(), [&](const AlgorithmName& a) { return name == a.name; });
}

FieldError RefineOptions::Validate() const { return CheckDeclaredRanges(*this); }

PlacementBounds NeighbourBounds(const Part& part, const Gripper& gripper, const Candidate& start,
                                const std::vector<Candidate>& candidates) {
  const GraspPlacement p = PlacementOf(part, start);
  constexpr double kSameAngleDeg = 1e-6;
  // Angles unwrapped to within 180° of the start's, so that neighbours across 0° count.
  std::vector<double> angles, laterals;
  for (const Candidate& c : candidates) {
    const double d = NormalizeDeg(c.angle_deg - p.angle_deg + 180) - 180;
    angles.push_back(p.angle_deg + d);
    if (std::abs(d) <= kSameAngleDeg) laterals.push_back(PlacementOf(part, c).lateral);
  }
  PlacementBounds b;
  b.angle_deg = BetweenNeighbours(p.angle_deg, angles, kSameAngleDeg, 15);
  b.lateral = BetweenNeighbours(p.lateral, laterals, 1e-9 * part.diameter, 0.25 * part.diameter);
  const Vec2 u = Direction(p.angle_deg * std::acos(-1.0) / 180);
  const double room = gripper.max_opening - Width(part.hull, u);  // the largest clearance that fits
  b.clearance = {std::min(0.5 * p.clearance, p.clearance), std::max(room, p.clearance)};
  return b;
}

std::string MaximizeInBox(const std::string& algorithm, const BoxProblem& problem,
                          const std::function<double(const std::vector<double>&)>& f) {
  const auto name = std::find_if(kAlgorithms.begin(), kAlgorithms.end(),
                                 [&](const AlgorithmName& a) { return algorithm == a.name; });
  if (name == kAlgorithms.end())
    throw InputError(FieldError{"algorithm", "must be one of " + RefineAlgorithmNames() + ", got " + algorithm});
  // The objective must not throw through NLopt's C code: keep the exception, stop, rethrow.
  // The time limit is checked here, not by NLopt's maxtime: the root's clock decides for every process,
  // so that under MPI all of them stop after the same evaluation (processes.h).
  struct Context {
    const std::function<double(const std::vector<double>&)>* f;
    std::exception_ptr error;
    nlopt::opt* opt;
    StopCondition out_of_time_if;
    bool out_of_time = false;
  };
  Context context{&f, nullptr, nullptr, StopCondition::Time({problem.time_limit})};
  std::string stop;
  try {
    nlopt::opt opt(name->algorithm, static_cast<unsigned>(problem.start.size()));
    context.opt = &opt;
    opt.set_lower_bounds(problem.low);
    opt.set_upper_bounds(problem.high);
    opt.set_initial_step(problem.initial_step);
    opt.set_xtol_abs(problem.xtol);
    opt.set_maxeval(problem.max_evaluations);
    nlopt::srand(problem.seed);  // for the algorithms with randomness: the same run every time
    opt.set_max_objective(
        [](const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
          auto* c = static_cast<Context*>(data);
          try {
            c->out_of_time = c->out_of_time_if.Check().has_value();
            if (c->out_of_time) {
              c->opt->force_stop();
              return -HUGE_VAL;
            }
            return (*c->f)(x);
          } catch (...) {
            c->error = std::current_exception();
            c->opt->force_stop();
            return 0.0;
          }
        },
        &context);
    std::vector<double> x = problem.start;
    double value = 0;
    stop = StopName(opt.optimize(x, value));
  } catch (const nlopt::roundoff_limited&) {
    stop = "roundoff_limited";  // benign: the best point so far stands
  } catch (const nlopt::forced_stop&) {
    if (context.out_of_time) stop = "maxtime_reached";
    else if (!context.error) throw std::runtime_error("refinement: NLopt " + algorithm + " stopped unexpectedly");
  } catch (const std::exception& e) {
    if (!context.error) throw std::runtime_error("refinement: NLopt " + algorithm + " failed: " + e.what());
  }
  if (context.error) std::rethrow_exception(context.error);  // f's own exception, as it was
  return stop;
}

RefineObjective::RefineObjective(const Scene& scene, const Uncertainty& uncertainty, const RefineOptions& options,
                                 const ExecutionContext& context)
    : scene_(scene),
      uncertainty_(uncertainty),
      epsilon_tie_break_(options.epsilon_tie_break),
      context_{context.threads, nullptr, context.cancel} {
  quality_.samples = options.samples;
  quality_.seed = options.seed;
  quality_.stream = kRefinementStream;
  quality_.sample_sink = options.sample_sink;
  quality_.measures = options.epsilon_tie_break;
}

double RefineObjective::operator()(const Candidate& grasp) const {
  const QualityResult q = EvaluateQuality(scene_, grasp.ToGrasp(), uncertainty_, quality_, context_);
  fallbacks_ += q.fallbacks;
  const double epsilon = q.measure(Measure::kEpsilon).mean;
  if (!epsilon_tie_break_ || q.chosen_successes() == 0 || !(epsilon > 0)) return q.chosen_rate();
  return q.chosen_rate() + epsilon / (1 + epsilon) / static_cast<double>(q.samples);  // below one success's worth
}

RefineResult Refine(const Scene& scene, const Uncertainty& uncertainty, const Candidate& start,
                    const std::vector<Candidate>& candidates, const RefineOptions& options,
                    const ExecutionContext& context) {
  if (const FieldError error = options.Validate()) throw InputError(error.In("refine"));
  if (const FieldError error = context.Validate()) throw InputError(error);
  const auto started = std::chrono::steady_clock::now();
  const Part& part = scene.part();
  RefineResult result;
  result.start = start;
  result.start_placement = PlacementOf(part, start);
  PlacementBounds bounds = NeighbourBounds(part, scene.gripper(), start, candidates);
  if (options.angle_deg_bounds) bounds.angle_deg = *options.angle_deg_bounds;
  if (options.lateral_bounds) bounds.lateral = *options.lateral_bounds;
  if (options.clearance_bounds) bounds.clearance = *options.clearance_bounds;
  result.bounds = bounds;

  // The moving parameters: x[k] = value of parameter k.
  struct Parameter {
    const char* name;
    double GraspPlacement::*field;
    Range range;
  };
  std::vector<Parameter> moving;
  const std::array<std::pair<bool, Parameter>, 3> all = {{
      {options.angle, {"angle_deg", &GraspPlacement::angle_deg, bounds.angle_deg}},
      {options.lateral, {"lateral", &GraspPlacement::lateral, bounds.lateral}},
      {options.clearance, {"clearance", &GraspPlacement::clearance, bounds.clearance}},
  }};
  for (const auto& [on, parameter] : all) {
    if (!on) continue;
    const double x = result.start_placement.*parameter.field;
    if (!parameter.range.Contains(x)) {
      std::ostringstream out;
      out << "[" << parameter.range.low << ", " << parameter.range.high << "] must contain the start's "
          << parameter.name << " " << x;
      throw InputError(FieldError{std::string(parameter.name) + "_bounds", out.str(), "refine"});
    }
    if (parameter.range.width() > 0) moving.push_back(parameter);  // a point range fixes it
  }

  const RefineObjective objective(scene, uncertainty, options, context);
  const auto place = [&](const std::vector<double>& x) {
    GraspPlacement p = result.start_placement;
    for (std::size_t k = 0; k < moving.size(); ++k) p.*moving[k].field = x[k];
    Candidate c = PlaceGrasp(part, scene.gripper(), p);
    c.angle_deg = NormalizeDeg(c.angle_deg);  // bounds may reach across 0°
    c.id = start.id + "r";
    return c;
  };
  result.best = start;
  result.best_placement = result.start_placement;
  result.start_objective = result.best_objective = objective(start);
  result.evaluations = 1;
  result.samples = options.samples;
  if (context.progress) context.progress("refine", 1, options.max_evaluations);
  if (moving.empty() || options.max_evaluations == 1) {
    result.stop = moving.empty() ? "nothing_to_move" : "maxeval_reached";
    result.fallbacks = objective.fallbacks();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
  }

  BoxProblem problem;
  for (const Parameter& p : moving) {
    problem.low.push_back(p.range.low);
    problem.high.push_back(p.range.high);
    problem.initial_step.push_back(0.25 * p.range.width());
    problem.xtol.push_back(options.xtol * p.range.width());
    problem.start.push_back(result.start_placement.*p.field);
  }
  problem.max_evaluations = options.max_evaluations - 1;  // the start was one
  problem.time_limit = options.time_limit;
  problem.seed = options.seed;
  result.stop = MaximizeInBox(options.algorithm, problem, [&](const std::vector<double>& x) {
    const Candidate c = place(x);
    const double value = objective(c);
    ++result.evaluations;
    result.samples += options.samples;
    if (value > result.best_objective) {  // strictly better: ties keep the earlier grasp
      result.best_objective = value;
      result.best = c;
      result.best_placement = PlacementOf(part, c);
    }
    if (context.progress) context.progress("refine", result.evaluations, options.max_evaluations);
    return value;
  });
  result.fallbacks = objective.fallbacks();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace pushgrasp
