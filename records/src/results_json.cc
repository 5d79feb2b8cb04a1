// The commands' JSON, shared by the CLI (apps/cmd_*.cc) and the Python module (python/).
#include "pushgrasp/records/results_json.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pushgrasp/records/grid_args.h"  // Printf
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {

namespace {

// mean, q05, median, q95 (null if NaN); beyond kExactMeasureSamples successes also what the quantiles
// come from: `quantiles_from` of the measure's `values` (docs/plan.md, "Graded measures").
nlohmann::ordered_json SummaryJson(const MeasureSummary& s) {
  const auto number = [](double v) { return std::isnan(v) ? nlohmann::ordered_json() : nlohmann::ordered_json(v); };
  nlohmann::ordered_json json = {{"mean", number(s.mean)}, {"q05", number(s.q05)}, {"median", number(s.median)},
                                 {"q95", number(s.q95)}};
  if (s.Subsampled()) json["quantiles_from"] = s.quantiles_from, json["values"] = s.count;
  return json;
}

}  // namespace

// Per measure over the successful samples; measures with no value left out.
nlohmann::ordered_json MeasuresJson(const QualityResult& q) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (Measure m : kAllMeasures)
    if (const MeasureSummary& s = q.measure(m); s.count > 0) json[std::string(ToString(m))] = SummaryJson(s);
  return json;
}

namespace {

constexpr double kDegree = std::numbers::pi / 180;

nlohmann::ordered_json OutcomesJson(const QualityResult& r) {
  nlohmann::ordered_json outcomes;
  for (Outcome o : kAllOutcomes) outcomes[std::string(ToString(o))] = r.count(o);
  return outcomes;
}

// Beside a quality (lift.h): `tip_pinches`, the force_closure samples pinched on a jaw tip with the
// centre of mass outside the jaws, so that a user sees them without mass properties (beside the
// outcomes, which partition the samples, not among them); with mass properties also the share of
// samples held when lifted.
void AddLift(const QualityResult& q, nlohmann::ordered_json* json) {
  (*json)["tip_pinches"] = q.tip_pinches;
  if (!q.lift_known) return;
  (*json)["lift_quality"] = q.lift_quality;
  (*json)["lift_ci_low"] = q.lift_ci_low;
  (*json)["lift_ci_high"] = q.lift_ci_high;
  (*json)["lift_successes"] = q.lift_successes;
}

nlohmann::ordered_json GraspJson(const Candidate& c) {
  return {{"center", {c.center.x(), c.center.y()}}, {"angle_deg", c.angle_deg}, {"opening", c.opening}};
}

// A tied grasp's breaking scale (plan.h): `failing` null if it never failed up to the search's top.
nlohmann::ordered_json BreakingScaleJson(const BreakingScale& b) {
  return {{"scale", b.scale},
          {"failing_scale", std::isinf(b.failing) ? nlohmann::ordered_json() : nlohmann::ordered_json(b.failing)},
          {"evaluations", b.evaluations},
          {"samples", b.samples}};
}

nlohmann::ordered_json ValidatedJson(const ValidatedGrasp& g) {
  nlohmann::ordered_json json = {{"id", g.candidate.id},
                                 {"grasp", GraspJson(g.candidate)},
                                 {"quality", g.validation.mean},
                                 {"ci_low", g.validation.ci_low},
                                 {"ci_high", g.validation.ci_high},
                                 {"successes", g.validation.successes},
                                 {"samples", g.validation.samples},
                                 {"measures", MeasuresJson(g.validation)}};
  AddLift(g.validation, &json);
  if (g.robustness.samples > 0) {
    json["robustness"] = {{"quality", g.robustness.mean},     {"ci_low", g.robustness.ci_low},
                          {"ci_high", g.robustness.ci_high}, {"successes", g.robustness.successes},
                          {"samples", g.robustness.samples}};
    AddLift(g.robustness, &json["robustness"]);
  }
  if (g.breaking.measured()) json["breaking_scale"] = BreakingScaleJson(g.breaking);
  return json;
}

// The grasp as a robot executes it (docs/plan.md, "Executing the plan"): in the part frame, the
// gripper's centre and closing axis; jaw 1 sits at centre − opening/2 along the axis and pushes along
// +axis, then jaw 2 closes along −axis.
nlohmann::ordered_json RobotJson(const ValidatedGrasp& g) {
  const Candidate& c = g.candidate;
  const double a = c.angle_deg * std::numbers::pi / 180;
  const Vec2 axis(std::cos(a), std::sin(a));
  const Vec2 jaw1 = c.center - 0.5 * c.opening * axis, jaw2 = c.center + 0.5 * c.opening * axis;
  const QualityResult& q = g.validation;
  const auto summary = [&](Measure m) {
    const MeasureSummary& s = q.measure(m);
    return s.count == 0 ? nlohmann::ordered_json() : SummaryJson(s);
  };
  return {{"frame", "part"},
          {"center", {c.center.x(), c.center.y()}},
          {"closing_axis_deg", c.angle_deg},
          {"opening", c.opening},
          {"pushing_jaw", 1},
          {"jaw1_face_start", {jaw1.x(), jaw1.y()}},
          {"jaw2_face_start", {jaw2.x(), jaw2.y()}},
          {"push_direction", {axis.x(), axis.y()}},
          {"push_stroke", summary(Measure::kPushStroke)},
          {"final_part_pose_in_gripper",
           {{"centroid_x", summary(Measure::kFinalX)}, {"centroid_y", summary(Measure::kFinalY)},
            {"turn_deg", summary(Measure::kFinalThetaDeg)}}},
          {"final_jaw_separation", summary(Measure::kJawSeparation)},
          {"com_offset_from_grip_line", summary(Measure::kComOffset)}};
}

// The scenario as it ran: every setting after the file and its --set overrides.
nlohmann::ordered_json CellJson(const SweepCell& cell, double diameter, bool outcomes, const SweepBeyondPose& beyond) {
  nlohmann::ordered_json json = {{"position_std", cell.position_std},
                                 {"position_std_over_d", cell.position_std / diameter},
                                 {"orientation_std_deg", cell.orientation_std_deg},
                                 {"along_axis_std", cell.along_axis_std},
                                 {"quality", cell.result.quality},
                                 {"ci_low", cell.result.ci_low},
                                 {"ci_high", cell.result.ci_high},
                                 {"mean", cell.result.mean},
                                 {"pdf_weighted", cell.result.pdf_weighted},
                                 {"samples", cell.result.samples}};
  if (cell.result.lift_known) AddLift(cell.result, &json);
  if (beyond.shape) json["shape_tolerance"] = ShapeTolerance(cell.uncertainty);
  if (beyond.friction) json["friction_range"] = {cell.uncertainty.friction_low, cell.uncertainty.friction_high};
  if (outcomes) {
    json["outcomes"] = OutcomesJson(cell.result);
    json["tip_pinches"] = cell.result.tip_pinches;
  }
  return json;
}

nlohmann::ordered_json LevelGraspJson(const Candidate& c) {
  return {{"id", c.id}, {"center", {c.center.x(), c.center.y()}}, {"angle_deg", c.angle_deg}, {"opening", c.opening}};
}

nlohmann::ordered_json LevelQualityJson(const QualityResult& q) {
  nlohmann::ordered_json json = {{"quality", q.mean}, {"ci_low", q.ci_low}, {"ci_high", q.ci_high},
                                 {"successes", q.successes}, {"samples", q.samples}};
  AddLift(q, &json);
  return json;
}

}  // namespace

double ShapeTolerance(const Uncertainty& u) { return u.shape_std > 0 ? u.shape_std : u.shape_bound; }

nlohmann::ordered_json SweepJson(const Scenario& scenario, const QualityOptions& options,
                                 const SimulationOptions& simulation, const std::vector<double>& positions,
                                 const std::vector<double>& orientations, const std::vector<double>& along,
                                 const std::vector<double>& targets, const std::vector<SweepCell>& cells,
                                 const QualityGridResult& grid, const SweepBeyondPose& beyond) {
  const double d = scenario.part.diameter;
  std::size_t lo = 0, hi = 0;  // the first lowest and highest cells
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].result.quality < cells[lo].result.quality) lo = k;
    if (cells[k].result.quality > cells[hi].result.quality) hi = k;
  }
  const std::string estimator(ToString(options.estimator));
  const Grasp& g = scenario.grasp;
  nlohmann::ordered_json json;
  json["scenario"] = scenario.path;
  json["part"] = scenario.part.name;
  json["units"] = scenario.units;
  json["diameter"] = d;
  json["grasp"] = {
      {"center", {g.center.x(), g.center.y()}}, {"angle_deg", g.angle / kDegree}, {"opening", g.opening}};
  json["along_axis_std"] = scenario.uncertainty.along_axis_std;
  json["isotropic"] = scenario.uncertainty.isotropic;
  json["along_axis_stds"] = along;
  if (beyond.shape) json["shape_tolerances"] = beyond.shape_tolerances;
  if (beyond.friction) json["friction_ranges"] = beyond.friction_ranges;
  json["targets"] = targets;
  json["samples_per_cell"] = options.samples;
  json["seed"] = options.seed;
  json["sampler"] = std::string(ToString(options.sampler));
  json["estimator"] = estimator;
  json["accuracy"] = std::string(ToString(simulation.accuracy));
  json["engine"] = std::string(ToString(EngineInUse(simulation)));
  std::int64_t fallbacks = 0;
  for (const SweepCell& c : cells) fallbacks += c.result.fallbacks;
  json["fallbacks"] = fallbacks;
  json["friction_tolerance"] = simulation.friction_tolerance;
  json["positions"] = positions;
  json["orientations_deg"] = orientations;
  json["cells"] = nlohmann::ordered_json::array();
  for (const SweepCell& c : cells) json["cells"].push_back(CellJson(c, d, true, beyond));
  json["min"] = CellJson(cells[lo], d, false, beyond);
  json["max"] = CellJson(cells[hi], d, false, beyond);
  json["samples"] = grid.samples;
  json["threads"] = grid.threads;
  json["processes"] = grid.processes;
  json["seconds"] = grid.seconds;
  json["samples_per_second"] = grid.samples_per_second;
  return json;
}

namespace {

nlohmann::ordered_json PointJson(const Vec2& p) { return {p.x(), p.y()}; }
nlohmann::ordered_json PolygonJson(const Polygon& polygon) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Vec2& v : polygon) list.push_back(PointJson(v));
  return list;
}

// A declared key's value as its scenario file writes it (evaluator/fields.h): a choice by its name,
// an unset optional as null, a range as [low, high].
template <typename T>
nlohmann::ordered_json FieldJson(const FieldSpec& spec, const T& field) {
  if constexpr (kIsAccessor<T>) {
    return FieldJson(spec, field.get());
  } else if constexpr (std::is_same_v<T, bool>) {
    if (spec.kind == FieldKind::kChoice) return spec.choices()[field ? 0 : 1];  // true is the first name
    return field;
  } else if constexpr (std::is_enum_v<T>) {
    return std::string(ToString(field));
  } else if constexpr (std::is_same_v<T, std::optional<double>>) {
    return field ? nlohmann::ordered_json(*field) : nlohmann::ordered_json(nullptr);
  } else if constexpr (std::is_same_v<T, std::optional<Range>>) {
    return field ? nlohmann::ordered_json({field->low, field->high}) : nlohmann::ordered_json(nullptr);
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return PointJson(field);
  } else {
    return field;
  }
}

// Every declared key of `options` into `json`, "friction.range" as `friction: {range: ...}`.
template <typename Options>
void AddFields(const Options& options, nlohmann::ordered_json* json) {
  VisitConfigKeys(options, [json](const FieldSpec& spec, const auto& field) {
    if (spec.record == FieldRecord::kInputOnly) return;
    const std::string key(spec.key);
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) (*json)[key] = FieldJson(spec, field);
    else (*json)[key.substr(0, dot)][key.substr(dot + 1)] = FieldJson(spec, field);
  });
}

}  // namespace

nlohmann::ordered_json EffectiveJson(const Scenario& sc) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  AddFields(sc, &json);
  const Part& part = sc.part;
  nlohmann::ordered_json holes = nlohmann::ordered_json::array();
  for (const Polygon& hole : part.holes) holes.push_back(PolygonJson(hole));
  // The part as its vertices and holes (a drawing's too, flattened); the rest derived (PartKeys()).
  json["part"] = {{"name", part.name},          {"vertices", PolygonJson(part.outline)}, {"holes", holes},
                  {"outline", PolygonJson(part.outline)}, {"centroid", PointJson(part.centroid)},
                  {"mean_radius", part.mean_radius}, {"diameter", part.diameter}};
  AddFields(part.mass_properties, &json["part"]);
  VisitSections(sc, [&](const char* name, const auto& options) {
    if (std::string_view(name) == "grasp" && !sc.grasp_given) return;  // a plan's scenario has none
    AddFields(options, &json[name]);
  });
  // What ran: the reference accuracy is always Box2D's (EngineInUse), as plan.json always said.
  json["simulation"]["engine"] = std::string(ToString(EngineInUse(sc.simulation)));
  json["refine"]["enabled"] = sc.plan.refine_enabled;  // derived: plan.refine
  json["seed"] = sc.evaluation.seed;                   // derived: evaluation.seed
  return json;
}

nlohmann::ordered_json EffectiveJson(const Scenario& scenario, const PlanOptions& o) {
  Scenario ran = scenario;  // with the plan's own options, after its flags
  ran.planner = o.rank;
  ran.refine = o.refine;
  ran.plan = o;
  ran.plan.rank = {};
  ran.plan.refine = {};
  ran.evaluation.seed = o.seed;
  return EffectiveJson(ran);
}

void AddCollisionOutline(const Scene& scene, nlohmann::ordered_json* json) {
  const double tolerance = scene.options().collision_tolerance;
  if (!(tolerance > 0)) return;
  (*json)["collision_outline"] = {{"tolerance", tolerance},
                                  {"vertices", scene.collision_outline().size()},
                                  {"outline_vertices", scene.part().outline.size()},
                                  {"pieces", scene.part().pieces.size()},
                                  {"max_deviation", scene.collision_deviation()}};
}

std::string CollisionOutlineNote(const Scene& scene, const std::string& units) {
  const double tolerance = scene.options().collision_tolerance;
  if (!(tolerance > 0)) return "";
  return Printf("pushgrasp: the jaws touch the outline simplified within %g diameters (%g %s): %zu of its %zu "
                "vertices, %zu convex pieces, at most %.3g %s from the outline\n",
                tolerance, tolerance * scene.part().diameter, units.c_str(), scene.collision_outline().size(),
                scene.part().outline.size(), scene.part().pieces.size(), scene.collision_deviation(), units.c_str());
}

nlohmann::ordered_json SimulationJson(const SimulationResult& result) {
  nlohmann::ordered_json json;
  json["outcome"] = std::string(ToString(result.outcome));
  json["success"] = result.outcome == Outcome::kForceClosure;
  json["phases"] = nlohmann::ordered_json::array();
  for (const PhaseRecord& phase : result.phases) {
    json["phases"].push_back({{"name", phase.name},
                              {"part_pose",
                               {{"x", phase.part_pose.x},
                                {"y", phase.part_pose.y},
                                {"theta_deg", phase.part_pose.theta / kDegree}}},
                              {"jaw1_x", phase.jaw1_x},
                              {"jaw2_x", phase.jaw2_x}});
  }
  json["contacts"] = nlohmann::ordered_json::array();
  for (const Contact& contact : result.contacts) {
    json["contacts"].push_back({{"jaw", contact.jaw},
                                {"point", {contact.point.x(), contact.point.y()}},
                                {"normal", {contact.normal.x(), contact.normal.y()}},
                                {"on", contact.tip ? "tip" : "face"}});
  }
  json["jaw_separation"] = result.jaw_separation;
  json["steps"] = result.steps;
  json["engine"] = std::string(ToString(result.engine));
  json["fallbacks"] = result.fell_back ? 1 : 0;
  return json;
}

nlohmann::ordered_json EvaluationJson(const QualityResult& r, const QualityOptions& options,
                              const SimulationOptions& simulation, const Uncertainty& u) {
  nlohmann::ordered_json json;
  json["quality"] = r.quality;
  json["ci_low"] = r.ci_low;
  json["ci_high"] = r.ci_high;
  json["mean"] = r.mean;
  json["pdf_weighted"] = r.pdf_weighted;
  json["effective_samples"] = r.effective_samples;
  json["samples"] = r.samples;
  json["successes"] = r.successes;
  AddLift(r, &json);
  if (r.lift_known) json["success"] = std::string(ToString(simulation.success.value_or(Success::kLift)));
  json["outcomes"] = OutcomesJson(r);
  json["measures"] = MeasuresJson(r);  // over the successful samples
  json["estimator"] = std::string(ToString(options.estimator));
  json["sampler"] = std::string(ToString(options.sampler));
  json["seed"] = options.seed;
  json["accuracy"] = std::string(ToString(simulation.accuracy));
  json["engine"] = std::string(ToString(EngineInUse(simulation)));
  json["fallbacks"] = r.fallbacks;
  json["friction_tolerance"] = simulation.friction_tolerance;
  json["uncertainty"] = {{"position_std", u.position_std},
                         {"orientation_std_deg", u.orientation_std / kDegree},
                         {"along_axis_std", u.AlongAxisStd()},
                         {"isotropic", u.isotropic}};
  if (u.VariesFriction() || u.VariesBody()) {  // only then: pose-only output stays as it was
    if (u.friction_uniform) json["uncertainty"]["friction"] = {{"range", {u.friction_low, u.friction_high}}};
    if (u.friction_std > 0) json["uncertainty"]["friction"] = {{"std", u.friction_std}};
    if (u.shape_std > 0) json["uncertainty"]["shape_tolerance"] = {{"std", u.shape_std}};
    if (u.shape_bound > 0) json["uncertainty"]["shape_tolerance"] = {{"bound", u.shape_bound}};
    if (u.com_offset_std > 0) json["uncertainty"]["com_offset"] = {{"std", u.com_offset_std}};
    json["shape_redraws"] = r.variation.shape_redraws;
    json["shape_rejected"] = r.variation.shape_rejected;
    json["repartitioned"] = r.variation.repartitioned;
  }
  // Timing last: the keys that differ between otherwise identical runs.
  json["threads"] = r.threads;
  json["processes"] = r.processes;
  json["seconds"] = r.seconds;
  json["samples_per_second"] = r.samples_per_second;
  return json;
}

nlohmann::ordered_json RobustnessJson(double factor, const QualityResult& robust) {
  nlohmann::ordered_json json = {{"factor", factor},          {"quality", robust.mean},
                                 {"ci_low", robust.ci_low},   {"ci_high", robust.ci_high},
                                 {"successes", robust.successes}, {"samples", robust.samples}};
  AddLift(robust, &json);
  return json;
}

nlohmann::ordered_json CandidatesJson(const Scenario& scenario, const CandidateOptions& options, const CandidateSet& set) {
  nlohmann::ordered_json json;
  json["part"] = scenario.part.name;
  json["units"] = scenario.units;
  json["settings"] = {{"angle_step_deg", options.angle_step_deg},
                      {"offsets", options.offsets},
                      {"clearance", set.clearance},
                      {"lateral_margin", options.lateral_margin},
                      {"max_opening", scenario.gripper.max_opening}};
  json["symmetries"] = set.symmetries;
  json["generated"] = set.generated;
  json["kept"] = set.kept();
  nlohmann::ordered_json filtered;
  for (FilterReason reason : kAllFilterReasons) filtered[std::string(ToString(reason))] = set.count(reason);
  json["filtered"] = filtered;
  json["candidates"] = nlohmann::ordered_json::array();
  for (const Candidate& c : set.candidates)
    json["candidates"].push_back({{"id", c.id},
                                  {"center", {c.center.x(), c.center.y()}},
                                  {"angle_deg", c.angle_deg},
                                  {"opening", c.opening},
                                  {"source", std::string(ToString(c.source))}});
  return json;
}

nlohmann::ordered_json RankJson(const RankSummary& summary, const PlannerOptions& options,
                                const std::vector<Candidate>& candidates, const RankChoice& choice,
                                const PlanOptions& tie, const SimulationOptions& simulation) {
  const auto chosen_arm = [&] { return choice.grasps[choice.chosen].rank.arm; };
  nlohmann::ordered_json json;
  json["policy"] = std::string(ToString(options.policy));
  json["seed"] = options.seed;
  json["budget"] = options.budget;
  json["batch"] = options.batch;
  json["certify"] = StopsOnCertificate(options);
  json["recommend"] = options.recommend_lower_bound ? "lower_bound" : "mean";
  if (options.policy == Policy::kNeighbourThompson) {
    json["neighbour_weight"] = options.neighbour_weight;
    json["twin_weight"] = options.twin_weight;
  }
  json["epsilon"] = options.epsilon;
  json["delta"] = options.delta;
  json["candidates"] = candidates.size();
  json["recommended"] = candidates[chosen_arm()].id;
  json["samples"] = summary.samples;
  json["batches"] = summary.batches;
  json["stop_reason"] = std::string(ToString(summary.stop_reason));
  json["certified"] = summary.certified;
  std::int64_t choice_fallbacks = 0;  // the choice's samples handed to Box2D
  for (const ValidatedGrasp& g : choice.grasps) choice_fallbacks += g.validation.fallbacks + g.robustness.fallbacks;
  json["engine"] = std::string(ToString(EngineInUse(simulation)));
  json["fallbacks"] = summary.fallbacks + choice_fallbacks;  // over every sample: the ranking's and the choice's
  // The measured arms (the recommendation and those tied with it) on the ranking's first errors.
  const auto measured = [&](int arm) {
    return std::find_if(choice.grasps.begin(), choice.grasps.end(),
                        [&](const ValidatedGrasp& g) { return g.rank.arm == arm; });
  };
  std::vector<std::string> tied;
  for (const ValidatedGrasp& g : choice.grasps) tied.push_back(g.candidate.id);
  json["choice"] = {{"tie_break", std::string(ToString(RankingTieBreak(tie.tie_break)))},  // the rule applied
                    {"bandit_recommended", candidates[summary.recommended].id},
                    {"tied", tied},
                    {"decided_by", choice.decided_by.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(choice.decided_by)},
                    {"robustness_factor", tie.robustness_factor},
                    {"samples", choice.samples},
                    {"fallbacks", choice_fallbacks}};
  json["measures"] = MeasuresJson(measured(chosen_arm())->validation);
  json["ranking"] = nlohmann::ordered_json::array();
  for (const ArmSummary& a : summary.ranking) {
    nlohmann::ordered_json row = {{"id", candidates[a.arm].id}, {"pulls", a.pulls},    {"successes", a.successes},
                                  {"mean", a.mean},             {"ci_low", a.ci_low}, {"ci_high", a.ci_high}};
    if (a.pruned_at >= 0) row["pruned_at"] = a.pruned_at;
    if (const auto g = measured(a.arm); g != choice.grasps.end()) {
      row["measures"] = MeasuresJson(g->validation);
      AddLift(g->validation, &row);
      if (g->robustness.samples > 0) row["robustness"] = g->robustness.mean;
    }
    json["ranking"].push_back(row);
  }
  // Timing last: the keys that differ between otherwise identical runs.
  json["threads"] = summary.threads;
  json["processes"] = summary.processes;
  json["seconds"] = summary.seconds;
  return json;
}

nlohmann::ordered_json PlanJson(const Scenario& scenario, const PlanOptions& options, const PlanResult& r,
                                int candidates, const std::string& source, const std::string& command_line,
                                const std::string& version) {
  nlohmann::ordered_json json;
  json["scenario"] = scenario.path;
  json["version"] = version;
  json["command_line"] = command_line;
  json["part"] = scenario.part.name;
  json["units"] = scenario.units;
  json["seed"] = options.seed;
  json["candidates"] = candidates;
  json["candidates_from"] = source;
  nlohmann::ordered_json best = ValidatedJson(r.best);
  best["refined"] = r.best_is_refined;
  best["robot"] = RobotJson(r.best);
  json["best"] = best;
  json["choice"] = {{"tie_break", std::string(ToString(options.tie_break))},
                    {"tied", r.tied},
                    {"decided_by", r.decided_by.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.decided_by)},
                    {"robustness_factor", options.robustness_factor}};
  if (options.tie_break == TieBreak::kBreakingScale) {
    json["choice"]["target"] = options.target;
    json["choice"]["breaking_samples"] = options.breaking_samples;
    // Each tied grasp's breaking scale, in the order of `tied` (empty if nothing tied).
    nlohmann::ordered_json scales = nlohmann::ordered_json::array();
    const auto add = [&](const ValidatedGrasp& g) {
      if (!g.breaking.measured()) return;
      for (const auto& s : scales)
        if (s["id"] == g.candidate.id) return;
      nlohmann::ordered_json row = {{"id", g.candidate.id}};
      row.update(BreakingScaleJson(g.breaking));
      scales.push_back(row);
    };
    for (const std::string& id : r.tied) {
      for (const ValidatedGrasp* g : {&r.best, &r.recommended, &r.refined})
        if (g->candidate.id == id) add(*g);
      for (const ValidatedGrasp& g : r.top)
        if (g.candidate.id == id) add(g);
    }
    json["choice"]["breaking_scales"] = scales;
  }
  nlohmann::ordered_json recommended = ValidatedJson(r.recommended);
  recommended["rank_mean"] = r.recommended.rank.mean;
  recommended["pulls"] = r.recommended.rank.pulls;
  json["recommended"] = recommended;
  nlohmann::ordered_json refinement;
  refinement["ran"] = r.refinement_ran;
  if (r.refinement_ran) {
    const RefineResult& f = r.refinement;
    refinement["algorithm"] = options.refine.algorithm;
    refinement["evaluations"] = f.evaluations;
    refinement["samples_per_evaluation"] = options.refine.samples;
    refinement["stop"] = f.stop;
    refinement["start_objective"] = f.start_objective;
    refinement["best_objective"] = f.best_objective;
    refinement["bounds"] = {{"angle_deg", {f.bounds.angle_deg.low, f.bounds.angle_deg.high}},
                            {"lateral", {f.bounds.lateral.low, f.bounds.lateral.high}},
                            {"clearance", {f.bounds.clearance.low, f.bounds.clearance.high}}};
    refinement["grasp"] = ValidatedJson(r.refined);
    refinement["won"] = r.refined_won;
  }
  json["refinement"] = refinement;
  json["ranking"] = {{"policy", std::string(ToString(options.rank.policy))},
                     {"stop_reason", std::string(ToString(r.ranking.stop_reason))},
                     {"certified", r.ranking.certified}};
  json["top"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.top.size(); ++i) {
    nlohmann::ordered_json row = ValidatedJson(r.top[i]);
    row["rank"] = i + 1;
    row["pulls"] = r.top[i].rank.pulls;
    row["rank_successes"] = r.top[i].rank.successes;
    row["rank_mean"] = r.top[i].rank.mean;
    json["top"].push_back(row);
  }
  nlohmann::ordered_json samples, fallbacks, seconds;
  for (const StageRecord& s : r.stages) {
    samples[s.name] = s.samples;
    fallbacks[s.name] = s.fallbacks;
    seconds[s.name] = s.seconds;
  }
  samples["total"] = r.samples;
  fallbacks["total"] = r.fallbacks;
  seconds["total"] = r.seconds;
  json["samples"] = samples;
  json["engine"] = std::string(ToString(EngineInUse(scenario.simulation)));
  json["fallbacks"] = fallbacks;
  json["effective"] = EffectiveJson(scenario, options);
  // Timing last: the keys that differ between otherwise identical runs.
  json["processes"] = r.ranking.processes;
  json["threads"] = r.ranking.threads;
  json["seconds"] = seconds;
  return json;
}

std::vector<AccuracyLevel> GridLevels(const Uncertainty& base, const std::vector<double>& positions,
                                      const std::vector<double>& orientations_deg) {
  std::vector<AccuracyLevel> levels;
  for (double p : positions)
    for (double o : orientations_deg) {
      Uncertainty u = base;
      u.position_std = p;
      u.orientation_std = o * kDegree;
      levels.push_back({Printf("p%g_o%g", p, o), u, 0});
    }
  return levels;
}

std::vector<AccuracyLevel> SensorLevels(const Uncertainty& base, const SensorsFile& sensors) {
  std::vector<AccuracyLevel> levels;
  for (const SensorOption& s : sensors.sensors) {
    Uncertainty u = base;
    u.position_std = s.position_std;
    u.orientation_std = s.orientation_std_deg * kDegree;
    if (s.along_axis_std) u.along_axis_std = *s.along_axis_std, u.isotropic = false;
    levels.push_back({s.name, u, s.sensing_time_s});
  }
  return levels;
}

Candidate FixedGrasp(const std::string& field, const std::string& given, const Scenario& scenario,
                     const std::vector<Candidate>& candidates) {
  if (given == "config") {
    const Grasp& g = scenario.grasp;
    return Candidate{"config", g.center, g.angle / kDegree, g.opening, CandidateSource::kUser};
  }
  for (const Candidate& c : candidates)
    if (c.id == given) return c;
  throw InputError(field + " " + given + ": no candidate has this id; give a candidate id (e.g. " +
                   candidates.front().id + ") or config (the scenario's grasp section)");
}

void RequireScalable(const std::string& field, const Scenario& scenario, ScaleAxis axis) {
  const Uncertainty& base = scenario.uncertainty;
  const Uncertainty doubled = ScaleUncertainty(base, 2, axis);
  if (doubled.position_std == base.position_std && doubled.orientation_std == base.orientation_std &&
      doubled.AlongAxisStd() == base.AlongAxisStd())
    throw InputError(field + " " + std::string(ToString(axis)) + ": " + scenario.path +
                     ": the configured uncertainty is 0 along it, so scaling it changes nothing; set uncertainty.*");
}

double TimePerPick(const TradeoffSetup& setup, const LevelResult& level, const QualityResult& q) {
  // The success the study maximises: with mass properties a pick must also survive the lift.
  return ExpectedTimePerPick(q.chosen_rate(), level.level.sensing_time_s, setup.pick_time_s, setup.retry_time_s);
}

std::vector<std::size_t> LevelsByTimePerPick(const TradeoffSetup& setup, const TradeoffResult& result) {
  std::vector<std::size_t> order(result.levels.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  if (!setup.Grid()) {
    const auto time = [&](std::size_t k) { return TimePerPick(setup, result.levels[k], result.levels[k].quality); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return time(a) < time(b); });
  }
  return order;
}

nlohmann::ordered_json TradeoffJson(const Scenario& scenario, const TradeoffOptions& options,
                                    const TradeoffSetup& setup, const TradeoffResult& result) {
  const std::vector<TargetAnswer>& targets = result.targets;
  const bool throughput = !setup.Grid();
  nlohmann::ordered_json json;
  json["scenario"] = scenario.path;
  json["part"] = scenario.part.name;
  json["units"] = scenario.units;
  json["diameter"] = scenario.part.diameter;
  json["seed"] = options.seed;
  json["candidates"] = setup.candidates;
  json["candidates_from"] = setup.candidates_from;
  json["budget_per_level"] = options.rank.budget;  // the cap: each level ranks until certified
  json["ranking"] = {{"stop", "certified"}, {"epsilon", options.rank.epsilon}, {"delta", options.rank.delta},
                     {"cap", options.rank.budget}};
  json["validation_samples"] = options.validation_samples;
  json["refine"] = options.refine_enabled;
  json["isotropic"] = scenario.uncertainty.isotropic;
  json["levels_from"] = setup.Grid() ? "grid" : setup.sensors;
  if (setup.Grid()) {
    json["positions"] = setup.positions;
    json["orientations_deg"] = setup.orientations_deg;
  }
  json["fixed"] = LevelGraspJson(result.fixed);
  json["fixed"]["from"] = setup.fixed_given ? "--grasp" : "the most accurate level's best";
  json["fixed"]["found_at"] = result.fixed_found_at;
  json["levels"] = nlohmann::ordered_json::array();
  for (const LevelResult& l : result.levels) {
    nlohmann::ordered_json row = {{"name", l.level.name},
                                  {"position_std", l.level.uncertainty.position_std},
                                  {"orientation_std_deg", l.level.uncertainty.orientation_std / kDegree},
                                  {"along_axis_std", l.level.uncertainty.AlongAxisStd()},
                                  {"best", LevelGraspJson(l.best)},
                                  {"chosen_from", l.chosen_from}};
    row.update(LevelQualityJson(l.quality));
    row["fixed"] = LevelQualityJson(l.fixed);
    if (throughput) {
      row["sensing_time_s"] = l.level.sensing_time_s;
      row["time_per_pick_s"] = TimePerPick(setup, l, l.quality);
      row["fixed_time_per_pick_s"] = TimePerPick(setup, l, l.fixed);
    }
    row["found_at"] = l.found_at;
    row["ranking_samples"] = l.ranking_samples;
    row["certified"] = l.certified;
    row["validated"] = nlohmann::ordered_json::array();  // every grasp of the study, on the validation samples
    for (const LevelValidation& v : l.validated)
      row["validated"].push_back({{"id", v.grasp.id}, {"successes", v.successes}, {"samples", v.samples}});
    row["samples_simulated"] = l.samples;
    row["fallbacks"] = l.fallbacks;
    json["levels"].push_back(row);
  }
  if (throughput) {
    json["pick_time_s"] = setup.pick_time_s;
    json["retry_time_s"] = setup.retry_time_s;
    json["sensors_by_time_per_pick"] = nlohmann::ordered_json::array();
    for (std::size_t k : LevelsByTimePerPick(setup, result))
      json["sensors_by_time_per_pick"].push_back(result.levels[k].level.name);
  }
  json["targets"] = nlohmann::ordered_json::array();
  for (const TargetAnswer& t : targets) {
    nlohmann::ordered_json row = {{"target", t.target},
                                  {"axis", std::string(ToString(setup.target_axis))},
                                  {"reachable", t.answer.reachable},
                                  {"scale", t.answer.scale},
                                  {"failing_scale", std::isinf(t.answer.failing) ? nlohmann::ordered_json()
                                                                                  : nlohmann::ordered_json(t.answer.failing)},
                                  {"plans", t.answer.evaluations}};
    if (t.at) {
      const Uncertainty& u = t.at->level.uncertainty;
      row["position_std"] = u.position_std;
      row["orientation_std_deg"] = u.orientation_std / kDegree;
      row["along_axis_std"] = u.AlongAxisStd();
      row["best"] = LevelGraspJson(t.at->best);
      row.update(LevelQualityJson(t.at->quality));
    }
    row["fallbacks"] = t.fallbacks;
    row["seconds"] = t.seconds;
    json["targets"].push_back(row);
  }
  json["cross_validation"] = {{"grasps", result.cross.grasps},
                              {"levels_replaced", result.cross.replaced},
                              {"samples", result.cross.samples}};  // its time is in `seconds`
  json["samples"] = result.samples;
  json["engine"] = std::string(ToString(EngineInUse(scenario.simulation)));
  std::int64_t fallbacks = result.fallbacks;  // the levels' and the targets' queries'
  for (const TargetAnswer& t : targets) fallbacks += t.fallbacks;
  json["fallbacks"] = fallbacks;
  // Timing last: differs between otherwise identical runs. The levels' plans and the cross-validation.
  json["seconds"] = result.seconds + result.cross.seconds;
  return json;
}

void WriteTradeoffCsv(std::ostream& csv, const TradeoffSetup& setup, const TradeoffResult& result) {
  const bool throughput = !setup.Grid();
  csv << "level,name,position_std,orientation_std_deg,along_axis_std,best_id,best_center_x,best_center_y,"
         "best_angle_deg,best_opening,quality,ci_low,ci_high,successes,samples,chosen_from,fixed_id,"
         "fixed_quality,fixed_ci_low,fixed_ci_high,sensing_time_s,time_per_pick_s,fixed_time_per_pick_s,"
         "found_at,ranking_samples,certified\n";
  for (std::size_t k = 0; k < result.levels.size(); ++k) {
    const LevelResult& l = result.levels[k];
    const Uncertainty& u = l.level.uncertainty;
    const Candidate& b = l.best;
    csv << k << ',' << l.level.name << ',' << Number(u.position_std) << ',' << Number(u.orientation_std / kDegree)
        << ',' << Number(u.AlongAxisStd()) << ',' << b.id << ',' << Number(b.center.x()) << ',' << Number(b.center.y())
        << ',' << Number(b.angle_deg) << ',' << Number(b.opening) << ',' << Number(l.quality.mean) << ','
        << Number(l.quality.ci_low) << ',' << Number(l.quality.ci_high) << ',' << l.quality.successes << ','
        << l.quality.samples << ',' << l.chosen_from << ',' << result.fixed.id << ',' << Number(l.fixed.mean) << ','
        << Number(l.fixed.ci_low) << ',' << Number(l.fixed.ci_high) << ',' << Number(l.level.sensing_time_s) << ','
        << (throughput ? Number(TimePerPick(setup, l, l.quality)) : "") << ','
        << (throughput ? Number(TimePerPick(setup, l, l.fixed)) : "") << ',' << l.found_at << ','
        << l.ranking_samples << ',' << (l.certified ? "true" : "false") << '\n';
  }
}

std::string TradeoffSummary(const Scenario& scenario, const TradeoffSetup& setup, const TradeoffResult& result) {
  const bool throughput = !setup.Grid();
  const std::string& units = scenario.units;
  std::string text = Printf("tradeoff %s: %zu levels (%s), %d candidates, fixed grasp %s\n", scenario.path.c_str(),
                            result.levels.size(), setup.Grid() ? "grid" : setup.sensors.c_str(), setup.candidates,
                            result.fixed.id.c_str());
  text += Printf("%-16s %10s %8s %9s %-7s %-16s %24s %24s%s\n", "level", "pos_std", "ori_deg", "along_std", "best",
                 "found at", "quality [95%]", "fixed [95%]", throughput ? "  time/pick s" : "");
  for (std::size_t k : LevelsByTimePerPick(setup, result)) {
    const LevelResult& l = result.levels[k];
    const Uncertainty& u = l.level.uncertainty;
    text += Printf("%-16s %10.4g %8.4g %9.4g %-7s %-16s %8.4f [%.4f, %.4f] %8.4f [%.4f, %.4f]", l.level.name.c_str(),
                   u.position_std, u.orientation_std / kDegree, u.AlongAxisStd(), l.best.id.c_str(),
                   l.found_at.c_str(), l.quality.mean, l.quality.ci_low, l.quality.ci_high, l.fixed.mean,
                   l.fixed.ci_low, l.fixed.ci_high);
    if (throughput) text += Printf("  %11.4g", TimePerPick(setup, l, l.quality));
    text += "\n";
  }
  for (const TargetAnswer& inv : result.targets) {
    if (!inv.at) {
      text += Printf("target %g: not reached at any scale down to %g of the configured uncertainty (%d plans)\n",
                     inv.target, ScaleQuery{}.smallest, inv.answer.evaluations);
      continue;
    }
    const Uncertainty& u = inv.at->level.uncertainty;
    const Candidate& b = inv.at->best;
    text += Printf("target %g: largest scale %.4g along %s (fails at %s): position std %.4g %s, orientation std %.4g "
                   "deg, along-axis std %.4g %s; grasp %s center (%.6g, %.6g) angle %.6g deg opening %.6g, quality "
                   "%.4f [%.4f, %.4f] (%d plans, %.1f s)\n",
                   inv.target, inv.answer.scale, std::string(ToString(setup.target_axis)).c_str(),
                   std::isinf(inv.answer.failing) ? "no scale searched" : Printf("%.4g", inv.answer.failing).c_str(),
                   u.position_std, units.c_str(), u.orientation_std / kDegree, u.AlongAxisStd(), units.c_str(),
                   b.id.c_str(), b.center.x(), b.center.y(), b.angle_deg, b.opening, inv.at->quality.mean,
                   inv.at->quality.ci_low, inv.at->quality.ci_high, inv.answer.evaluations, inv.seconds);
  }
  std::int64_t ranking = 0;
  int certified = 0;
  for (const LevelResult& l : result.levels) ranking += l.ranking_samples, certified += l.certified;
  text += Printf("ranking: %d of %zu levels certified within %g (delta %g) before the cap of %lld pulls; %lld pulls\n",
                 certified, result.levels.size(), setup.epsilon, setup.delta, static_cast<long long>(setup.cap),
                 static_cast<long long>(ranking));
  text += Printf("cross-validation: %d grasps at every level, %d levels' own winners beaten, %lld samples, %.2f s\n",
                 result.cross.grasps, result.cross.replaced, static_cast<long long>(result.cross.samples),
                 result.cross.seconds);
  text += Printf("time  %.2f s for the levels, %lld samples\n", result.seconds, static_cast<long long>(result.samples));
  return text;
}

}  // namespace pushgrasp
