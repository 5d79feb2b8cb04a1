// A flat part: its validated outline and what the simulator and the planner need to know of it.
#pragma once

#include <string>
#include <vector>

#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// Optional mass properties of the extruded part, for the lift check (lift.h, docs/physics.md "The
// lift"). Not given (thickness 0) by default: the plane's force closure is then the only success test.
struct MassProperties {
  double thickness = 0;  // part.thickness: the extrusion's depth [the scenario's unit]; 0: not given
  double density = 0;    // part.density [kg/m³]; 0: not given (then `mass`)
  double mass = 0;       // part.mass [kg]; 0: not given (then density × area × thickness)
  // The scenario's length unit in metres (mm: 0.001, m: 1): turns area × thickness into m³ for
  // `density`. Nothing else depends on the unit: weight is mass × g in newtons, moments are newtons
  // times lengths in the scenario's unit on both sides of every comparison.
  double metres_per_unit = 0.001;
  bool Given() const { return thickness > 0 && (density > 0 || mass > 0); }
};

// The `part:` section's mass keys (fields.h); the rules between them are ValidateLift's (simulator.h).
template <typename O, typename Visit>
  requires ConfigOf<O, MassProperties>
void VisitConfigKeys(O& m, Visit&& visit) {
  visit(FieldSpec{.key = "thickness", .unit = "length", .min = 0, .doc = "the extrusion's depth, for the lift check; 0: not given"},
        m.thickness);
  visit(FieldSpec{.key = "density", .unit = "kg/m³", .min = 0, .doc = "the part's density (mass = density × area × thickness); 0: not given"},
        m.density);
  visit(FieldSpec{.key = "mass", .unit = "kg", .min = 0, .doc = "the part's mass, instead of its density; 0: not given"}, m.mass);
}

struct Part {
  std::string name;
  Polygon outline;              // counter-clockwise, in the part frame (the user's coordinates)
  std::vector<Polygon> holes;   // inside the outline, each counter-clockwise; only mass properties see them
  Polygon hull;                 // convex hull of the outline, counter-clockwise
  std::vector<Polygon> pieces;  // convex decomposition of the outline, each ≤ 8 vertices
  Vec2 centroid{0, 0};          // area centroid (holes subtracted): the reference point for rotations
  double area = 0;              // of the outline minus the holes
  double mean_radius = 0;  // ρ̄ = (1/A)∫|r − c| dA over the outline minus the holes, sets the limit surface
  double diameter = 0;     // largest vertex-to-vertex distance
  MassProperties mass_properties;  // optional (lift.h); MakePart leaves them not given
};

// Validates the outline and the holes and builds the part. Clockwise polygons are reversed. Throws
// InputError for fewer than 3 vertices, non-finite numbers, repeated vertices, zero area or
// self-intersection (naming the two edges by their vertex indices in the order given); for holes the
// message starts with "hole N: ", and a hole must lie strictly inside the outline and apart from the
// other holes. The jaws touch the outline only: hull and pieces are the outline's.
Part MakePart(std::string name, Polygon outline, std::vector<Polygon> holes = {});

// CAD exports often repeat the first vertex at the end: drops it and returns true if so.
bool DropRepeatedClosingVertex(Polygon* polygon);

}  // namespace pushgrasp
