// Simulation of random valid scenes: a star-shaped polygon (always simple), a gripper, a grasp and a
// pose error from the bytes. Every run must end in an outcome (or InputError for a scene the
// simulator refuses); a Box2D assertion or a sanitizer report is a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"

namespace {
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  double Unit() { return (pos_ < size_ ? data_[pos_++] : 0) / 255.0; }  // [0, 1]
  // 10^(lo + (hi - lo)·u): scales over several decades.
  double LogScale(double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * Unit()); }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushgrasp;
  Bytes bytes(data, size);
  const int n = 3 + static_cast<int>(bytes.Unit() * 29);
  const double size_scale = bytes.LogScale(-3, 3);
  Polygon outline;
  for (int i = 0; i < n; ++i) {
    const double angle = 2 * std::numbers::pi * (i + 0.9 * bytes.Unit()) / n;
    outline.push_back(size_scale * (0.05 + bytes.Unit()) * Direction(angle));
  }
  try {
    const Part part = MakePart("fuzz", outline);
    const double d = part.diameter;
    Gripper gripper;
    gripper.jaw_length = d * bytes.LogScale(-3, 3);
    gripper.jaw_thickness = d * bytes.LogScale(-3, 2);
    gripper.max_opening = d * bytes.LogScale(-1, 3);
    gripper.friction = 2 * bytes.Unit();
    SimulationOptions options;
    options.max_steps = 4000;  // bounded runs: the fuzzer looks for crashes, not for outcomes
    Grasp grasp;
    grasp.center = part.centroid + d * Vec2(bytes.Unit() - 0.5, bytes.Unit() - 0.5);
    grasp.angle = 2 * std::numbers::pi * bytes.Unit();
    grasp.opening = gripper.max_opening * (0.01 + 0.99 * bytes.Unit());
    const PoseError error{d * (bytes.Unit() - 0.5), d * (bytes.Unit() - 0.5), std::numbers::pi * (bytes.Unit() - 0.5)};
    // Half the inputs with a simplified collision outline, up to the largest tolerance allowed.
    const double tolerance_byte = bytes.Unit();
    options.collision_tolerance = tolerance_byte > 0.5 ? 0.01 * (2 * tolerance_byte - 1) : 0.0;
    const Scene scene(part, gripper, options);
    Simulator simulator(scene);
    simulator.Run(grasp, error);
  } catch (const InputError&) {
  }
  return 0;
}
