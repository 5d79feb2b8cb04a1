// What Box2D can simulate: the limits a part and a gripper must meet in the simulation's scale
// (part diameter kSimDiameter units), checked before any Box2D call so that no Box2D assertion is
// reachable from input.
#pragma once

#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// Jaw length and thickness, in part diameters: below the minimum the jaw's box minus Box2D's skin
// vanishes; above the maximum float positions lose the precision of Box2D's tolerances. Measured on
// the default scenario at 40 mm / 30° (300 samples): jaw length and opening up to 1000 diameters and
// thickness up to 100 give the outcomes of the bundled gripper; a thickness of 1000 changed 5.
inline constexpr double kMinJawSizeInDiameters = 1.0 / 200;
inline constexpr double kMaxGripperSizeInDiameters = 1000;  // jaw length, opening
inline constexpr double kMaxJawThicknessInDiameters = 100;  // the jaw's body centre is this far off its face
// The part's least width (its hull's, over every direction), in diameters: a thinner part is a small
// fraction of a jaw step (0.004 diameters) and near Box2D's contact slop (0.000625), so a jaw pushing
// across it passes into it (a 100 x 0.05 mm needle ended pushed_out after one step; at 0.0011 and a
// jaw longer than the part, pushed_out at zero error). Measured on needles 100 long, jaws 60–200: from
// 0.002 every start at zero error closes at the needle's width, and at 10 mm / 10° and 30 mm / 30° the
// default accuracy is within 3 of 100 samples of the reference.
inline constexpr double kMinPartWidthInDiameters = 0.002;

// Throws InputError naming the key (gripper.jaw_length, gripper.jaw_thickness, gripper.max_opening,
// part.vertices) and the limit in the part's unit if the scene is outside what Box2D can simulate:
// a jaw or opening outside the sizes above, a part thinner than kMinPartWidthInDiameters, or a convex piece of the part too small or thin for
// Box2D's polygon (its vertices weld at half a linear slop, and it needs a non-degenerate hull).
void ValidateForSimulation(const Part& part, const Gripper& gripper);

// The vertices the simulator gives Box2D for the convex piece `local` (sim units): shrunk by Box2D's
// skin, so that the skin's surface is the real one, unless the shrunk piece is one Box2D would not
// take (nothing left, fewer than 3 distinct vertices, a hull edge or area too small); then the piece
// itself, which gains a skin's thickness (*grown). Near-duplicates (within a linear slop) are dropped;
// empty if fewer than 3 are left (the simulator then uses a triangle of a slop's size).
Polygon SimulatorShape(const Polygon& local, bool* grown);

}  // namespace pushgrasp
