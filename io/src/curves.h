// What the DXF and SVG readers hand over: chains of lines and curves in the file's coordinates, with
// where each came from; and the one code path that joins them into loops and flattens them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {
struct PartFileOptions;  // part_file.h: the readers take it, the curves need none of it
}

namespace pushgrasp::io {

// One piece of a chain, from `start` to `end`.
struct Curve {
  enum class Kind { kLine, kQuadratic, kCubic, kArc } kind = Kind::kLine;
  Vec2 start{0, 0}, end{0, 0};
  Vec2 c1{0, 0}, c2{0, 0};              // Bézier control points (a quadratic uses c1)
  Vec2 center{0, 0}, u{0, 0}, v{0, 0};  // arc: center + u·cos t + v·sin t (elliptical in general)
  double t0 = 0, sweep = 0;             // arc: t from t0 to t0 + sweep (signed)

  static Curve Line(const Vec2& a, const Vec2& b);
  // An arc of an ellipse; start and end are computed from the parameters.
  static Curve Arc(const Vec2& center, const Vec2& u, const Vec2& v, double t0, double sweep);
  Vec2 ArcPoint(double t) const { return center + u * std::cos(t) + v * std::sin(t); }
  void Reverse();
};

struct Chain {
  std::vector<Curve> curves;
  bool closed = false;            // the file says it is closed (else its ends may join others)
  bool repeated_closing = false;  // closed, and its last vertex repeats its first
  std::string origin;             // e.g. "LWPOLYLINE on layer 'cut'" or "<path id=\"p1\">"
};

// The affine map p → m·p + t.
struct Affine {
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  Vec2 t{0, 0};
  Vec2 operator()(const Vec2& p) const { return m * p + t; }
  Affine operator*(const Affine& inner) const { return {m * inner.m, m * inner.t + t}; }
};
void Transform(const Affine& map, Chain* chain);  // exact for lines, Béziers and arcs alike

// What a reader found, in the file's coordinates.
struct Drawing {
  std::vector<Chain> chains;
  double to_mm = 1;        // one file unit in millimetres
  std::string file_units;  // its name
  std::string units_from;  // where it came from
  std::vector<std::string> notes;
};


// How messages quote coordinates: in the file's own unit, the values the user finds in CAD, from
// coordinates already converted to the scenario's unit.
struct FileCoordinates {
  double from_file = 1;    // scenario units per file unit (what the reader multiplied by)
  std::string unit = "mm";  // the file's unit
  std::string Point(const Vec2& p) const;  // "(x, y)" in the file's values
  std::string Length(double length) const;
};

// The file's bytes; throws InputError "<path>: cannot open file".
std::string ReadWholeFile(const std::string& path);

Drawing ReadDxf(const std::string& path, const PartFileOptions& options);
Drawing ReadSvg(const std::string& path, const PartFileOptions& options);

// Points along the curve after its start, the last one its end, no chord farther than `tolerance`
// from the curve.
void Flatten(const Curve& curve, double tolerance, Polygon* out);

// What AssembleLoops flattened, for the part file's report (PartFile's fields of the same names).
struct Flattened {
  int curves = 0;          // curves (not lines) flattened
  int curve_vertices = 0;  // vertices they gave
  std::vector<std::string> notes;
};

// The closed loops of `chains` (already in the scenario's unit): closed chains as they are, open ones
// joined end to end where ends are within `join_tolerance`, every curve flattened. Throws InputError
// "<path>: ..." for a chain that does not close, naming its gap in the file's coordinates. Time and
// memory linear in the number of chains (ends are found through a grid of join_tolerance cells).
std::vector<Polygon> AssembleLoops(const std::string& path, std::vector<Chain> chains, double tolerance,
                                   double join_tolerance, const FileCoordinates& quote, Flattened* report);

}  // namespace pushgrasp::io
