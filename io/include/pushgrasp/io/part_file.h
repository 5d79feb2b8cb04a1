// Parts drawn in CAD: the closed loops of a DXF or SVG file, curves flattened to a chord tolerance,
// in the scenario's unit. The largest loop is the outline; the loops inside it are holes.
#pragma once

#include <string>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// The default chord tolerance as a fraction of the drawing's size (its bounding box's diagonal).
inline constexpr double kDefaultChordFraction = 1e-3;
// Open chains (LINE, ARC, open polylines and subpaths) join where their ends are this close, as a
// fraction of the drawing's size.
inline constexpr double kJoinFraction = 1e-5;

struct PartFileOptions {
  std::string layer;           // DXF: read only this layer; "" for every layer
  std::string element_id;      // SVG: read only the element with this id and what it contains; "" for all
  double chord_tolerance = 0;  // largest distance of a flattened curve from the true one, in the
                               // scenario's unit; 0 for kDefaultChordFraction of the drawing's size
  std::string file_units;      // unit of the file's coordinates (see kFileUnits), "" for the file's own
  FieldError Validate() const;  // the first invalid field and its valid range; empty if valid
};

// The units a file's coordinates may be in, for PartFileOptions::file_units.
inline const std::vector<std::string> kFileUnits = {"mm", "cm", "dm", "m", "in", "ft", "px", "pt"};

struct PartFile {
  std::vector<Polygon> loops;  // the outline first, then the holes, in the scenario's unit, as read
  std::string file_units;      // the unit the file's coordinates were taken in
  std::string units_from;      // where that unit came from, e.g. "$INSUNITS = 4" or "part.file_units"
  double chord_tolerance = 0;  // used, in the scenario's unit
  int curves = 0;              // curves (arcs, circles, ellipses, Béziers) flattened
  int curve_vertices = 0;      // vertices those curves gave
  std::vector<std::string> notes;  // what was dropped or ignored, for the user
};

// Reads `path` (.dxf or .svg, by its extension) into loops in `units` ("mm" or "m"). Throws
// InputError naming the file and what is wrong where: an open chain with its gap's location, no
// closed loop, an empty or missing layer or id, an unsupported entity with its layer, a binary or
// truncated DXF, malformed XML.
PartFile ReadPartFile(const std::string& path, const PartFileOptions& options, const std::string& units);

// True if `path` ends in .dxf or .svg (case-insensitive).
bool IsCadFile(const std::string& path);

}  // namespace pushgrasp
