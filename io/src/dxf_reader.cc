// DXF through dxflib: LWPOLYLINE and POLYLINE (with bulges), LINE, ARC, CIRCLE, ELLIPSE; units from
// $INSUNITS. dxflib reports neither line numbers nor malformed numbers, so a first pass over the
// group codes checks the file's structure and names the line of what is wrong.
#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "curves.h"
#include "pushgrasp/io/part_file.h"
#include "pushgrasp/evaluator/text.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp::io {
namespace {

std::string_view Trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r");
  const size_t e = s.find_last_not_of(" \t\r");
  return b == std::string_view::npos ? std::string_view() : s.substr(b, e - b + 1);
}

// dxflib reads each line into a buffer of DL_DXF_MAXLINE (1024) bytes with its terminating zero; a
// longer line leaves its stream failed but not at its end, and it reads on forever.
constexpr size_t kMaxLineLength = 1023;

// Group codes whose values are real numbers, and integers (the DXF reference's ranges dxflib reads).
bool RealCode(int code) { return (code >= 10 && code <= 59) || (code >= 110 && code <= 149) || (code >= 210 && code <= 239); }
bool IntegerCode(int code) { return (code >= 60 && code <= 99) || (code >= 170 && code <= 179) || (code >= 270 && code <= 289); }

// One entity of the first pass: its type, its first line, and the groups the checks need.
struct EntityGroups {
  std::string type;
  int line = 0;
  bool in_entities = false;  // in the ENTITIES section (drawn), not in a BLOCK
  std::string layer = "0";
  std::map<int, double> values;  // the last value of each numeric code
  std::map<int, int> lines;      // ... and its line
  int vertices = 0;              // LWPOLYLINE: its 10 groups
};

// The checks of one entity, for what dxflib would misread, allocate from, or silently draw wrong.
void CheckEntity(const std::string& path, const EntityGroups& e, const std::string& layer, size_t file_lines) {
  const auto at = [&](int code) { return path + ":" + std::to_string(e.lines.count(code) ? e.lines.at(code) : e.line) + ": "; };
  const auto value = [&](int code, double fallback) { return e.values.count(code) ? e.values.at(code) : fallback; };
  const std::string what = e.type + " on layer '" + e.layer + "'";
  // dxflib allocates these counts before reading what they count (a count beyond the file would be
  // gigabytes); an LWPOLYLINE whose count is off also loses vertices.
  if (e.type == "LWPOLYLINE" && e.values.count(90) && value(90, 0) != e.vertices)
    throw InputError(at(90) + what + ": group code 90 says " + Excerpt(std::to_string(static_cast<long long>(value(90, 0)))) +
                     " vertices, the entity has " + std::to_string(e.vertices) + "; the file is damaged");
  const std::vector<int> counts = e.type == "SPLINE" ? std::vector<int>{72, 73, 74}
                                  : e.type == "LEADER" ? std::vector<int>{76}
                                                       : std::vector<int>{};
  for (int code : counts)
    if (value(code, 0) > static_cast<double>(file_lines))
      throw InputError(at(code) + what + ": group code " + std::to_string(code) + " counts " +
                       Excerpt(std::to_string(static_cast<long long>(value(code, 0)))) +
                       " items, more than the file's " + std::to_string(file_lines) + " lines hold; the file is damaged");
  if (!e.in_entities || (!layer.empty() && e.layer != layer)) return;  // not drawn
  // Geometry that would be drawn wrong rather than refused later.
  std::ostringstream msg;
  if ((e.type == "CIRCLE" || e.type == "ARC") && !(value(40, 0) > 0)) {
    msg << at(40) << what << ": the radius (group code 40) must be > 0, got " << value(40, 0);
    throw InputError(msg.str());
  }
  if (e.type == "ELLIPSE" && !(value(40, 1) > 0 && value(40, 1) <= 1)) {
    msg << at(40) << what << ": the axis ratio (group code 40) must be in (0, 1], got " << value(40, 1);
    throw InputError(msg.str());
  }
  if (e.type == "ELLIPSE" && value(11, 0) == 0 && value(21, 0) == 0) {
    msg << at(11) << what << ": the major axis (group codes 11, 21) is zero";
    throw InputError(msg.str());
  }
  // Drawn in a plane other than XY: its extrusion direction (210, 220, 230) is not along ±z.
  const double x = value(210, 0), y = value(220, 0), z = value(230, 1);
  const bool in_ocs = e.type == "ARC" || e.type == "CIRCLE" || e.type == "ELLIPSE" || e.type == "LWPOLYLINE" ||
                      e.type == "POLYLINE";
  if (in_ocs && (z == 0 || std::abs(x) > 1e-6 * std::abs(z) || std::abs(y) > 1e-6 * std::abs(z))) {
    msg << at(230) << what << ": extrusion direction (" << x << ", " << y << ", " << z
        << ") is not along z: pushgrasp reads drawings in the XY plane, extrusion (0, 0, 1) or (0, 0, -1)";
    throw InputError(msg.str());
  }
}

// The first pass: a text DXF is pairs of lines, an integer group code and its value; real-valued codes
// carry finite numbers and integer ones integers; the file ends with "0 EOF". Lines are at most
// kMaxLineLength long, and the entities pass CheckEntity.
void CheckStructure(const std::string& path, const std::string& text, const std::string& layer) {
  if (text.rfind("AutoCAD Binary DXF", 0) == 0)
    throw InputError(path + ": a binary DXF; save it from CAD as ASCII (text) DXF");
  const size_t file_lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  size_t pos = 0;
  int line = 0;
  const auto next_line = [&](std::string_view* out) {
    if (pos >= text.size()) return false;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    *out = std::string_view(text).substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (out->size() > kMaxLineLength)
      throw InputError(path + ":" + std::to_string(line) + ": a line of " + std::to_string(out->size()) +
                       " characters, longer than a DXF line may be (" + std::to_string(kMaxLineLength) + ")" +
                       (out->find('\r') != std::string_view::npos ? "; are its lines ended by CR alone?" : "") +
                       ": '" + Excerpt(*out) + "'");
    return true;
  };
  std::string_view code_line, value_line;
  bool eof = false;
  std::string section;
  std::optional<EntityGroups> entity;
  bool section_name_next = false;
  while (next_line(&code_line)) {
    const std::string_view code_text = Trim(code_line);
    if (code_text.empty() && pos >= text.size()) break;  // a trailing blank line
    int code = 0;
    const auto [end, error] = std::from_chars(code_text.data(), code_text.data() + code_text.size(), code);
    if (error != std::errc() || end != code_text.data() + code_text.size())
      throw InputError(path + ":" + std::to_string(line) + ": expected a DXF group code (an integer), got '" +
                       Excerpt(code_text) + "'; is this an ASCII DXF file?");
    if (!next_line(&value_line)) break;
    const std::string_view value = Trim(value_line);
    double number = 0;
    if (RealCode(code)) {
      const auto [vend, verror] = std::from_chars(value.data(), value.data() + value.size(), number);
      if (verror != std::errc() || vend != value.data() + value.size() || !std::isfinite(number))
        throw InputError(path + ":" + std::to_string(line) + ": group code " + std::to_string(code) +
                         " needs a finite number, got '" + Excerpt(value) + "'");
    } else if (IntegerCode(code)) {
      const std::string_view digits = value.starts_with('+') ? value.substr(1) : value;
      long long integer = 0;
      const auto [vend, verror] = std::from_chars(digits.data(), digits.data() + digits.size(), integer);
      if (verror != std::errc() || vend != digits.data() + digits.size() || integer < INT32_MIN || integer > INT32_MAX)
        throw InputError(path + ":" + std::to_string(line) + ": group code " + std::to_string(code) +
                         " needs an integer from -2147483648 to 2147483647, got '" + Excerpt(value) + "'");
      number = static_cast<double>(integer);
    }
    if (code == 0) {
      if (entity) CheckEntity(path, *entity, layer, file_lines);
      entity.reset();
      if (value == "EOF") eof = true;
      if (value == "ENDSEC") section.clear();
      section_name_next = value == "SECTION";
      // Every entity is looked at, in whatever section: dxflib reads (and allocates the counts of)
      // an entity wherever it meets one, a section misnamed too. Only the ENTITIES section's are drawn.
      if (value != "SECTION" && value != "ENDSEC" && value != "EOF" && section != "HEADER") {
        entity.emplace();
        entity->type = value;
        entity->line = line - 1;
        entity->in_entities = section == "ENTITIES";
      }
    } else if (code == 2 && section_name_next) {
      section = value;
      section_name_next = false;
    } else if (entity) {
      if (code == 8) entity->layer = value;
      if (RealCode(code) || IntegerCode(code)) entity->values[code] = number, entity->lines[code] = line;
      if (code == 10) ++entity->vertices;
    }
  }
  if (!eof)
    throw InputError(path + ":" + std::to_string(line) + ": the DXF ends without '0 EOF': truncated, or not a DXF file");
}

struct Unit {
  const char* name;
  double mm;
};
std::optional<Unit> InsUnit(int code) {
  switch (code) {
    case 1: return Unit{"in", 25.4};
    case 2: return Unit{"ft", 304.8};
    case 4: return Unit{"mm", 1};
    case 5: return Unit{"cm", 10};
    case 6: return Unit{"m", 1000};
    case 14: return Unit{"dm", 100};
    default: return std::nullopt;
  }
}

// Collects the chains of the ENTITIES section (entities inside BLOCK definitions are not drawn).
class Collector : public DL_CreationAdapter {
 public:
  explicit Collector(const PartFileOptions& options) : options_(options) {}

  void setVariableInt(const std::string& key, int value, int) override {
    if (key == "$INSUNITS") insunits = value;
  }
  void addBlock(const DL_BlockData&) override { in_block_ = true; }
  void endBlock() override { in_block_ = false; }

  void addLine(const DL_LineData& d) override {
    if (!Take("LINE")) return;
    AddOpen({Curve::Line({d.x1, d.y1}, {d.x2, d.y2})}, "LINE");  // world coordinates, unlike arcs
  }
  void addArc(const DL_ArcData& d) override {
    if (!Take("ARC")) return;
    const double deg = std::numbers::pi / 180;
    double sweep = std::remainder(d.angle2 - d.angle1, 360.0);
    if (sweep <= 0) sweep += 360;  // counter-clockwise from angle1 to angle2
    AddOpen({OcsArc({d.cx, d.cy}, d.radius, d.angle1 * deg, sweep * deg)}, "ARC");
  }
  void addCircle(const DL_CircleData& d) override {
    if (!Take("CIRCLE")) return;
    AddClosed({OcsArc({d.cx, d.cy}, d.radius, 0, 2 * std::numbers::pi)}, "CIRCLE");
  }
  void addEllipse(const DL_EllipseData& d) override {
    if (!Take("ELLIPSE")) return;
    // In world coordinates: the major axis (mx, my) and the minor one ratio times as long, a quarter
    // turn from it about the extrusion direction.
    const Vec2 u(d.mx, d.my);
    const Vec2 v = d.ratio * (Extruded() < 0 ? Vec2(u.y(), -u.x()) : Vec2(-u.y(), u.x()));
    double sweep = std::remainder(d.angle2 - d.angle1, 2 * std::numbers::pi);  // (parameters many turns apart too)
    if (sweep <= 0) sweep += 2 * std::numbers::pi;
    Curve c = Curve::Arc({d.cx, d.cy}, u, v, d.angle1, sweep);
    const bool full = std::abs(sweep - 2 * std::numbers::pi) < 1e-12;
    full ? AddClosed({c}, "ELLIPSE") : AddOpen({c}, "ELLIPSE");
  }
  void addPolyline(const DL_PolylineData& d) override {
    if (!Take("POLYLINE")) return;
    polyline_ = true;
    polyline_closed_ = (d.flags & 1) != 0;
    polyline_extrusion_ = Extruded();
    vertices_.clear();
  }
  void addVertex(const DL_VertexData& d) override {
    if (polyline_) vertices_.push_back(d);
  }
  void addSpline(const DL_SplineData&) override { Refuse("SPLINE"); }
  void addXLine(const DL_XLineData&) override { Refuse("XLINE"); }
  void addRay(const DL_RayData&) override { Refuse("RAY"); }
  void addInsert(const DL_InsertData&) override { Ignore("INSERT (a block reference: explode it in CAD to read it)"); }
  void addText(const DL_TextData&) override { Ignore("TEXT"); }
  void addMText(const DL_MTextData&) override { Ignore("MTEXT"); }
  void addPoint(const DL_PointData&) override { Ignore("POINT"); }
  void addHatch(const DL_HatchData&) override { Ignore("HATCH"); }
  void addSolid(const DL_SolidData&) override { Ignore("SOLID"); }
  void addDimLinear(const DL_DimensionData&, const DL_DimLinearData&) override { Ignore("DIMENSION"); }
  void addDimAlign(const DL_DimensionData&, const DL_DimAlignedData&) override { Ignore("DIMENSION"); }
  void addDimRadial(const DL_DimensionData&, const DL_DimRadialData&) override { Ignore("DIMENSION"); }
  void addDimDiametric(const DL_DimensionData&, const DL_DimDiametricData&) override { Ignore("DIMENSION"); }
  void addDimAngular(const DL_DimensionData&, const DL_DimAngular2LData&) override { Ignore("DIMENSION"); }
  void addDimAngular3P(const DL_DimensionData&, const DL_DimAngular3PData&) override { Ignore("DIMENSION"); }
  void addDimOrdinate(const DL_DimensionData&, const DL_DimOrdinateData&) override { Ignore("DIMENSION"); }
  void addLeader(const DL_LeaderData&) override { Ignore("LEADER"); }

  // Ends the polyline being read, if any; called before every entity and at the end.
  void FinishPolyline() {
    if (!polyline_) return;
    polyline_ = false;
    const std::string origin = Origin(polyline_layer_, "polyline");
    if (vertices_.size() < 2) return;
    Chain chain;
    chain.closed = polyline_closed_;
    chain.origin = origin;
    const size_t n = vertices_.size();
    const auto at = [&](size_t i) { return Vec2(vertices_[i].x, vertices_[i].y); };
    if (chain.closed && at(0) == at(n - 1) && vertices_[n - 1].bulge == 0) chain.repeated_closing = true;
    const size_t segments = chain.closed ? n : n - 1;
    for (size_t i = 0; i < segments; ++i) {
      const Vec2 a = at(i), b = at((i + 1) % n);
      if (a == b) continue;
      const double bulge = vertices_[i].bulge;
      chain.curves.push_back(bulge == 0 ? Curve::Line(a, b) : BulgeArc(a, b, bulge));
    }
    for (Curve& c : chain.curves) MirrorIfNeeded(&c, polyline_extrusion_);
    if (!chain.curves.empty()) chains.push_back(std::move(chain));
  }

  std::vector<Chain> chains;
  std::optional<int> insunits;
  std::map<std::string, int> ignored;  // "TEXT on layer '0'" → count
  std::set<std::string> layers;        // of the entities in ENTITIES
  std::string refused;                 // the first unsupported entity on the chosen layer

 private:
  // True if the entity is one to read: in ENTITIES, on the chosen layer. Ends a pending polyline.
  bool Take(const char* type) {
    FinishPolyline();
    if (in_block_) return false;
    const std::string layer = getAttributes().getLayer();
    layers.insert(layer);
    if (!options_.layer.empty() && layer != options_.layer) return false;
    current_layer_ = layer;
    if (std::string(type) == "POLYLINE") polyline_layer_ = layer;
    return true;
  }
  void Refuse(const char* type) {
    if (Take(type) && refused.empty()) refused = Origin(current_layer_, type);
  }
  void Ignore(const char* type) {
    if (Take(type)) ++ignored[Origin(current_layer_, type)];
  }
  static std::string Origin(const std::string& layer, const char* type) {
    return std::string(type) + " on layer '" + layer + "'";
  }
  double Extruded() { return getExtrusion()->getDirection()[2]; }
  Curve OcsArc(const Vec2& center, double radius, double t0, double sweep) {
    Curve c = Curve::Arc(center, {radius, 0}, {0, radius}, t0, sweep);
    MirrorIfNeeded(&c, Extruded());
    return c;
  }
  // Arcs, circles and polylines drawn with extrusion (0, 0, −1) are mirrored in x (DXF's object
  // coordinate system).
  static void MirrorIfNeeded(Curve* c, double extrusion_z) {
    if (extrusion_z >= 0) return;
    Chain one;
    one.curves = {*c};
    Affine mirror;
    mirror.m(0, 0) = -1;
    Transform(mirror, &one);
    *c = one.curves[0];
  }
  // The arc from a to b whose bulge is tan(included angle / 4), positive counter-clockwise.
  static Curve BulgeArc(const Vec2& a, const Vec2& b, double bulge) {
    const Vec2 chord = b - a;
    const Vec2 center = 0.5 * (a + b) + (1 - bulge * bulge) / (4 * bulge) * Vec2(-chord.y(), chord.x());
    const double radius = (a - center).norm();
    const double t0 = std::atan2(a.y() - center.y(), a.x() - center.x());
    Curve c = Curve::Arc(center, {radius, 0}, {0, radius}, t0, 4 * std::atan(bulge));
    c.start = a;  // exact, not recomputed
    c.end = b;
    return c;
  }
  void AddOpen(std::vector<Curve> curves, const char* type) {
    chains.push_back({std::move(curves), false, false, Origin(current_layer_, type)});
  }
  void AddClosed(std::vector<Curve> curves, const char* type) {
    chains.push_back({std::move(curves), true, false, Origin(current_layer_, type)});
  }

  const PartFileOptions& options_;
  bool in_block_ = false;
  std::string current_layer_, polyline_layer_;
  bool polyline_ = false, polyline_closed_ = false;
  double polyline_extrusion_ = 1;
  std::vector<DL_VertexData> vertices_;
};

}  // namespace

Drawing ReadDxf(const std::string& path, const PartFileOptions& options) {
  const std::string text = ReadWholeFile(path);
  CheckStructure(path, text, options.layer);

  Collector collector(options);
  DL_Dxf dxf;
  std::istringstream in(text);
  if (!dxf.in(in, &collector)) throw InputError(path + ": dxflib could not read the file");
  collector.FinishPolyline();

  if (!collector.refused.empty())
    throw InputError(path + ": " + collector.refused +
                     " is not supported; convert it to a polyline or to lines and arcs in CAD" +
                     (options.layer.empty() ? ", or choose the outline's layer (part.layer, --layer)" : ""));
  if (!options.layer.empty() && !collector.layers.count(options.layer)) {
    std::string known;
    for (const std::string& layer : collector.layers) known += (known.empty() ? "'" : ", '") + layer + "'";
    throw InputError(path + ": part.layer: no entities on layer '" + options.layer + "'; layers with entities: " +
                     (known.empty() ? "none" : known));
  }

  Drawing drawing;
  drawing.chains = std::move(collector.chains);
  for (const auto& [what, count] : collector.ignored)
    drawing.notes.push_back("ignored " + std::to_string(count) + " " + what);
  if (!options.file_units.empty()) return drawing;  // the caller sets the unit
  if (collector.insunits && *collector.insunits != 0) {
    const auto unit = InsUnit(*collector.insunits);
    if (!unit)
      throw InputError(path + ": $INSUNITS = " + std::to_string(*collector.insunits) +
                       " is not a unit pushgrasp reads (1 in, 2 ft, 4 mm, 5 cm, 6 m, 14 dm); set part.file_units");
    drawing.to_mm = unit->mm;
    drawing.file_units = unit->name;
    drawing.units_from = "$INSUNITS = " + std::to_string(*collector.insunits);
  } else {
    drawing.file_units = "mm";
    drawing.units_from = "assumed: the file states no unit ($INSUNITS " +
                         std::string(collector.insunits ? "= 0, unitless" : "missing") + "); set part.file_units";
  }
  return drawing;
}

}  // namespace pushgrasp::io
