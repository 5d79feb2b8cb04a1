// The event engine (issue 29, stages 1 to 3): the push solved in closed form (event_push.h); where
// jaw 2's first touch already holds the part, the grasp ends there, and where the squeeze from there
// jams its contacts, there (event_close.h); else the close is stepped in Box2D from where the squeeze
// handed it back (Box2dEngine::CloseFromSqueeze) or the push left the part (CloseFrom), and ended by
// the analytic static test. A sample whose push the solver does not handle exactly runs on Box2D
// from the start, and is counted (FellBack).
#include <cstdio>
#include <cstdlib>

#include "box2d_engine.h"
#include "event_close.h"
#include "event_push.h"
#include "simulation_engine.h"

namespace pushgrasp {
namespace {

// PUSHGRASP_FALLBACK_REASONS=1: every fallback's reason on stderr, one line each, every hand-over's
// before the push's end, and every grasp held at first touch or squeezed (bench/engine_bench.py
// tallies them); a diagnostic, so it is read from the environment, not a scenario key.
const bool kPrintReasons = [] {
  const char* v = std::getenv("PUSHGRASP_FALLBACK_REASONS");
  return v != nullptr && v[0] == '1';
}();

class EventEngine final : public SimulationEngine {
 public:
  explicit EventEngine(const Scene& scene) : box2d_(scene) {}

  Outcome Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail, const PartVariation* variation,
              bool record_steps) override {
    fell_back_ = false;
    PushProblem& problem = problem_;  // kept: its vectors' storage is reused sample to sample
    if (const std::optional<Outcome> decided = box2d_.Begin(grasp, error, variation, &problem, detail != nullptr && record_steps)) {
      if (detail) {
        *detail = SimulationResult{};
        detail->outcome = *decided;
        detail->engine = Engine::kEvents;
      }
      return *decided;
    }
    const PushEnd push = AnalyticPush(problem);
    fell_back_ = push.kind == PushEnd::Kind::kFallback;
    if (kPrintReasons && !push.reason.empty())
      std::fprintf(stderr, "pushgrasp %s: %s\n", fell_back_ ? "fallback" : "hand-over", push.reason.c_str());
    const std::optional<HeldGrasp> held =
        fell_back_ ? std::nullopt
                   : HeldAtFirstTouch(problem, push, box2d_.TouchTolerance(), box2d_.SettleCarry(grasp, push));
    if (kPrintReasons && held)
      std::fprintf(stderr, "pushgrasp %s\n",
                   !held->held             ? "hand-over: squeezed to what the squeeze does not follow"
                   : held->squeeze.empty() ? "held: at jaw 2's first touch"
                                           : "held: squeezed until its contacts jam");
    const Outcome outcome = fell_back_             ? box2d_.Run(grasp, error, detail, variation, record_steps)
                            : !held                ? box2d_.CloseFrom(grasp, push, detail, record_steps)
                            : held->held           ? box2d_.FinishHeld(grasp, push, *held, detail, record_steps)
                                                   : box2d_.CloseFromSqueeze(grasp, push, *held, detail, record_steps);
    if (detail) {
      detail->engine = Engine::kEvents;
      detail->fell_back = fell_back_;
    }
    return outcome;
  }
  bool FellBack() const override { return fell_back_; }

 private:
  Box2dEngine box2d_;
  PushProblem problem_;
  bool fell_back_ = false;
};

}  // namespace

std::unique_ptr<SimulationEngine> MakeEventEngine(const Scene& scene) { return std::make_unique<EventEngine>(scene); }

}  // namespace pushgrasp
