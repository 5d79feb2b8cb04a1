// SVG through svgpp over libxml2: path (every command), polygon, polyline, rect, circle, ellipse and
// line, with their transforms; the root's width, height and viewBox give the unit. y is flipped, so
// that the part looks as it does on screen with y up.
#include <dlfcn.h>
#include <libxml/parser.h>
#include <libxml/parserInternals.h>  // XML_MAX_TEXT_LENGTH
#include <libxml/tree.h>  // before svgpp's libxml2 policy, which uses its types

#include <stdexcept>
#include <string>
#include <type_traits>

namespace pushgrasp {
namespace {

// libxml2 is loaded on the first SVG read, not linked: with the ICU it brings it would add about
// 2.3 ms to the start of every command, and only parts given as SVG need it. Its functions this file
// and svgpp's libxml2 policy call, by the names below (macros, so that the policy calls them too).
struct LibXml2 {
  decltype(&::xmlReadMemory) read_memory;
  decltype(&::xmlFreeDoc) free_doc;
  decltype(&::xmlGetLastError) last_error;
  decltype(&::xmlDocGetRootElement) root_element;
  decltype(&::xmlGetProp) get_prop;
  decltype(&::xmlGetLineNo) line_no;
  decltype(&::xmlSplitQName3) split_qname3;
  decltype(&::xmlNodeListGetString) node_list_string;
  xmlFreeFunc* free;  // (a variable of libxml2's: its deallocator)
};

const LibXml2& Xml() {
  static const LibXml2 lib = [] {
    void* handle = dlopen("libxml2.so.2", RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
      throw std::runtime_error(std::string("reading an SVG part needs libxml2 (libxml2.so.2), which could not be loaded: ") +
                               dlerror());
    auto get = [&](const char* name, auto* pointer) {
      void* symbol = dlsym(handle, name);
      if (symbol == nullptr) throw std::runtime_error(std::string("libxml2.so.2 has no ") + name);
      *pointer = reinterpret_cast<std::remove_pointer_t<decltype(pointer)>>(symbol);
    };
    LibXml2 l{};
    get("xmlReadMemory", &l.read_memory);
    get("xmlFreeDoc", &l.free_doc);
    get("xmlGetLastError", &l.last_error);
    get("xmlDocGetRootElement", &l.root_element);
    get("xmlGetProp", &l.get_prop);
    get("xmlGetLineNo", &l.line_no);
    get("xmlSplitQName3", &l.split_qname3);
    get("xmlNodeListGetString", &l.node_list_string);
    get("xmlFree", &l.free);
    return l;
  }();
  return lib;
}

}  // namespace
}  // namespace pushgrasp

#define xmlReadMemory (pushgrasp::Xml().read_memory)
#define xmlFreeDoc (pushgrasp::Xml().free_doc)
#define xmlGetLastError (pushgrasp::Xml().last_error)
#define xmlDocGetRootElement (pushgrasp::Xml().root_element)
#define xmlGetProp (pushgrasp::Xml().get_prop)
#define xmlGetLineNo (pushgrasp::Xml().line_no)
#define xmlSplitQName3 (pushgrasp::Xml().split_qname3)
#define xmlNodeListGetString (pushgrasp::Xml().node_list_string)
#define xmlFree (*pushgrasp::Xml().free)

#include <svgpp/policy/xml/libxml2.hpp>
#include <svgpp/svgpp.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "curves.h"
#include "pushgrasp/io/part_file.h"
#include "pushgrasp/evaluator/text.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp::io {
namespace {

namespace tag = svgpp::tag;

// The elliptical arc from `from` to `to` of SVG's endpoint form, in center form (SVG 1.1, F.6.5).
Curve SvgArc(const Vec2& from, double rx, double ry, double rotation_deg, bool large_arc, bool sweep_flag,
             const Vec2& to) {
  rx = std::abs(rx), ry = std::abs(ry);
  if (rx == 0 || ry == 0 || from == to) return Curve::Line(from, to);
  const double phi = rotation_deg * std::numbers::pi / 180;
  Eigen::Matrix2d rot;
  rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
  const Vec2 p = rot.transpose() * (0.5 * (from - to));
  const double lambda = p.x() * p.x() / (rx * rx) + p.y() * p.y() / (ry * ry);
  if (lambda > 1) rx *= std::sqrt(lambda), ry *= std::sqrt(lambda);  // too small radii grow to fit
  const double num = rx * rx * ry * ry - rx * rx * p.y() * p.y() - ry * ry * p.x() * p.x();
  const double den = rx * rx * p.y() * p.y() + ry * ry * p.x() * p.x();
  const double coef = (large_arc != sweep_flag ? 1 : -1) * std::sqrt(std::max(0.0, num / den));
  const Vec2 cp(coef * rx * p.y() / ry, -coef * ry * p.x() / rx);
  const Vec2 center = rot * cp + 0.5 * (from + to);
  const auto angle = [](const Vec2& a) { return std::atan2(a.y(), a.x()); };
  const double t0 = angle(Vec2((p.x() - cp.x()) / rx, (p.y() - cp.y()) / ry));
  const double t1 = angle(Vec2((-p.x() - cp.x()) / rx, (-p.y() - cp.y()) / ry));
  double sweep = t1 - t0;
  if (sweep_flag && sweep < 0) sweep += 2 * std::numbers::pi;
  if (!sweep_flag && sweep > 0) sweep -= 2 * std::numbers::pi;
  Curve c = Curve::Arc(center, rot * Vec2(rx, 0), rot * Vec2(0, ry), t0, sweep);
  c.start = from;  // exact, not recomputed
  c.end = to;
  return c;
}

// One context for the whole document: a stack of the open elements, each with its transform, whether
// it is chosen, and the chains it drew (kept until it closes, when its own transform is known).
class Collector {
 public:
  explicit Collector(std::string element_id) : element_id_(std::move(element_id)) {
    stack_.push_back({Affine(), element_id_.empty(), {}, "<svg>"});
  }

  void on_enter_element(tag::element::any) { stack_.push_back({Top().matrix, Top().chosen, {}, "an element"}); }
  void on_exit_element() {
    Element element = std::move(stack_.back());
    stack_.pop_back();
    if (!element.chosen) return;
    for (Chain& chain : element.chains) {
      chain.origin = element.name;
      Transform(element.matrix, &chain);
      chains.push_back(std::move(chain));
    }
  }
  void transform_matrix(const boost::array<double, 6>& m) {
    Affine local;
    local.m << m[0], m[2], m[1], m[3];
    local.t = Vec2(m[4], m[5]);
    Top().matrix = Top().matrix * local;
  }
  template <class Range>
  void set(tag::attribute::id, const Range& range) {
    const std::string id(boost::begin(range), boost::end(range));
    ids.insert(id);
    Top().name = "the element with id '" + id + "'";
    if (id == element_id_) Top().chosen = true;
  }

  void path_move_to(double x, double y, tag::coordinate::absolute) {
    Top().chains.emplace_back();
    at_ = start_ = Vec2(x, y);
  }
  void path_line_to(double x, double y, tag::coordinate::absolute) { Add(Curve::Line(at_, {x, y})); }
  void path_quadratic_bezier_to(double x1, double y1, double x, double y, tag::coordinate::absolute) {
    Curve c = Curve::Line(at_, {x, y});
    c.kind = Curve::Kind::kQuadratic;
    c.c1 = Vec2(x1, y1);
    Add(c);
  }
  void path_cubic_bezier_to(double x1, double y1, double x2, double y2, double x, double y, tag::coordinate::absolute) {
    Curve c = Curve::Line(at_, {x, y});
    c.kind = Curve::Kind::kCubic;
    c.c1 = Vec2(x1, y1);
    c.c2 = Vec2(x2, y2);
    Add(c);
  }
  void path_elliptical_arc_to(double rx, double ry, double rotation, bool large_arc, bool sweep, double x, double y,
                              tag::coordinate::absolute) {
    Add(SvgArc(at_, rx, ry, rotation, large_arc, sweep, {x, y}));
  }
  void path_close_subpath() {
    if (Top().chains.empty()) return;
    Chain& chain = Top().chains.back();
    if (!chain.curves.empty() && chain.curves.back().end == start_ && chain.curves.back().kind == Curve::Kind::kLine &&
        chain.curves.size() > 2)
      chain.repeated_closing = true;  // the path returned to its start by a line before the close
    if (at_ != start_) chain.curves.push_back(Curve::Line(at_, start_));
    chain.closed = true;
    at_ = start_;
    Top().chains.emplace_back();  // a command after the close starts a new subpath at the start
  }
  void path_exit() {}

  std::vector<Chain> chains;
  std::set<std::string> ids;

 private:
  struct Element {
    Affine matrix;  // its user coordinates to the root's
    bool chosen = false;
    std::vector<Chain> chains;
    std::string name;
  };
  Element& Top() { return stack_.back(); }
  void Add(const Curve& c) {
    if (Top().chains.empty()) Top().chains.emplace_back();
    if (c.start != c.end || c.kind != Curve::Kind::kLine) Top().chains.back().curves.push_back(c);
    at_ = c.end;
  }

  std::string element_id_;
  std::vector<Element> stack_;
  Vec2 at_{0, 0}, start_{0, 0};
};

using ProcessedElements =
    boost::mpl::set<tag::element::svg, tag::element::g, tag::element::path, tag::element::polygon, tag::element::polyline,
                    tag::element::rect, tag::element::circle, tag::element::ellipse, tag::element::line>::type;
using ProcessedAttributes = boost::mpl::insert<
    boost::mpl::insert<svgpp::traits::shapes_attributes_by_element, tag::attribute::transform>::type,
    tag::attribute::id>::type;

std::string Attribute(xmlNodePtr node, const char* name) {
  xmlChar* value = xmlGetProp(node, reinterpret_cast<const xmlChar*>(name));
  if (value == nullptr) return "";
  std::string text(reinterpret_cast<const char*>(value));
  xmlFree(value);
  return text;
}

std::string Where(const std::string& path, xmlNodePtr node) { return path + ":" + std::to_string(xmlGetLineNo(node)) + ": "; }

// The root's width or height in millimetres; nullopt if it has none or a relative one ("100%", "em",
// "ex"), which gives no size. Throws for a length that is not positive or has an unknown unit.
std::optional<double> LengthInMm(const std::string& path, xmlNodePtr root, const char* name) {
  const std::string text = Attribute(root, name);
  size_t b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return std::nullopt;
  const size_t e = text.find_last_not_of(" \t\r\n");
  if (text[b] == '+') ++b;  // from_chars takes no plus sign
  double number = 0;
  const auto [end, error] = std::from_chars(text.data() + b, text.data() + e + 1, number);
  std::string unit(end, text.data() + e + 1);
  unit.erase(0, unit.find_first_not_of(" \t"));
  const std::string quoted = std::string("the root <svg>'s ") + name + "=\"" + Excerpt(text) + "\"";
  if (error != std::errc() || !std::isfinite(number) || number <= 0)
    throw InputError(Where(path, root) + quoted + ": must be a positive length like 100mm");
  if (unit == "mm") return number;
  if (unit == "cm") return number * 10;
  if (unit == "in") return number * 25.4;
  if (unit == "pt") return number * 25.4 / 72;
  if (unit == "pc") return number * 25.4 / 6;
  if (unit == "px" || unit.empty()) return number * 25.4 / 96;
  if (unit == "%" || unit == "em" || unit == "ex") return std::nullopt;
  throw InputError(Where(path, root) + quoted + ": unknown unit '" + Excerpt(unit) +
                   "'; use mm, cm, in, pt, pc or px (or none: px)");
}

// The root's viewBox (min-x, min-y, width, height); nullopt if it has none. Throws for one that is not
// four finite numbers with a positive width and height.
std::optional<std::array<double, 4>> ViewBox(const std::string& path, xmlNodePtr root) {
  const std::string text = Attribute(root, "viewBox");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return std::nullopt;
  std::array<double, 4> box{};
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  const auto separator = [](char c) { return c == ' ' || c == ',' || c == '\t' || c == '\r' || c == '\n'; };
  size_t count = 0;
  bool valid = true;
  while (valid) {
    while (p < end && separator(*p)) ++p;
    if (p == end) break;
    double number = 0;
    const auto [next, error] = std::from_chars(p, end, number);
    valid = error == std::errc() && std::isfinite(number) && count < 4;
    if (valid) box[count++] = number;
    p = next;
  }
  if (!valid || count != 4 || !(box[2] > 0) || !(box[3] > 0))
    throw InputError(Where(path, root) + "the root <svg>'s viewBox=\"" + Excerpt(text) +
                     "\": must be four finite numbers, min-x min-y width height, with width and height > 0");
  return box;
}

// pushgrasp does not read a nested <svg> (its own viewport and viewBox would place what it draws):
// refuses one among what is drawn (inside the root and its groups).
void RefuseNestedSvg(const std::string& path, xmlNodePtr root) {
  std::vector<xmlNodePtr> open = {root};
  while (!open.empty()) {
    xmlNodePtr node = open.back();
    open.pop_back();
    for (xmlNodePtr child = node->children; child != nullptr; child = child->next) {
      if (child->type != XML_ELEMENT_NODE) continue;
      const std::string name(reinterpret_cast<const char*>(child->name));
      if (name == "svg")
        throw InputError(Where(path, child) + "a nested <svg> element: pushgrasp does not read nested svg; move its " +
                         "content into a <g> (with a transform for its placement)");
      if (name == "g") open.push_back(child);
    }
  }
}

}  // namespace

Drawing ReadSvg(const std::string& path, const PartFileOptions& options) {
  const std::string text = ReadWholeFile(path);
  const std::unique_ptr<xmlDoc, void (*)(xmlDocPtr)> doc(
      xmlReadMemory(text.data(), static_cast<int>(text.size()), path.c_str(), nullptr,
                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING),
      xmlFreeDoc);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path + ": empty file, not an SVG");
  if (!doc) {
    const xmlError* error = xmlGetLastError();
    std::string message = error && error->message ? error->message : "unreadable";
    while (!message.empty() && message.back() == '\n') message.pop_back();
    message = Excerpt(message);
    // libxml2 without XML_PARSE_HUGE (which would also lift its guards on entity expansion) takes at
    // most XML_MAX_TEXT_LENGTH characters in one attribute, and then reports only a tag left open.
    const std::string limit = text.size() > XML_MAX_TEXT_LENGTH
                                  ? "; an attribute (a path's d, a polygon's points) may be at most " +
                                        std::to_string(XML_MAX_TEXT_LENGTH) + " characters long: split it"
                                  : "";
    throw InputError(path + ":" + std::to_string(error ? error->line : 0) + ": malformed XML: " + message + limit);
  }
  xmlNodePtr root = xmlDocGetRootElement(doc.get());
  if (root == nullptr || std::string(reinterpret_cast<const char*>(root->name)) != "svg")
    throw InputError(path + ": not an SVG file: the root element is not <svg>");

  RefuseNestedSvg(path, root);

  // The unit: the root's width and height span its viewBox; without them a user unit is a CSS px.
  Drawing drawing;
  double sx = 25.4 / 96, sy = 25.4 / 96;
  Vec2 origin(0, 0);
  const std::optional<double> width = LengthInMm(path, root, "width");
  const std::optional<double> height = LengthInMm(path, root, "height");
  const std::optional<std::array<double, 4>> view_box = ViewBox(path, root);
  drawing.units_from = "CSS px (96 per inch): the root <svg> has no width and height with a viewBox";
  if (view_box) origin = Vec2((*view_box)[0], (*view_box)[1]);
  if (view_box && width && height) {
    sx = *width / (*view_box)[2], sy = *height / (*view_box)[3];
    drawing.units_from = "the root <svg>'s width=\"" + Attribute(root, "width") + "\" and height=\"" +
                         Attribute(root, "height") + "\" over its viewBox";
  } else if (options.file_units.empty()) {
    drawing.notes.push_back(
        "warning: the root <svg> states no size (width and height in mm, cm, in, pt, pc or px, with a viewBox), "
        "so one user unit is taken as a CSS px, 1/96 in = 0.2646 mm; if the drawing is in another unit, say so "
        "with part.file_units (--file-units), e.g. mm");
  }
  drawing.file_units = "mm";  // the mapping above goes to millimetres
  if (!options.file_units.empty()) sx = sy = 1;  // the caller scales: one user unit is one file unit
  Affine root_map;
  root_map.m << sx, 0, 0, -sy;  // y up
  root_map.t = Vec2(-sx * origin.x(), sy * origin.y());

  Collector collector(options.element_id);
  try {
    svgpp::document_traversal<svgpp::processed_elements<ProcessedElements>,
                              svgpp::processed_attributes<ProcessedAttributes>,
                              svgpp::basic_shapes_policy<svgpp::policy::basic_shapes::all_to_path>>::load_document(root,
                                                                                                                  collector);
  } catch (const std::exception& e) {
    throw InputError(path + ": invalid SVG: " + Excerpt(e.what()));
  }
  collector.on_exit_element();  // the root
  if (!options.element_id.empty() && !collector.ids.count(options.element_id)) {
    std::string known;
    for (const std::string& id : collector.ids) known += (known.empty() ? "'" : ", '") + id + "'";
    throw InputError(path + ": part.element_id: no element with id '" + options.element_id + "'; ids in the file: " +
                     (known.empty() ? "none" : known));
  }
  for (Chain& chain : collector.chains) Transform(root_map, &chain);
  drawing.chains = std::move(collector.chains);
  return drawing;
}

}  // namespace pushgrasp::io
