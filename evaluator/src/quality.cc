// Monte Carlo quality: fixed-size blocks of samples dealt to the processes (processes.h), each
// evaluating its blocks in a oneTBB arena, one Simulator and one PoseSampler per thread; the block
// tallies gathered and merged in block order.
#include "pushgrasp/evaluator/quality.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/lift.h"
#include "pushgrasp/evaluator/processes.h"

namespace pushgrasp {
namespace {

// Samples per task. Fixed — never derived from the thread count — so that the floating-point sums,
// merged block by block in order, are the same for any number of threads.
constexpr std::int64_t kBlockSize = 64;
// Blocks per parallel pass. Block tallies (and sample records, if asked for) are buffered for one
// pass only, so memory stays flat in the number of samples.
constexpr std::int64_t kPassBlocks = 512;

std::string Format(const char* format, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

// "2 threads", or "3 processes x 2 threads".
std::string Workers(int processes, int threads) {
  const std::string per_process = Format("%d threads", threads);
  return processes > 1 ? Format("%d processes x ", processes) + per_process : per_process;
}

// What each thread keeps across samples and blocks.
struct Worker {
  Worker(const Scene& scene, const Uncertainty& uncertainty, const QualityOptions& options)
      : simulator(scene), sampler(uncertainty, options.sampler, options.seed, options.stream),
        variations(scene.part(), scene.gripper().friction, uncertainty, options.seed, options.stream) {}
  Simulator simulator;
  PoseSampler sampler;
  VariationSampler variations;
  int cell = -1;  // whose uncertainty the sampler holds
};

// The samples of every cell cut into fixed blocks of kBlockSize, cell-major: block b is cell
// b / blocks_per_cell's samples from First(b) on.
struct BlockLayout {
  BlockLayout(std::int64_t samples, std::size_t cells)
      : samples(samples),
        blocks_per_cell(samples / kBlockSize + (samples % kBlockSize != 0)),  // no n + 63: n may be near the maximum
        blocks(blocks_per_cell * static_cast<std::int64_t>(cells)) {}
  int Cell(std::int64_t block) const { return static_cast<int>(block / blocks_per_cell); }
  std::int64_t First(std::int64_t block) const { return (block % blocks_per_cell) * kBlockSize; }
  std::int64_t Size(std::int64_t block) const { return std::min(kBlockSize, samples - First(block)); }

  std::int64_t samples;  // per cell
  std::int64_t blocks_per_cell;
  std::int64_t blocks;  // in all
};

// Which process evaluates which block of a pass. Dealt in block order, each block to the process with
// the fewest samples so far (ties to the lower index): a plain round robin would give one process
// every cell's short last block. Depends only on the sizes and the process count, so every process
// computes the same deal.
struct BlockDeal {
  std::vector<std::vector<std::int64_t>> blocks;  // per process, its blocks in order
  std::vector<std::int64_t> owner, slot;          // per block of the pass: its process, its place there
  std::int64_t most = 0;                          // the longest share
};

BlockDeal DealBlocks(std::int64_t pass, std::int64_t pass_blocks, const BlockLayout& layout) {
  const int count = processes::Count();
  BlockDeal deal;
  deal.blocks.resize(count);
  std::vector<std::int64_t> load(count, 0);
  for (std::int64_t b = 0; b < pass_blocks; ++b) {
    const int p = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    load[p] += layout.Size(pass + b);
    deal.owner.push_back(p);
    deal.slot.push_back(static_cast<std::int64_t>(deal.blocks[p].size()));
    deal.blocks[p].push_back(pass + b);
    deal.most = std::max(deal.most, static_cast<std::int64_t>(deal.blocks[p].size()));
  }
  return deal;
}

// The worker threads of one call: `threads` (0: every core) in an arena of their own.
struct ThreadArena {
  explicit ThreadArena(int requested)
      : threads(requested > 0 ? requested : tbb::info::default_concurrency()),
        // An arena wider than the machine is capped by the global limit unless it is raised.
        wider(threads > tbb::info::default_concurrency()
                  ? std::optional<tbb::global_control>(std::in_place, tbb::global_control::max_allowed_parallelism,
                                                       threads)
                  : std::nullopt),
        arena(threads) {}
  int threads;
  std::optional<tbb::global_control> wider;
  tbb::task_arena arena;
};

// One process's share of a pass: its blocks' results in its deal's order, padded to the longest share
// so that every process sends the same size.
struct PassShare {
  std::vector<QualityTally> tallies;
  std::vector<SampleRecord> records;   // kBlockSize per block, if kept
  std::vector<MeasureValues> measures;  // kBlockSize per block, if measured
  bool cancelled = false;
};

// Every process's share of the pass, gathered (the records to the root only). Throws Cancelled on every
// process if any was cancelled, so that all stop at the same pass and no collective is left waiting.
PassShare GatherPass(const PassShare& mine, bool keep_records, bool measures) {
  const std::vector<char> stops = processes::AllGather(std::vector<char>{mine.cancelled ? char{1} : char{0}});
  if (std::find(stops.begin(), stops.end(), 1) != stops.end()) throw Cancelled();
  PassShare all;
  all.tallies = processes::AllGather(mine.tallies);
  if (keep_records) all.records = processes::GatherToRoot(mine.records);
  if (measures) all.measures = processes::AllGather(mine.measures);
  return all;
}

// What every process must agree on (threads aside: each process may use its own).
std::uint64_t JobFingerprint(const Scene& scene, const Grasp& grasp, const std::vector<Uncertainty>& cells,
                             const QualityOptions& options) {
  using processes::Fingerprint;
  std::uint64_t h = processes::kFingerprintStart;
  for (const Vec2& v : scene.part().outline) h = Fingerprint(Fingerprint(h, v.x()), v.y());
  const Gripper& g = scene.gripper();
  const SimulationOptions& s = scene.options();
  for (double v : {g.jaw_length, g.jaw_thickness, g.max_opening, g.friction, g.tip_radius, s.step_scale,
                   s.settle_travel, s.settle_rotation_deg, s.settle_slide, s.stall_travel, s.stall_fraction,
                   s.stick_margin, s.window_scale, s.friction_tolerance, s.collision_tolerance})
    h = Fingerprint(h, v);
  h = Fingerprint(Fingerprint(h, s.accuracy), s.max_steps);
  h = Fingerprint(h, s.engine);
  const MassProperties& m = scene.part().mass_properties;
  for (double v : {g.grip_force, m.thickness, m.density, m.mass, m.metres_per_unit}) h = Fingerprint(h, v);
  h = Fingerprint(h, s.success.has_value() ? static_cast<int>(*s.success) + 1 : 0);
  for (double v : {grasp.center.x(), grasp.center.y(), grasp.angle, grasp.opening}) h = Fingerprint(h, v);
  for (const Uncertainty& u : cells)
    for (double v : {u.position_std, u.orientation_std, u.AlongAxisStd(), u.friction_uniform ? 1.0 : 0.0,
                     u.friction_low, u.friction_high, u.friction_std, u.shape_std, u.shape_bound, u.com_offset_std})
      h = Fingerprint(h, v);
  h = Fingerprint(h, cells.size());
  h = Fingerprint(h, options.samples);
  h = Fingerprint(h, options.seed);
  h = Fingerprint(h, options.stream);
  h = Fingerprint(h, options.sampler);
  h = Fingerprint(h, options.estimator);
  h = Fingerprint(h, options.failure_limit);
  return Fingerprint(h, options.measures);
}

// The graded measures of a sample on its own body and friction.
MeasureValues MeasureVaried(const Scene& scene, const Grasp& grasp, const SimulationResult& detail,
                            const PartVariation& variation) {
  if (!variation.VariesBody() && !variation.VariesFriction())
    return MeasureGrasp(scene.part(), scene.gripper(), grasp, detail);
  Part part = scene.part();
  if (variation.VariesBody()) {
    part.centroid = variation.center_of_mass;
    part.mean_radius = variation.mean_radius;
  }
  Gripper gripper = scene.gripper();
  if (variation.VariesFriction()) gripper.friction = variation.friction;
  return MeasureGrasp(part, gripper, grasp, detail);
}

// Throws InputError for options, a context, a grasp or an uncertainty EvaluateQualityGrid cannot take,
// and (under MPI) if the processes were not given the same job.
void CheckGridJob(const Scene& scene, const Grasp& grasp, const std::vector<Uncertainty>& cells,
                  const QualityOptions& options, const ExecutionContext& context) {
  if (const FieldError error = options.Validate()) throw InputError(error.In("evaluation"));
  if (const FieldError error = context.Validate()) throw InputError(error);
  CheckGrasp(grasp, scene.gripper());
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (const std::string error = ValidateUncertainty(cells[c]); !error.empty())
      throw InputError("uncertainty " + std::to_string(c) + ": " + error);
  if (!cells.empty() && options.samples > kMaxSamples / static_cast<std::int64_t>(cells.size()))
    throw InputError("samples " + std::to_string(options.samples) + " in each of " + std::to_string(cells.size()) +
                     " cells: at most " + std::to_string(kMaxSamples) + " samples in all");
  processes::CheckSameJob(JobFingerprint(scene, grasp, cells, options), "evaluate");
}

// Samples first .. first + count − 1 of `cell` on `worker` (its samplers set to the cell): their tally,
// and, where given, each sample's record and measures. False if the context was cancelled meanwhile
// (the outputs are then incomplete).
bool SampleBlock(const Scene& scene, const Grasp& grasp, const QualityOptions& options,
                 const ExecutionContext& context, int cell, std::int64_t first, std::int64_t count, Worker* worker,
                 QualityTally* tally_out, SampleRecord* records, MeasureValues* measures_out) {
  QualityTally tally;
  SimulationResult detail;
  for (std::int64_t i = 0; i < count; ++i) {
    if (context.Cancelling()) return false;
    const std::uint64_t index = static_cast<std::uint64_t>(first + i);
    const PoseSample sample = worker->sampler.Draw(index);
    const PartVariation variation = worker->variations.Draw(index);
    const Outcome outcome = worker->simulator.Run(grasp, sample.error, &detail, &variation);  // the lift reads the contacts
    const SampleLift lift = CheckSample(scene, detail, variation);
    tally.Add(outcome, sample.weight);
    tally.tip_pinches += lift.tip_pinch;
    tally.lift_held += lift.held.value_or(false);
    tally.variation.Add(variation);
    if (worker->simulator.FellBack()) ++tally.fallbacks;
    const MeasureValues measures = options.measures ? MeasureVaried(scene, grasp, detail, variation) : kNoMeasures;
    if (measures_out) measures_out[i] = measures;
    if (records)
      records[i] = {cell,           index, sample, variation.friction, variation.com_offset.x(), variation.com_offset.y(),
                    variation.shape_draws, outcome, measures, lift.tip_pinch, lift.held ? int{*lift.held} : -1};
  }
  *tally_out = tally;
  return true;
}

}  // namespace

std::string_view ToString(Estimator estimator) {
  switch (estimator) {
    case Estimator::kMean: return "mean";
    case Estimator::kPdfWeighted: return "pdf_weighted";
  }
  return "?";
}

std::optional<Estimator> EstimatorFromString(std::string_view name) {
  for (Estimator e : {Estimator::kMean, Estimator::kPdfWeighted})
    if (ToString(e) == name) return e;
  return std::nullopt;
}

Interval WilsonInterval(double successes, double trials, double z) {
  if (!(trials > 0)) return {0, 1};
  const double p = successes / trials, z2 = z * z;
  const double denominator = 1 + z2 / trials;
  const double center = (p + z2 / (2 * trials)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials));
  // The ends are exactly 0 and 1 at p = 0 and 1; clamp the rounding there.
  return {successes <= 0 ? 0.0 : std::max(0.0, center - half),
          successes >= trials ? 1.0 : std::min(1.0, center + half)};
}

FieldError QualityOptions::Validate() const {
  if (samples < 1 || samples > kMaxSamples)
    return {"samples", "must be an integer from 1 to " + std::to_string(kMaxSamples) + ", got " + std::to_string(samples)};
  if (failure_limit < -1)
    return {"failure_limit", "must be -1 (none) or an integer >= 0, got " + std::to_string(failure_limit)};
  return {};
}

void QualityTally::Add(Outcome outcome, double weight) {
  ++counts[static_cast<int>(outcome)];
  weight_sum += weight;
  weight_sq_sum += weight * weight;
  if (outcome == Outcome::kForceClosure) weighted_successes += weight;
}

void QualityTally::Merge(const QualityTally& other) {
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += other.counts[i];
  weight_sum += other.weight_sum;
  weight_sq_sum += other.weight_sq_sum;
  weighted_successes += other.weighted_successes;
  variation.Merge(other.variation);
  fallbacks += other.fallbacks;
  tip_pinches += other.tip_pinches;
  lift_held += other.lift_held;
}

std::int64_t QualityTally::samples() const {
  std::int64_t n = 0;
  for (std::int64_t c : counts) n += c;
  return n;
}

QualityResult Summarize(const QualityTally& tally, Estimator estimator, bool lift_known) {
  QualityResult r;
  r.estimator = estimator;
  r.outcome_counts = tally.counts;
  r.variation = tally.variation;
  r.fallbacks = tally.fallbacks;
  r.tip_pinches = tally.tip_pinches;
  r.samples = tally.samples();
  r.successes = tally.successes();
  r.lift_known = lift_known;
  if (lift_known) r.lift_successes = tally.lift_held;
  if (r.samples == 0) return r;
  if (lift_known) {
    const Interval lift = WilsonInterval(static_cast<double>(r.lift_successes), static_cast<double>(r.samples));
    r.lift_quality = static_cast<double>(r.lift_successes) / static_cast<double>(r.samples);
    r.lift_ci_low = lift.low;
    r.lift_ci_high = lift.high;
  }
  const double n = static_cast<double>(r.samples);
  r.mean = static_cast<double>(r.successes) / n;
  r.pdf_weighted = tally.weighted_successes / tally.weight_sum;
  r.effective_samples = tally.weight_sum * tally.weight_sum / tally.weight_sq_sum;
  const Interval ci = estimator == Estimator::kMean
                          ? WilsonInterval(static_cast<double>(r.successes), n)
                          : WilsonInterval(r.pdf_weighted * r.effective_samples, r.effective_samples);
  r.quality = estimator == Estimator::kMean ? r.mean : r.pdf_weighted;
  r.ci_low = ci.low;
  r.ci_high = ci.high;
  return r;
}

std::string QualityResult::FullReport() const {
  std::string text = Format("quality      %.4f  (%s; 95%% interval [%.4f, %.4f])\n", quality,
                            std::string(ToString(estimator)).c_str(), ci_low, ci_high);
  text += Format("mean         %.4f  (%lld of %lld samples succeed)\n", mean,
                 static_cast<long long>(successes), static_cast<long long>(samples));
  text += Format("pdf_weighted %.4f  (effective samples %.1f)\n", pdf_weighted, effective_samples);
  text += "outcomes    ";
  for (Outcome o : kAllOutcomes)
    text += Format(" %s %lld", std::string(ToString(o)).c_str(), static_cast<long long>(count(o)));
  text += Format("\ntip pinches  %lld  (force closure on a jaw tip, centre of mass outside the jaws)",
                 static_cast<long long>(tip_pinches));
  if (lift_known)
    text += Format("\nlift         %.4f  (%lld held when lifted; 95%% interval [%.4f, %.4f])", lift_quality,
                   static_cast<long long>(lift_successes), lift_ci_low, lift_ci_high);
  text +=
      Format("\ntime         %.3f s on %s (%.0f samples/s)\n", seconds, Workers(processes, threads).c_str(),
             samples_per_second);
  return text;
}

std::string QualityResult::LiftReport() const {
  if (lift_known)
    return Format("lift quality %.4f, 95%% interval [%.4f, %.4f]: held in force closure and when lifted (%lld of "
                  "%lld samples; %lld tip pinches)",
                  lift_quality, lift_ci_low, lift_ci_high, static_cast<long long>(lift_successes),
                  static_cast<long long>(samples), static_cast<long long>(tip_pinches));
  if (tip_pinches == 0) return "";
  return Format("%lld of the %lld samples in force closure are tip pinches: held on a jaw tip with the centre of "
                "mass outside the jaws, they swing out when lifted (part.thickness with part.density or "
                "part.mass, and gripper.grip_force, check the lift)",
                static_cast<long long>(tip_pinches), static_cast<long long>(successes));
}

Uncertainty ScaledUncertainty(const Uncertainty& u, double factor) {
  Uncertainty scaled = u;  // the pose's stds only; friction, shape and centre of mass as they are
  scaled.position_std *= factor;
  scaled.orientation_std *= factor;
  scaled.along_axis_std *= factor;
  return scaled;
}

QualityResult EvaluateQuality(const Scene& scene, const Grasp& grasp, const Uncertainty& uncertainty,
                              const QualityOptions& options, const ExecutionContext& context) {
  const QualityGridResult grid = EvaluateQualityGrid(scene, grasp, {uncertainty}, options, context);
  QualityResult result = grid.cells.front();
  result.threads = grid.threads;
  result.processes = grid.processes;
  result.seconds = grid.seconds;
  result.samples_per_second = grid.samples_per_second;
  return result;
}

QualityGridResult EvaluateQualityGrid(const Scene& scene, const Grasp& grasp,
                                      const std::vector<Uncertainty>& cells, const QualityOptions& options,
                                      const ExecutionContext& context) {
  CheckGridJob(scene, grasp, cells, options, context);
  const auto start = std::chrono::steady_clock::now();
  ThreadArena workers_arena(context.threads);
  const BlockLayout layout(options.samples, cells.size());
  const std::int64_t total_samples = options.samples * static_cast<std::int64_t>(cells.size());
  // The root's sink decides: only the root receives the records.
  const bool keep_records = processes::BroadcastFromRoot<char>(options.sample_sink ? 1 : 0) != 0;
  const bool root = processes::IsRoot();

  tbb::enumerable_thread_specific<std::unique_ptr<Worker>> workers;
  std::vector<QualityTally> cell_tallies(cells.size());
  // Per cell, the successful samples' measures (bounded: MeasureAccumulator), fed in sample order.
  std::vector<MeasureAccumulator> cell_measures(cells.size(), MeasureAccumulator(options.seed, options.stream));
  std::int64_t done_before_pass = 0;  // by every process
  const std::thread::id caller = std::this_thread::get_id();  // the only thread that reports progress
  const bool report = context.progress && root;
  // A failure limit (of the success the cells count) is checked after every block; a pass of a block
  // per worker keeps what runs past a cell's stop small. Only what is merged counts, so the results
  // do not depend on the pass size.
  const Success success = SuccessIn(scene);
  const bool limited = options.failure_limit >= 0;
  const std::int64_t pass_size =
      limited ? std::int64_t{processes::BroadcastFromRoot(workers_arena.threads)} * processes::Count() : kPassBlocks;
  std::vector<char> stopped(cells.size(), 0);  // per cell: past its failure limit

  for (std::int64_t pass = 0; pass < layout.blocks; pass += pass_size) {
    if (std::all_of(stopped.begin(), stopped.end(), [](char c) { return c != 0; })) break;
    const std::int64_t pass_blocks = std::min(pass_size, layout.blocks - pass);
    const BlockDeal deal = DealBlocks(pass, pass_blocks, layout);
    const std::vector<std::int64_t>& mine = deal.blocks[processes::Index()];
    std::int64_t my_samples = 0;
    for (std::int64_t block : mine) my_samples += layout.Size(block);
    std::int64_t pass_samples = 0;
    for (std::int64_t b = 0; b < pass_blocks; ++b) pass_samples += layout.Size(pass + b);

    PassShare share;
    share.tallies.resize(deal.most);
    share.records.resize(keep_records ? deal.most * kBlockSize : 0);
    share.measures.assign(options.measures ? deal.most * kBlockSize : 0, kNoMeasures);
    std::atomic<std::int64_t> my_done{0};
    std::atomic<bool> cancelled{false};
    const auto run_block = [&](std::int64_t slot) {
      const std::int64_t block = mine[slot];
      const int cell = layout.Cell(block);
      if (stopped[cell]) return;
      std::unique_ptr<Worker>& worker = workers.local();
      if (!worker) worker = std::make_unique<Worker>(scene, cells[cell], options);
      if (worker->cell != cell) {
        worker->sampler.SetUncertainty(cells[cell]);
        worker->variations.SetUncertainty(cells[cell]);
        worker->cell = cell;
      }
      if (!SampleBlock(scene, grasp, options, context, cell, layout.First(block), layout.Size(block), worker.get(),
                       &share.tallies[slot], keep_records ? &share.records[slot * kBlockSize] : nullptr,
                       options.measures ? &share.measures[slot * kBlockSize] : nullptr)) {
        cancelled = true;
        return;
      }
      const std::int64_t now = my_done.fetch_add(layout.Size(block)) + layout.Size(block);
      // The root sees only its own share: scale it to the pass (exact with one process).
      if (report && std::this_thread::get_id() == caller)
        context.progress("evaluate", done_before_pass + now * pass_samples / my_samples, total_samples);
    };
    workers_arena.arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::int64_t>(0, static_cast<std::int64_t>(mine.size()), 1),
          [&](const tbb::blocked_range<std::int64_t>& range) {
            for (std::int64_t slot = range.begin(); slot != range.end(); ++slot) run_block(slot);
          },
          tbb::simple_partitioner());
    });
    share.cancelled = cancelled;
    const PassShare all = GatherPass(share, keep_records, options.measures);
    // In block order: the same floating-point sums whatever process and thread ran which block.
    for (std::int64_t b = 0; b < pass_blocks; ++b) {
      const std::int64_t block = pass + b;
      const int cell = layout.Cell(block);
      if (stopped[cell]) continue;
      const std::int64_t at = deal.owner[b] * deal.most + deal.slot[b];  // in the gathered arrays
      QualityTally& tally = cell_tallies[cell];
      tally.Merge(all.tallies[at]);
      stopped[cell] = limited && tally.failures(success) > options.failure_limit;
      if (options.measures)
        for (std::int64_t i = 0; i < layout.Size(block); ++i)
          cell_measures[cell].Add(static_cast<std::uint64_t>(layout.First(block) + i), all.measures[at * kBlockSize + i]);
      if (keep_records && root)
        for (std::int64_t i = 0; i < layout.Size(block); ++i) options.sample_sink(all.records[at * kBlockSize + i]);
    }
    done_before_pass += pass_samples;
    if (report) context.progress("evaluate", done_before_pass, total_samples);
  }
  std::int64_t evaluated = 0;
  for (const QualityTally& tally : cell_tallies) evaluated += tally.samples();

  QualityGridResult result;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    result.cells.push_back(Summarize(cell_tallies[c], options.estimator, LiftKnown(scene.part())));
    result.cells.back().success = success;
    if (options.measures) result.cells.back().measures = cell_measures[c].Summarize();
  }
  result.samples = evaluated;
  result.threads = workers_arena.arena.max_concurrency();
  result.processes = processes::Count();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.samples_per_second = result.seconds > 0 ? static_cast<double>(evaluated) / result.seconds : 0;
  return result;
}

}  // namespace pushgrasp
