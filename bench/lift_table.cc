// The lift table of bench/RESULTS.md ("The lift"): per scenario, the configured grasp's force-closure
// quality against its lift quality (docs/physics.md, "The lift") at the scenario's own uncertainty and
// at a wide one, for a 5 mm aluminium plate held with two grip forces. The reader does not take the
// mass keys yet, so they are set here through the library.
//   lift_table SAMPLES SCENARIO.yaml...   (prints Markdown rows)
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "pushgrasp/evaluator/lift.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/scenario/config.h"

using namespace pushgrasp;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: lift_table SAMPLES SCENARIO.yaml...\n");
    return 2;
  }
  const std::int64_t samples = std::atoll(argv[1]);
  constexpr double kThicknessMm = 5, kAluminium = 2700;  // [mm], [kg/m³]
  std::printf("| scenario | uncertainty | mass [kg] | quality | tip pinches | lift quality, 20 N | lift quality, 5 N |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int a = 2; a < argc; ++a) {
    const Scenario sc = LoadScenario(argv[a]);
    const double unit = sc.units == "m" ? 1 : 0.001;
    Part part = sc.part;
    part.mass_properties = {kThicknessMm * 0.001 / unit, kAluminium, 0, unit};
    // Wide: a quarter of the diameter across and along the closing axis, 30°.
    Uncertainty wide = sc.uncertainty;
    wide.position_std = wide.along_axis_std = 0.25 * part.diameter;
    wide.orientation_std = 30 * std::numbers::pi / 180;
    for (const auto& [name, u] : {std::pair{"own", sc.uncertainty}, std::pair{"wide", wide}}) {
      QualityOptions options;
      options.samples = samples;
      options.seed = sc.evaluation.seed;
      double lift[2];
      QualityResult q;
      for (int k = 0; k < 2; ++k) {
        Gripper gripper = sc.gripper;
        gripper.grip_force = k == 0 ? 20 : 5;
        const Scene scene(part, gripper, sc.simulation);
        q = EvaluateQuality(scene, sc.grasp, u, options, {2});
        lift[k] = q.lift_quality;
      }
      std::string level = name;
      level += std::string(" (") + std::to_string(u.position_std).substr(0, 6) + " " + sc.units + ", " +
               std::to_string(static_cast<int>(u.orientation_std * 180 / std::numbers::pi + 0.5)) + "°)";
      std::printf("| %s | %s | %.3f | %.3f | %lld | %.3f | %.3f |\n", part.name.c_str(), level.c_str(),
                  PartMass(part), q.mean, static_cast<long long>(q.tip_pinches), lift[0], lift[1]);
    }
  }
  return 0;
}
