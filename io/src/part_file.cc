// ReadPartFile: the reader by extension, the unit, the chord tolerance, and outline versus holes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "curves.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/io/part_file.h"

namespace pushgrasp {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

double UnitInMm(const std::string& unit) {
  if (unit == "mm") return 1;
  if (unit == "cm") return 10;
  if (unit == "dm") return 100;
  if (unit == "m") return 1000;
  if (unit == "in") return 25.4;
  if (unit == "ft") return 304.8;
  if (unit == "px") return 25.4 / 96;
  if (unit == "pt") return 25.4 / 72;
  return 0;
}

std::string Format(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The box around everything drawn (Bézier control points and whole ellipses included). Throws for a
// coordinate that is not finite or beyond kMaxCoordinate, which squared distances could not hold.
constexpr double kMaxCoordinate = 1e15;   // [the scenario's unit]: 1e12 m
constexpr double kMinDrawingSize = 1e-15;  // the smallest part MakePart takes
std::pair<Vec2, Vec2> DrawingBox(const std::string& path, const std::vector<io::Chain>& chains,
                                 const io::FileCoordinates& quote, const std::string& units) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const auto grow = [&](const Vec2& p, const std::string& origin) {
    if (!(std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate))
      throw InputError(path + ": " + origin + " reaches " + quote.Point(p) + " (in the file's unit: " + quote.unit +
                       "); coordinates must be finite and at most " + Format(kMaxCoordinate) + " " + units +
                       " from the origin; is the unit right (part.file_units)?");
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  };
  for (const io::Chain& chain : chains) {
    for (const io::Curve& c : chain.curves) {
      grow(c.start, chain.origin);
      grow(c.end, chain.origin);
      if (c.kind == io::Curve::Kind::kQuadratic || c.kind == io::Curve::Kind::kCubic) grow(c.c1, chain.origin);
      if (c.kind == io::Curve::Kind::kCubic) grow(c.c2, chain.origin);
      if (c.kind == io::Curve::Kind::kArc) {
        const Vec2 extent(std::hypot(c.u.x(), c.v.x()), std::hypot(c.u.y(), c.v.y()));
        grow(c.center + extent, chain.origin);
        grow(c.center - extent, chain.origin);
      }
    }
  }
  return {lo, hi};
}

}  // namespace

FieldError PartFileOptions::Validate() const {
  if (!std::isfinite(chord_tolerance) || chord_tolerance < 0)
    return {"chord_tolerance", "must be a finite number >= 0 (0 for the default)"};
  if (!file_units.empty() && UnitInMm(file_units) == 0) {
    std::string names;
    for (const std::string& unit : kFileUnits) names += (names.empty() ? "" : ", ") + unit;
    return {"file_units", "must be one of " + names + ", got '" + file_units + "'"};
  }
  return {};
}

bool IsCadFile(const std::string& path) {
  const std::string ext = Extension(path);
  return ext == ".dxf" || ext == ".svg";
}

PartFile ReadPartFile(const std::string& path, const PartFileOptions& options, const std::string& units) {
  if (const FieldError error = options.Validate()) throw InputError(error.In("part").key(), path + ": " + error.message());
  const std::string ext = Extension(path);
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": cannot open file");
  if (ext != ".dxf" && ext != ".svg") throw InputError(path + ": a part file must end in .yaml, .dxf or .svg");
  io::Drawing drawing = ext == ".dxf" ? io::ReadDxf(path, options) : io::ReadSvg(path, options);

  PartFile result;
  result.notes = std::move(drawing.notes);
  result.file_units = drawing.file_units;
  result.units_from = drawing.units_from;
  if (!options.file_units.empty()) {
    drawing.to_mm = UnitInMm(options.file_units);
    result.file_units = options.file_units;
    result.units_from = "part.file_units";
  }
  const double scale = drawing.to_mm / (units == "m" ? 1000.0 : 1.0);
  if (scale != 1) {
    io::Affine map;
    map.m *= scale;
    for (io::Chain& chain : drawing.chains) io::Transform(map, &chain);
  }
  const io::FileCoordinates quote{scale, result.file_units};

  const std::string where = options.layer.empty() && options.element_id.empty() ? ""
                            : !options.layer.empty() ? " on layer '" + options.layer + "'"
                                                     : " in the element with id '" + options.element_id + "'";
  const auto [lo, hi] = DrawingBox(path, drawing.chains, quote, units);
  if (!(hi.x() >= lo.x()) || hi == lo)
    throw InputError(path + ": no closed loop: nothing drawn" + where + " (lines, arcs, polylines, shapes)");
  if ((hi - lo).maxCoeff() < kMinDrawingSize)
    throw InputError(path + ": the drawing is only " + Format((hi - lo).maxCoeff()) + " " + units + " across" + where +
                     ", below " + Format(kMinDrawingSize) + " " + units + "; is the unit right (part.file_units)?");
  const double size = (hi - lo).norm();
  result.chord_tolerance = options.chord_tolerance > 0 ? options.chord_tolerance : kDefaultChordFraction * size;
  if (result.chord_tolerance < 1e-7 * size)  // more vertices than anything could use
    throw InputError(path + ": chord_tolerance " + Format(result.chord_tolerance) + " is below 1e-7 of the drawing's size (" +
                     Format(size) + " " + units + ")");
  io::Flattened flattened;
  std::vector<Polygon> loops =
      io::AssembleLoops(path, std::move(drawing.chains), result.chord_tolerance, kJoinFraction * size, quote, &flattened);
  result.curves = flattened.curves;
  result.curve_vertices = flattened.curve_vertices;
  result.notes.insert(result.notes.end(), flattened.notes.begin(), flattened.notes.end());
  std::erase_if(loops, [](const Polygon& loop) { return loop.size() < 3; });  // strokes that went back on themselves
  if (loops.empty()) throw InputError(path + ": no closed loop" + where + ": the lines drawn enclose no area");

  // The loop of the largest area is the outline; the others are its holes.
  const auto area = [](const Polygon& loop) { return std::abs(SignedArea(loop)); };
  std::stable_sort(loops.begin(), loops.end(), [&](const Polygon& a, const Polygon& b) { return area(a) > area(b); });
  // Say where a loop crosses itself: its flattened vertex numbers would mean nothing to the user.
  for (size_t k = 0; k < loops.size(); ++k) {
    const Polygon& loop = loops[k];
    if (const auto crossing = FindSelfIntersection(loop)) {
      const auto [i, j] = *crossing;
      const size_t n = loop.size();
      throw InputError(path + ": " + (k == 0 ? std::string("the outline") : "hole " + std::to_string(k - 1)) +
                       " crosses itself: the segment " + quote.Point(loop[i]) + " to " + quote.Point(loop[(i + 1) % n]) +
                       " meets " + quote.Point(loop[j]) + " to " + quote.Point(loop[(j + 1) % n]) + " (in the file's unit: " +
                       quote.unit + ")");
    }
  }
  result.loops = std::move(loops);
  return result;
}

}  // namespace pushgrasp
