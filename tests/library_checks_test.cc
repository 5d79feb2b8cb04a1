// The library refuses, with the field named in InputError::field(), every bad value that the command
// line refuses: a program calling it directly gets the same checks as a scenario file.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

// The field of the InputError that `call` throws ("" if it throws none or another exception).
std::string FieldOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(e.field()), std::string::npos) << "the message names the field: " << e.what();
    return e.field();
  }
  return "";
}

const Part kSquare = MakePart("square", testing::SquarePolygon());

std::string SceneField(const Gripper& gripper, const SimulationOptions& options = {}) {
  return FieldOf([&] { const Scene scene(kSquare, gripper, options); });
}

TEST(LibraryChecks, SceneRefusesWhatTheCliRefuses) {
  EXPECT_EQ(SceneField(Gripper{}), "");
  EXPECT_EQ(SceneField({.friction = -0.5}), "gripper.friction");
  EXPECT_EQ(SceneField({.friction = NAN}), "gripper.friction");
  EXPECT_EQ(SceneField({.jaw_length = -60}), "gripper.jaw_length");
  EXPECT_EQ(SceneField({.jaw_thickness = 0}), "gripper.jaw_thickness");
  EXPECT_EQ(SceneField({.max_opening = INFINITY}), "gripper.max_opening");
  EXPECT_EQ(SceneField({.jaw_thickness = 1, .tip_radius = 1}), "gripper.tip_radius");
  EXPECT_EQ(SceneField({.tip_radius = -1}), "gripper.tip_radius");
  // In range for the checks above, beyond what Box2D resolves for a part 70 across.
  EXPECT_EQ(SceneField({.jaw_length = 1e6}), "gripper.jaw_length");
  EXPECT_EQ(SceneField({}, {.step_scale = 0}), "simulation.step_scale");
  EXPECT_EQ(SceneField({}, {.max_steps = 0}), "simulation.max_steps");
  EXPECT_EQ(SceneField({}, {.stall_fraction = 1}), "simulation.stall_fraction");
  EXPECT_EQ(SceneField({}, {.window_scale = -1}), "simulation.window_scale");
}

TEST(LibraryChecks, EvaluateQualityRefusesBadGraspsOptionsAndContext) {
  const Scene scene(kSquare, Gripper{});
  const Grasp good{kSquare.centroid, 0, 80};
  const auto field = [&](Grasp grasp, QualityOptions options, Uncertainty u = {1, 0.05, 1},
                         ExecutionContext context = {.threads = 1}) {
    options.samples = std::min<std::int64_t>(options.samples, 8);
    return FieldOf([&] { EvaluateQuality(scene, grasp, u, options, context); });
  };
  EXPECT_EQ(field(good, {}), "");
  EXPECT_EQ(field({kSquare.centroid, 0, 250}, {}), "grasp.opening");  // above max_opening 200
  EXPECT_EQ(field({kSquare.centroid, 0, 0}, {}), "grasp.opening");
  EXPECT_EQ(field({{NAN, 0}, 0, 80}, {}), "grasp.center");
  EXPECT_EQ(field({kSquare.centroid, INFINITY, 80}, {}), "grasp.angle_deg");
  EXPECT_EQ(field(good, {}, {1, 0.05, 1}, {.threads = -1}), "threads");
}

}  // namespace
}  // namespace pushgrasp
