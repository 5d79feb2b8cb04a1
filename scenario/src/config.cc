// Loads a scenario YAML file into the libraries' plain structs: `--set` overrides, type and range
// checks, and error messages that name the file, the line and the key. Only this file knows YAML.
#include "pushgrasp/scenario/config.h"

#include <yaml-cpp/yaml.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/text.h"
#include "pushgrasp/evaluator/variation.h"
#include "pushgrasp/io/part_file.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

using Keys = std::vector<std::string>;

// The keys of a section as its map holds them, from its declaration: "friction.range" is the key
// `friction` (a map of its own keys).
template <typename Options>
Keys SectionKeysOf() {
  Keys keys;
  const Options options{};
  VisitConfigKeys(options, [&keys](const FieldSpec& spec, const auto&) {
    const std::string name(spec.key.substr(0, spec.key.find('.')));
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) keys.push_back(name);
  });
  return keys;
}

// The keys of `Options`' sub-map `map` ("friction" of uncertainty: range, std).
template <typename Options>
Keys SubKeysOf(const std::string& map) {
  Keys keys;
  const Options options{};
  VisitConfigKeys(options, [&](const FieldSpec& spec, const auto&) {
    if (spec.key.substr(0, spec.key.find('.')) == map && spec.key.find('.') != std::string_view::npos)
      keys.emplace_back(spec.key.substr(map.size() + 1));
  });
  return keys;
}

// Every section's name and known keys, in the file's order; unknown keys are errors with a
// suggestion of the nearest.
const std::vector<std::pair<std::string, Keys>>& Sections() {
  static const std::vector<std::pair<std::string, Keys>> sections = [] {
    std::vector<std::pair<std::string, Keys>> list;
    Keys part;
    for (const FieldSpec& spec : PartKeys())
      if (spec.record != FieldRecord::kDerived) part.emplace_back(spec.key);
    for (const std::string& key : SectionKeysOf<MassProperties>()) part.push_back(key);
    list.emplace_back("part", part);
    const Scenario scenario;
    VisitSections(scenario, [&](const char* name, const auto& options) {
      list.emplace_back(name, SectionKeysOf<std::remove_cvref_t<decltype(options)>>());
    });
    return list;
  }();
  return sections;
}

const Keys kTopKeys = [] {
  Keys keys = SectionKeysOf<Scenario>();  // units, accept_unusual_sizes
  for (const auto& [name, fields] : Sections()) keys.push_back(name);
  return keys;
}();
const Keys kPartFileKeys = [] {
  Keys keys;
  for (const FieldSpec& spec : PartFileKeys()) keys.emplace_back(spec.key);
  return keys;
}();
const Keys kCadKeys = SectionKeysOf<PartFileOptions>();  // only with a DXF or SVG part.file
const Keys kGripperKeys = SectionKeysOf<Gripper>();

const Keys* SectionKeys(const std::string& section) {
  for (const auto& [name, fields] : Sections())
    if (name == section) return &fields;
  return nullptr;  // "units" and "accept_unusual_sizes" are leaves
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string UnknownKeyMessage(const std::string& dotted, const std::string& name, const Keys& known) {
  const auto nearest = std::min_element(known.begin(), known.end(), [&](const auto& a, const auto& b) {
    return EditDistance(name, a) < EditDistance(name, b);
  });
  return "unknown key '" + dotted + "'; did you mean '" + *nearest + "'?";
}

std::string Join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// How a node looks in a message: its text if it is a scalar, else its kind.
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? "the string \"" + Excerpt(node.Scalar()) + "\"" : Excerpt(node.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

std::optional<double> ParseDouble(const YAML::Node& node) {
  if (!node.IsScalar() || node.Tag() == "!") return std::nullopt;  // quoted: a string, not a number
  std::string text = node.Scalar();
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  // YAML's spellings of the special values; they parse so that the message can say "finite".
  for (const char* nan : {".nan", ".NaN", ".NAN"})
    if (text == nan) return std::numeric_limits<double>::quiet_NaN();
  for (const char* inf : {".inf", ".Inf", ".INF"}) {
    if (text == inf) return std::numeric_limits<double>::infinity();
    if (text == std::string("-") + inf) return -std::numeric_limits<double>::infinity();
  }
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// One key of a map with its value; the key's node gives the line of the entry (a null value's own
// mark points past it).
struct Entry {
  YAML::Node key, value;
  std::string dotted;  // e.g. "gripper.friction"
  bool present() const { return value.IsDefined(); }
};

// A --set KEY=VALUE as messages quote it: long enough for a list of vertices, one line.
constexpr std::size_t kSetExcerptBytes = 200;

// Where nodes come from: one file, plus the --set overrides that replaced parts of its tree.
class Source {
 public:
  explicit Source(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  // Records that the nodes under `dotted` come from another file (the one-step form's --gripper).
  void FromFile(const std::string& dotted, const std::string& file) { files_.emplace_back(dotted, file); }

  // Records that `dotted` (and everything under it) now comes from `--set text`.
  void Override(const std::string& dotted, const std::string& text) {
    std::erase_if(overrides_, [&](const auto& o) { return Covers(dotted, o.first); });
    overrides_.emplace_back(dotted, "--set " + Excerpt(text, kSetExcerptBytes));
  }

  // "file:line", or "--set KEY=VALUE" if an override put the node there.
  std::string Where(const YAML::Node& node, const std::string& dotted) const {
    for (const auto& [key, text] : overrides_)
      if (Covers(key, dotted)) return text;
    std::string file = file_;
    for (const auto& [key, other] : files_)
      if (Covers(key, dotted)) file = other;
    const int line = node.IsDefined() ? node.Mark().line : -1;
    return line < 0 ? file : file + ":" + std::to_string(line + 1);
  }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& dotted,
                         const std::string& what) const {
    throw InputError(Where(node, dotted) + ": " + dotted + ": " + what);
  }
  [[noreturn]] void Fail(const Entry& entry, const std::string& what) const {
    Fail(entry.key, entry.dotted, what);
  }

 private:
  // True if `inner` is `outer` or lies under it ("part.vertices[3]" under "part.vertices").
  static bool Covers(const std::string& outer, const std::string& inner) {
    if (inner.compare(0, outer.size(), outer) != 0) return false;
    return inner.size() == outer.size() || inner[outer.size()] == '.' || inner[outer.size()] == '[';
  }

  std::string file_;
  std::vector<std::pair<std::string, std::string>> overrides_;  // (dotted key, "--set K=V")
  std::vector<std::pair<std::string, std::string>> files_;      // (dotted key, the file it came from)
};

// Checks that `map` (the section `prefix`, "" for the top level) is a map with only `known` keys,
// none repeated. A null section (`gripper:` with nothing under it) counts as empty.
void CheckSection(const Source& source, const YAML::Node& key, const YAML::Node& map,
                  const std::string& prefix, const Keys& known) {
  if (map.IsNull()) return;
  if (!map.IsMap()) {
    if (prefix.empty())
      throw InputError(source.Where(map, prefix) + ": expected a map of keys (" + known[0] + ", " +
                       known[1] + ", ...), got " + (map.IsScalar() ? "text that is not one" : Describe(map)));
    source.Fail(key, prefix, "must be a map of keys, got " + Describe(map));
  }
  std::set<std::string> seen;
  for (const auto& item : map) {
    const std::string name = item.first.IsScalar() ? item.first.Scalar() : "?";
    const std::string dotted = Join(prefix, name);
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(source.Where(item.first, dotted) + ": " + UnknownKeyMessage(dotted, name, known));
    if (!seen.insert(name).second) source.Fail(item.first, dotted, "key given twice");
  }
}

Entry Get(const YAML::Node& map, const std::string& prefix, const std::string& name) {
  Entry entry{YAML::Node(), YAML::Node(YAML::NodeType::Undefined), Join(prefix, name)};
  if (!map.IsMap()) return entry;
  for (const auto& item : map) {
    if (item.first.IsScalar() && item.first.Scalar() == name) {
      entry.key = item.first;
      entry.value = item.second;
      return entry;
    }
  }
  return entry;
}

enum class Bound { kAny, kNonNegative, kPositive };

double ReadNumber(const Source& source, const YAML::Node& where, const YAML::Node& value,
                  const std::string& dotted, Bound bound) {
  const char* valid = bound == Bound::kAny           ? "must be a finite number"
                      : bound == Bound::kNonNegative ? "must be a finite number >= 0"
                                                     : "must be a finite number > 0";
  const std::optional<double> number = ParseDouble(value);
  const bool ok = number && std::isfinite(*number) &&
                  (bound != Bound::kNonNegative || *number >= 0) &&
                  (bound != Bound::kPositive || *number > 0);
  if (!ok) source.Fail(where, dotted, std::string(valid) + ", got " + Describe(value));
  return *number;
}

// Reads an optional number; leaves `*out` (the struct default) alone if the key is absent.
void ReadNumber(const Source& source, const Entry& entry, Bound bound, double* out) {
  if (entry.present()) *out = ReadNumber(source, entry.key, entry.value, entry.dotted, bound);
}

// Reads an optional integer from `min` to `max` (the key's one range, as its flag states it too).
template <typename Int>
void ReadInteger(const Source& source, const Entry& entry, Int min, Int* out, Int max = std::numeric_limits<Int>::max()) {
  if (!entry.present()) return;
  const std::string text =
      entry.value.IsScalar() && entry.value.Tag() != "!" ? entry.value.Scalar() : "";
  Int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < min || value > max)
    source.Fail(entry, "must be an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got " +
                           Describe(entry.value));
  *out = value;
}

// A point [x, y]. `where` locates the whole point; elements are checked at their own lines.
Vec2 ReadPoint(const Source& source, const YAML::Node& where, const YAML::Node& value,
               const std::string& dotted) {
  if (!value.IsSequence() || value.size() != 2)
    source.Fail(where, dotted,
                "must be a list [x, y] of two finite numbers, got " +
                    (value.IsSequence() ? "a list of " + std::to_string(value.size()) : Describe(value)));
  Vec2 point;
  for (int i = 0; i < 2; ++i)
    point[i] = ReadNumber(source, value[i], value[i], dotted + "[" + std::to_string(i) + "]", Bound::kAny);
  return point;
}

std::string ReadString(const Source& source, const Entry& entry) {
  if (!entry.value.IsScalar()) source.Fail(entry, "must be a string, got " + Describe(entry.value));
  if (!IsUtf8(entry.value.Scalar())) source.Fail(entry, "must be UTF-8 text, got " + Describe(entry.value));
  return entry.value.Scalar();
}

// Reads an optional true/false.
void ReadBool(const Source& source, const Entry& entry, bool* out) {
  if (!entry.present()) return;
  const std::string text = entry.value.IsScalar() && entry.value.Tag() != "!" ? entry.value.Scalar() : "";
  if (text != "true" && text != "false") source.Fail(entry, "must be true or false, got " + Describe(entry.value));
  *out = text == "true";
}

// Reads an optional range [low, high] with low <= high.
void ReadRange(const Source& source, const Entry& entry, std::optional<Range>* out) {
  if (!entry.present()) return;
  const YAML::Node& value = entry.value;
  if (!value.IsSequence() || value.size() != 2)
    source.Fail(entry, "must be a list [low, high] of two finite numbers, got " +
                           (value.IsSequence() ? "a list of " + std::to_string(value.size()) : Describe(value)));
  const double low = ReadNumber(source, value[0], value[0], entry.dotted + "[0]", Bound::kAny);
  const double high = ReadNumber(source, value[1], value[1], entry.dotted + "[1]", Bound::kAny);
  if (low > high) source.Fail(entry, "must be [low, high] with low <= high, got [" + value[0].Scalar() + ", " + value[1].Scalar() + "]");
  *out = Range{low, high};
}

// Largest scenario or part file read: a 100,000-vertex outline takes ~3 MB.
constexpr std::size_t kMaxFileBytes = 64 << 20;

// Reads a whole file; `missing` is the whole message if it cannot be read. Only a regular file is
// opened (a FIFO would block the open).
std::string ReadText(const std::string& path, const std::string& missing) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(missing);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(missing);
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes)
      throw InputError(path + ": larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB; not a scenario or part file");
  }
  if (in.bad()) throw InputError(path + ": cannot read the file");
  // A file that says it has bytes but yields none (/proc/self/mem, an unreadable device) is unreadable.
  if (text.empty() && std::filesystem::file_size(path, error) > 0) throw InputError(path + ": cannot read the file");
  return text;
}

// Counts the YAML documents that have content, up to two, and where the second starts. yaml-cpp 0.7
// reports an endless run of empty documents after some malformed text (",0p": YAML::LoadAll never
// returns), so a document whose root is null does not count and the walk is bounded.
class DocumentCounter : public YAML::EventHandler {
 public:
  int documents = 0;
  YAML::Mark second;  // the second document's first content

  void OnDocumentStart(const YAML::Mark&) override { counted_ = false; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    if (depth_ > 0) Content(mark);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Content(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { Content(mark); }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Content(mark);
    ++depth_;
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Content(mark);
    ++depth_;
  }
  void OnMapEnd() override { --depth_; }

 private:
  void Content(const YAML::Mark& mark) {
    if (counted_) return;
    counted_ = true;
    if (++documents == 2) second = mark;
  }
  bool counted_ = false;
  int depth_ = 0;
};

// The one YAML document of `text`; `where` (the file, or "--set K=V" for a value) prefixes the
// messages. Malformed YAML in a file is reported at its line; a second document (after `---`) is
// refused rather than ignored.
YAML::Node ParseYaml(const std::string& text, const std::string& where, bool file) {
  constexpr int kMostDocumentsWalked = 1000;  // empty ones; the walk stops at the second with content
  YAML::Node document;
  DocumentCounter counter;
  try {
    document = YAML::Load(text);
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    for (int walked = 0; walked < kMostDocumentsWalked && counter.documents < 2 && parser.HandleNextDocument(counter);
         ++walked) {
    }
  } catch (const YAML::ParserException& e) {
    throw InputError(where + (file ? ":" + std::to_string(e.mark.line + 1) : "") + ": malformed YAML" +
                     (file ? "" : " value") + ": " + Excerpt(e.msg));
  }
  if (counter.documents > 1) {
    const int line = counter.second.line;
    throw InputError(where + (file && line >= 0 ? ":" + std::to_string(line + 1) : "") +
                     ": more than one YAML document (separated by ---); give one" + (file ? " document in a file" : " value"));
  }
  return document;
}

YAML::Node ParseFile(const std::string& path, const std::string& missing) {
  return ParseYaml(ReadText(path, missing), path, true);
}

// A list of [x, y] pairs; a last vertex repeating the first is dropped with a note.
Polygon ReadVertices(const Source& source, const YAML::Node& where, const YAML::Node& value,
                     const std::string& dotted, std::vector<std::string>* notes) {
  if (!value.IsSequence()) source.Fail(where, dotted, "must be a list of [x, y] pairs, got " + Describe(value));
  Polygon polygon;
  for (std::size_t i = 0; i < value.size(); ++i)
    polygon.push_back(ReadPoint(source, value[i], value[i], dotted + "[" + std::to_string(i) + "]"));
  if (DropRepeatedClosingVertex(&polygon))
    notes->push_back("note: " + source.Where(where, dotted) + ": " + dotted +
                     ": the last vertex repeats the first; dropped it");
  return polygon;
}

// The polygon under `vertices` and the optional `holes` (a list of such lists), validated by MakePart.
Part ReadPart(const Source& source, const Entry& vertices, const Entry& holes, const std::string& name,
              std::vector<std::string>* notes) {
  Polygon outline = ReadVertices(source, vertices.key, vertices.value, vertices.dotted, notes);
  std::vector<Polygon> hole_polygons;
  if (holes.present()) {
    if (!holes.value.IsSequence()) source.Fail(holes, "must be a list of vertex lists, got " + Describe(holes.value));
    for (std::size_t h = 0; h < holes.value.size(); ++h)
      hole_polygons.push_back(ReadVertices(source, holes.value[h], holes.value[h],
                                           holes.dotted + "[" + std::to_string(h) + "]", notes));
  }
  try {
    return MakePart(name, std::move(outline), std::move(hole_polygons));
  } catch (const InputError& e) {
    // MakePart knows nothing of files: add where and which key.
    const std::string what = e.what();
    if (holes.present() && what.rfind("hole ", 0) == 0) source.Fail(holes, what);
    source.Fail(vertices, what);
  }
}

template <typename Options>
Options ReadOptions(const Source& source, const Entry& section);

// A DXF or SVG part.file: its loops in the scenario's unit, the first the outline.
Part ReadCadPart(const Source& source, const Entry& section, const Entry& file, const std::string& path,
                 const std::string& name, const std::string& units, std::vector<std::string>* notes) {
  const PartFileOptions options = ReadOptions<PartFileOptions>(source, section);
  const std::string at = source.Where(file.key, file.dotted) + ": part.file: ";
  try {
    PartFile read = ReadPartFile(path, options, units);
    for (const std::string& note : read.notes) notes->push_back("note: " + path + ": " + note);
    std::vector<Polygon> holes(read.loops.begin() + 1, read.loops.end());
    return MakePart(name, std::move(read.loops.front()), std::move(holes));
  } catch (const InputError& e) {
    const std::string what = e.what(), named = what.rfind(path, 0) == 0 ? what : path + ": " + what;
    // In the one-step form the drawing is CONFIG itself: no part.file to point at.
    const bool itself = std::filesystem::path(path) == std::filesystem::path(source.file()).lexically_normal();
    throw InputError(itself ? named : at + named);
  }
}

// part: {name, vertices, holes} inline, or {file} naming a part file (relative to the scenario file):
// YAML, or DXF or SVG with the CAD keys. The part file's path goes to `*part_file`.
Part ReadPartSection(const Source& source, const YAML::Node& root, const std::string& units,
                     std::vector<std::string>* notes, std::string* part_file) {
  const Entry section = Get(root, "", "part");
  if (!section.present())
    throw InputError(source.Where(root, "part") + ": part: missing; give part.vertices or part.file");
  CheckSection(source, section.key, section.value, "part", *SectionKeys("part"));
  const Entry name = Get(section.value, "part", "name");
  const Entry vertices = Get(section.value, "part", "vertices");
  const Entry file = Get(section.value, "part", "file");
  if (vertices.present() == file.present())
    source.Fail(section, vertices.present() ? "give either vertices or file, not both"
                                            : "needs vertices (a list of [x, y] pairs) or file");
  const Entry holes = Get(section.value, "part", "holes");
  if (holes.present() && !vertices.present()) source.Fail(holes, "goes with part.vertices; a part file gives its own holes");
  const bool cad = file.present() && IsCadFile(file.value.IsScalar() ? file.value.Scalar() : "");
  for (const std::string& key : kCadKeys) {
    const Entry entry = Get(section.value, "part", key);
    if (entry.present() && !cad) source.Fail(entry, "goes with a DXF or SVG part.file only");
  }
  if (vertices.present())
    return ReadPart(source, vertices, holes, name.present() ? ReadString(source, name) : "part", notes);

  const std::string relative = ReadString(source, file);
  const std::filesystem::path base = std::filesystem::path(source.file()).parent_path();
  const std::string path = (base / relative).lexically_normal().string();
  *part_file = path;
  if (cad)
    return ReadCadPart(source, section, file, path,
                       name.present() ? ReadString(source, name) : std::filesystem::path(path).stem().string(), units,
                       notes);
  const YAML::Node part_root = ParseFile(
      path, source.Where(file.key, file.dotted) + ": part.file: cannot open file '" + path + "'");
  const Source part_source(path);
  CheckSection(part_source, part_root, part_root, "", kPartFileKeys);
  const Entry part_vertices = Get(part_root, "", "vertices");
  if (!part_vertices.present())
    throw InputError(part_source.Where(part_root, "") + ": vertices: missing (a list of [x, y] pairs)");
  // A name in the scenario wins over the part file's; without either, the file's stem.
  const Entry part_name = Get(part_root, "", "name");
  const std::string part_name_text = name.present()        ? ReadString(source, name)
                                     : part_name.present() ? ReadString(part_source, part_name)
                                                           : std::filesystem::path(path).stem().string();
  return ReadPart(part_source, part_vertices, Get(part_root, "", "holes"), part_name_text, notes);
}

// The entry of a declared key under `section`, "friction.range" inside the map `friction`.
Entry GetKey(const Entry& section, std::string_view key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string_view::npos) return Get(section.value, section.dotted, std::string(key));
  const Entry map = Get(section.value, section.dotted, std::string(key.substr(0, dot)));
  return Get(map.value, map.dotted, std::string(key.substr(dot + 1)));
}

// One declared key's value into its field, checked against its declaration (evaluator/fields.h):
// the messages say what the declaration allows.
void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, double* out) {
  const std::optional<double> number = ParseDouble(entry.value);
  if (!number || !InDeclaredRange(spec, *number))
    source.Fail(entry, "must be " + AllowedText<double>(spec) + ", got " + Describe(entry.value));
  *out = *number;
}

template <typename Int>
  requires(std::is_integral_v<Int> && !std::is_same_v<Int, bool>)
void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, Int* out) {
  const Int min = std::isfinite(spec.min) ? static_cast<Int>(spec.min) : std::numeric_limits<Int>::min();
  const Int max = std::isfinite(spec.max) ? static_cast<Int>(spec.max) : std::numeric_limits<Int>::max();
  ReadInteger(source, entry, min, out, max);
}

// The index of a choice's name, or a message naming the allowed ones.
std::size_t ReadChoice(const Source& source, const Entry& entry, const FieldSpec& spec) {
  const std::vector<std::string> names = spec.choices();
  const std::string text = entry.value.IsScalar() ? entry.value.Scalar() : "";
  const auto found = std::find(names.begin(), names.end(), text);
  if (found == names.end()) source.Fail(entry, "must be " + ChoicesText(spec) + ", got " + Describe(entry.value));
  return static_cast<std::size_t>(found - names.begin());
}

void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, bool* out) {
  if (spec.kind == FieldKind::kChoice) *out = ReadChoice(source, entry, spec) == 0;  // true is the first name
  else ReadBool(source, entry, out);
}

template <typename Enum>
  requires std::is_enum_v<Enum>
void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, Enum* out) {
  *out = static_cast<Enum>(ReadChoice(source, entry, spec));  // choices are in the enum's order (EnumNames)
}

void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, std::string* out) {
  *out = ReadString(source, entry);
  if (spec.choices != nullptr) ReadChoice(source, entry, spec);
}

// An optional value: null (`clearance: ~`, as a record writes an unset one) leaves it unset.
void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, std::optional<double>* out) {
  if (entry.value.IsNull()) return out->reset();
  double value = 0;
  ReadField(source, entry, spec, &value);
  *out = value;
}

void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, std::optional<Range>* out) {
  if (entry.value.IsNull()) return out->reset();
  ReadRange(source, entry, out);
  if ((*out)->low < spec.min) source.Fail(entry, RangeRuleText(spec));
}

template <typename Value, typename Get, typename Set>
void ReadField(const Source& source, const Entry& entry, const FieldSpec& spec, Accessor<Value, Get, Set>* out) {
  Value value = out->get();
  ReadField(source, entry, spec, &value);
  out->set(value);
}

// Reads every declared key of `options` that `section` gives (a map CheckSection has checked),
// checking each sub-map (uncertainty.friction) first; keys not given keep the struct's value.
template <typename Options>
void ReadFields(const Source& source, const Entry& section, Options* options) {
  if (!section.present()) return;
  std::set<std::string> maps_checked;
  VisitConfigKeys(*options, [&](const FieldSpec& spec, auto&& field) {
    if (const std::size_t dot = spec.key.find('.'); dot != std::string_view::npos) {
      const std::string map(spec.key.substr(0, dot));
      const Entry sub = Get(section.value, section.dotted, map);
      if (sub.present() && maps_checked.insert(map).second)
        CheckSection(source, sub.key, sub.value, sub.dotted, SubKeysOf<Options>(map));
    }
    const Entry entry = GetKey(section, spec.key);
    if (entry.present()) ReadField(source, entry, spec, &field);
  });
}

// Reports what an options struct's Validate() refuses at the field's key in `section` if the file
// gives it, else at the section.
void FailIfInvalid(const Source& source, const Entry& section, const FieldError& error) {
  if (!error) return;
  const Entry blamed = GetKey(section, error.field);
  if (blamed.present()) source.Fail(blamed, error.problem);
  source.Fail(section, error.message());
}

// An options section: its keys by their declaration, then what its Validate() says of them together.
template <typename Options>
Options ReadOptions(const Source& source, const Entry& section) {
  Options options;
  ReadFields(source, section, &options);
  FailIfInvalid(source, section, options.Validate());
  return options;
}

// Sizes usual for a part (its diameter) and for a parallel-jaw gripper (its max_opening), in metres:
// only to tell which of the two is in the wrong unit when they do not go together.
constexpr double kUsualPart[2] = {1e-3, 1}, kUsualOpening[2] = {2e-3, 1};

// The unit mix-up that makes a size `factor` times too large (below 1: too small), asked of `what`,
// if the factor is within 2 of a usual one (10: cm, 25.4: in, 1000: m against mm); else "".
std::string UnitHint(double factor, const std::string& what) {
  const std::pair<double, const char*> mixups[] = {{10, "cm"}, {25.4, "in"}, {1000, "m"}};
  const double f = factor >= 1 ? factor : 1 / factor;
  const auto* best = &mixups[0];
  for (const auto& m : mixups)
    if (std::abs(std::log(f / m.first)) < std::abs(std::log(f / best->first))) best = &m;
  if (std::abs(std::log(f / best->first)) > std::log(2.0)) return "";
  return factor >= 1 ? what + " in mm read as " + best->second + "?" : what + " in " + best->second + " read as mm?";
}

// " (KEY is not given: that is its default, V ...)" for a gripper key the scenario leaves out, else "".
std::string DefaultNote(const Entry& entry, double value, const std::string& units) {
  if (entry.present()) return "";
  std::ostringstream text;
  text << " (" << entry.dotted << " is not given: that is its default, " << value << " " << units << "; set it in the "
       << "gripper section or with --set " << entry.dotted << "=VALUE)";
  return text.str();
}

// A part and a gripper that cannot go together in the stated unit: the part less than 1/100 of the
// opening across, or wider than the opening in every direction. An error unless accept_unusual_sizes
// is true (then a note); it blames the part or the gripper by comparing each with usual sizes, and
// names a unit mix-up only if the sizes' ratio is near one.
void CheckSizes(const Source& source, const Entry& part_section, const Entry& gripper_section, const Entry& max_opening,
                const Scenario& scenario, std::vector<std::string>* notes) {
  const Part& part = scenario.part;
  const double d = part.diameter, opening = scenario.gripper.max_opening;
  double narrowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = part.hull.size(); i < n; ++i) {
    const Vec2 edge = part.hull[(i + 1) % n] - part.hull[i];
    narrowest = std::min(narrowest, Width(part.hull, Vec2(-edge.y(), edge.x()).normalized()));
  }
  const bool tiny = d < opening / 100, wide = narrowest > opening;
  if (!tiny && !wide) return;
  const double metre = scenario.units == "m" ? 1 : 1000;
  const auto usual = [&](double size, const double* range) { return size / metre >= range[0] && size / metre <= range[1]; };
  const bool part_usual = usual(d, kUsualPart), gripper_usual = usual(opening, kUsualOpening);
  const bool blame_part = !part_usual && gripper_usual, blame_gripper = part_usual && !gripper_usual;
  // How far from the usual fit the part is: an opening of about twice its diameter (for a tiny part),
  // a narrowest width of about half the opening (for a wide one).
  const double factor = 2 * (tiny ? d : narrowest) / opening;
  const std::string& u = scenario.units;
  const auto ratio = [](double r) { return r >= 10 ? std::to_string(std::llround(r)) : (std::ostringstream() << std::setprecision(3) << r).str(); };
  std::ostringstream text;
  if (tiny)
    text << "the part is " << d << " " << u << " across, " << ratio(opening / d) << " times less than "
         << "gripper.max_opening (" << opening << " " << u << ")";
  else
    text << "the part is wider than gripper.max_opening (" << opening << " " << u << ") in every direction: its "
         << "narrowest width, " << narrowest << " " << u << ", is " << ratio(narrowest / opening)
         << " times the opening, so no grasp can close on it";
  text << DefaultNote(max_opening, opening, u);
  std::string hint;
  if (blame_part) hint = UnitHint(factor, "is the part");
  else if (blame_gripper) hint = UnitHint(1 / factor, "are the gripper's sizes");
  else if (const std::string h = UnitHint(factor, "is the part"); !h.empty()) hint = h + " (or the gripper the other way)";
  text << (hint.empty() ? "." : "; " + hint);
  text << " Check units, part.file_units or the drawing's unit; if these sizes are right, set "
       << "accept_unusual_sizes: true (or --set accept_unusual_sizes=true)";
  if (scenario.accept_unusual_sizes) {
    notes->push_back("note: accept_unusual_sizes: " + text.str().substr(0, text.str().find(" Check units")));
    return;
  }
  if (blame_part) {  // at the key that gave the part
    const Entry vertices = Get(part_section.value, "part", "vertices");
    source.Fail(vertices.present() ? vertices : Get(part_section.value, "part", "file"), text.str());
  }
  if (blame_gripper) source.Fail(max_opening.present() ? max_opening.key : gripper_section.key, max_opening.dotted, text.str());
  throw InputError(source.file() + ": " + text.str());
}

// Applies one "dotted.key=value" override to the tree, checking the key against the known keys.
void ApplyOverride(YAML::Node& root, const std::string& text, Source& source) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0)
    throw InputError("--set " + Excerpt(text, kSetExcerptBytes) +
                     ": expected KEY=VALUE with a dotted key, e.g. --set gripper.friction=0.3");
  const std::string key = text.substr(0, equals);
  const std::string value_text = text.substr(equals + 1);

  const std::size_t dot = key.find('.');
  const std::string section = key.substr(0, dot);
  const std::string field = dot == std::string::npos ? "" : key.substr(dot + 1);
  const auto fail = [&](const std::string& what) {
    throw InputError("--set " + Excerpt(text, kSetExcerptBytes) + ": " + what);
  };
  if (std::find(kTopKeys.begin(), kTopKeys.end(), section) == kTopKeys.end())
    fail(UnknownKeyMessage(key, section, kTopKeys));
  const Keys* fields = SectionKeys(section);
  if (dot != std::string::npos) {
    if (fields == nullptr) fail("unknown key '" + key + "'; '" + section + "' has no sub-keys");
    if (std::find(fields->begin(), fields->end(), field) == fields->end())
      fail(UnknownKeyMessage(key, field, *fields));
  }

  YAML::Node value = ParseYaml(value_text, "--set " + Excerpt(text, kSetExcerptBytes), false);

  if (field.empty()) {
    root[section] = value;
  } else {
    const Entry existing = Get(root, "", section);
    if (!existing.present() || existing.value.IsNull()) root[section] = YAML::Node(YAML::NodeType::Map);
    // The file's own section must be a map before a key can go into it.
    CheckSection(source, existing.key, root[section], section, *fields);
    YAML::Node map = root[section];
    map[field] = value;
    // The part comes from either vertices or a file: setting one drops the other.
    if (section == "part" && field == "vertices") {
      map.remove(std::string("file"));
      for (const std::string& key : kCadKeys) map.remove(key);
    }
    if (section == "part" && field == "file") {
      map.remove(std::string("vertices"));
      map.remove(std::string("holes"));
      map.remove(std::string("name"));
    }
  }
  source.Override(key, text);
}

// A DXF or SVG by its first bytes, for saying what a file given as a scenario is; else nullptr.
const char* DrawingKind(std::string_view text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (start == std::string_view::npos) return nullptr;
  text.remove_prefix(start);
  if (text.substr(0, 1) == "<") return "an SVG or other XML file";
  if (text.substr(0, 1) == "0" && text.substr(1, 20).find("SECTION") != std::string_view::npos) return "a DXF drawing";
  return nullptr;
}

// A part file (part YAML: name, vertices, holes), not a scenario.
bool IsPartYaml(const YAML::Node& root) {
  if (!root.IsMap() || !Get(root, "", "vertices").present()) return false;
  for (const auto& item : root)
    if (!item.first.IsScalar() ||
        std::find(kPartFileKeys.begin(), kPartFileKeys.end(), item.first.Scalar()) == kPartFileKeys.end())
      return false;
  return true;
}

// True if some top-level key of `root` (a map) is a scenario's, or a misspelling of one: only then is
// the file taken for a scenario and its keys quoted in messages.
bool LooksLikeScenario(const YAML::Node& root) {
  for (const auto& item : root) {
    if (!item.first.IsScalar()) continue;
    for (const std::string& key : kTopKeys)
      if (EditDistance(item.first.Scalar().substr(0, 40), key) <= 2) return true;
  }
  return false;
}

// How to use a part or a drawing given where a scenario belongs.
std::string OneStepHint(const std::string& path) {
  return "plan it with `pushgrasp plan " + path + " --gripper GRIPPER.yaml` (GRIPPER.yaml: jaw_length, " +
         "jaw_thickness, max_opening, friction and optionally units; default uncertainty), or name it as part.file " +
         "in a scenario (configs/README.md)";
}

// The tree of the one-step form: CONFIG is a part (a DXF or SVG drawing, or a part YAML file) and
// --gripper a YAML map of the gripper's keys (and optionally `units`); the rest takes its defaults.
YAML::Node OneStepTree(const std::string& path, const std::string& gripper_file, Source* source) {
  if (!IsCadFile(path) && !IsPartYaml(ParseFile(path, path + ": cannot open file")))
    throw InputError("--gripper " + gripper_file + ": goes with a part as CONFIG (a DXF or SVG drawing, or a part " +
                     "file with vertices); " + path + " is not one. A scenario has its own gripper section (or " +
                     "--set gripper.KEY=VALUE)");
  YAML::Node gripper = ParseFile(gripper_file, "--gripper " + gripper_file + ": cannot open file");
  const Source gripper_source(gripper_file);
  Keys known = kGripperKeys;
  known.push_back("units");
  if (!gripper.IsMap())
    throw InputError(gripper_file + ": expected a map of the gripper's keys (jaw_length, jaw_thickness, max_opening, " +
                     "friction, tip_radius) and optionally units");
  CheckSection(gripper_source, gripper, gripper, "", known);
  YAML::Node root(YAML::NodeType::Map);
  if (const Entry units = Get(gripper, "", "units"); units.present()) {
    root["units"] = units.value;
    gripper.remove(std::string("units"));
  }
  root["part"]["file"] = std::filesystem::path(path).filename().string();
  root["gripper"] = gripper;
  source->FromFile("units", gripper_file);
  source->FromFile("gripper", gripper_file);
  return root;
}

// The scenario file's tree; a file that is no scenario is said to be what it is, unquoted.
YAML::Node ScenarioTree(const std::string& path, const Source& source) {
  const std::string text = ReadText(path, path + ": cannot open file");
  if (IsCadFile(path))
    throw InputError(path + ": a DXF or SVG drawing, not a scenario (a YAML file); " + OneStepHint(path));
  if (const char* kind = DrawingKind(text))
    throw InputError(path + ": " + kind + ", not a scenario (a YAML file); a drawing's name must end in .dxf or " +
                     ".svg; " + OneStepHint(path));
  if (text.find('\0') != std::string::npos) throw InputError(path + ": a binary file, not a scenario (a YAML text file)");
  YAML::Node root = ParseYaml(text, path, true);
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);  // an empty file: part will be missing
  if (IsPartYaml(root)) throw InputError(path + ": a part file (name, vertices, holes), not a scenario; " + OneStepHint(path));
  const std::string expected = ":1: expected a map of keys (units, part, gripper, grasp, ...; configs/README.md), got ";
  if (root.IsScalar()) throw InputError(path + expected + "text that is not a scenario");
  if (!root.IsMap()) throw InputError(path + expected + Describe(root));
  if (!LooksLikeScenario(root))
    throw InputError(path + expected + "a map none of whose keys is a scenario's: not a scenario");
  CheckSection(source, root, root, "", kTopKeys);
  return root;
}

// The scenario of a tree (a file's after its overrides, or a record's): every section read by its
// declaration, then the rules between keys and sections.
Scenario ReadScenario(const YAML::Node& root, const Source& source, const std::string& path,
                      const ScenarioRequest& request) {
  Scenario scenario;
  scenario.path = path;
  scenario.gripper_file = request.gripper_file;
  if (!request.gripper_file.empty() && !Get(root, "", "uncertainty").present())
    scenario.notes.push_back("note: no pose uncertainty (uncertainty.* are 0): a grasp that holds at the nominal pose "
                             "scores 1; give it with --set uncertainty.position_std=S --set "
                             "uncertainty.orientation_std_deg=A");
  const auto section = [&](const std::string& name) {
    const Entry entry = Get(root, "", name);
    if (entry.present()) CheckSection(source, entry.key, entry.value, name, *SectionKeys(name));
    return entry;
  };
  const auto get = [&](const Entry& s, const char* name) { return Get(s.value, s.dotted, name); };

  ReadFields(source, Entry{root, root, ""}, &scenario);  // units, accept_unusual_sizes

  scenario.part = ReadPartSection(source, root, scenario.units, &scenario.notes, &scenario.part_file);
  ReadFields(source, Get(root, "", "part"), &scenario.part.mass_properties);
  scenario.part.mass_properties.metres_per_unit = scenario.units == "m" ? 1 : 0.001;
  // The sections' shapes before what their values say together.
  const Entry grasp = section("grasp");
  scenario.grasp_given = grasp.present();
  if (!grasp.present() && request.grasp_required)
    throw InputError(source.Where(root, "grasp") + ": grasp: missing; " +
                     (request.command.empty() ? "this" : request.command) +
                     " needs the grasp: add a grasp section with center: [x, y], angle_deg and opening (each may be " +
                     "left out: `grasp: {}` grasps across the centroid at 0 degrees, fully open), e.g. --set " +
                     "'grasp={angle_deg: 0}'; or let `pushgrasp plan` find the best grasp");

  const Entry gripper = section("gripper");
  Gripper& g = scenario.gripper;
  if (scenario.units == "m") {  // the defaults are a gripper's sizes in mm, in either unit
    g.jaw_length /= 1000;
    g.jaw_thickness /= 1000;
    g.max_opening /= 1000;
  }
  ReadFields(source, gripper, &g);
  if (const Entry tip = get(gripper, "tip_radius"); tip.present()) {
    if (g.tip_radius >= g.jaw_thickness || g.tip_radius > 0.5 * g.jaw_length)
      source.Fail(tip, "must be less than gripper.jaw_thickness and at most half gripper.jaw_length, got " +
                           Describe(tip.value));
  } else if (g.tip_radius = DefaultTipRadius(g.jaw_thickness); g.tip_radius > 0.5 * g.jaw_length) {
    std::ostringstream what;
    what << "not given, so it is its default, a tenth of gripper.jaw_thickness (" << g.tip_radius
         << "), which is more than half gripper.jaw_length (" << g.jaw_length << "): set gripper.tip_radius to at most "
         << 0.5 * g.jaw_length << " in the gripper section or with --set gripper.tip_radius=VALUE";
    source.Fail(gripper.key, "gripper.tip_radius", what.str());
  }
  const std::size_t notes_before = scenario.notes.size();
  CheckSizes(source, Get(root, "", "part"), gripper, get(gripper, "max_opening"), scenario, &scenario.notes);
  try {  // what Box2D can simulate, reported at the key if this file gives it
    ValidateForSimulation(scenario.part, g);
  } catch (const InputError& e) {
    std::string what = e.what();
    const std::string& key = e.field();
    // A size out of range after accept_unusual_sizes: say what was accepted.
    if (scenario.notes.size() > notes_before) what += " (" + scenario.notes.back() + ")";
    const bool gripper_key = key.rfind("gripper.", 0) == 0;
    const Entry entry = gripper_key ? get(gripper, key.substr(8).c_str())
                                    : Entry{YAML::Node(), YAML::Node(YAML::NodeType::Undefined), key};
    if (entry.present()) source.Fail(entry, what.substr(key.size() + 2));
    if (gripper_key) {  // a default the file never set: say so, and how to set it
      const double value = key == "gripper.jaw_length" ? g.jaw_length : key == "gripper.jaw_thickness" ? g.jaw_thickness
                           : key == "gripper.max_opening" ? g.max_opening : g.tip_radius;
      source.Fail(gripper.key, key, what.substr(key.size() + 2) + DefaultNote(entry, value, scenario.units));
    }
    throw InputError(source.file() + ": " + what);
  }

  Grasp& grasp_out = scenario.grasp;
  grasp_out.center = scenario.part.centroid;  // default: grasp across the centroid
  if (const Entry center = get(grasp, "center"); center.present())
    grasp_out.center = ReadPoint(source, center.key, center.value, center.dotted);
  double angle_deg = 0;
  ReadNumber(source, get(grasp, "angle_deg"), Bound::kAny, &angle_deg);
  grasp_out.angle = angle_deg * kDegree;
  grasp_out.opening = g.max_opening;  // default: fully open
  if (const Entry opening = get(grasp, "opening"); opening.present()) {
    const std::optional<double> number = ParseDouble(opening.value);
    if (!number || !std::isfinite(*number) || *number <= 0 || *number > g.max_opening) {
      std::ostringstream valid;
      valid << "must be a finite number > 0 and <= gripper.max_opening (" << g.max_opening << "), got "
            << Describe(opening.value);
      source.Fail(opening, valid.str());
    }
    grasp_out.opening = *number;
  }

  const Entry uncertainty = section("uncertainty");
  Uncertainty& u = scenario.uncertainty;
  ReadFields(source, uncertainty, &u);
  FailIfInvalid(source, uncertainty, UncertaintyError(u));
  if (u.VariesShape()) {  // a rule between the uncertainty and the part
    const Entry given = GetKey(uncertainty, u.shape_std > 0 ? "shape_tolerance.std" : "shape_tolerance.bound");
    const double tolerance = u.shape_std > 0 ? u.shape_std : u.shape_bound, thinnest = ThinnestFeature(scenario.part.outline);
    if (tolerance > 0.5 * thinnest) {
      std::ostringstream valid;
      valid << "must be at most half the part's thinnest feature (" << thinnest << ", so <= " << 0.5 * thinnest
            << "), got " << tolerance << "; a larger tolerance folds the outline";
      source.Fail(given, valid.str());
    }
  }

  ReadFields(source, section("evaluation"), &scenario.evaluation);
  scenario.simulation = ReadOptions<SimulationOptions>(source, section("simulation"));
  scenario.simulation.success = SuccessFromString(scenario.evaluation.success);  // "auto": none
  if (const FieldError error = ValidateLift(scenario.part, scenario.gripper, scenario.simulation)) {
    const std::size_t dot = error.field.find('.');  // "part.thickness": at the key if given
    const Entry blamed = Get(Get(root, "", error.field.substr(0, dot)).value, error.field.substr(0, dot),
                             error.field.substr(dot + 1));
    if (blamed.present()) source.Fail(blamed, error.problem);
    throw InputError(source.file() + ": " + error.message());
  }
  if (scenario.simulation.collision_tolerance > 0) {
    try {  // the simplified outline must be one the simulation can take: said at the key
      const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    } catch (const InputError& e) {
      const std::string key = "simulation.collision_tolerance", what = e.what();
      const Entry entry = Get(Get(root, "", "simulation").value, "simulation", "collision_tolerance");
      source.Fail(entry, what.rfind(key + ": ", 0) == 0 ? what.substr(key.size() + 2) : "simplified, " + what);
    }
  }
  scenario.candidates = ReadOptions<CandidateOptions>(source, section("candidates"));
  scenario.planner = ReadOptions<PlannerOptions>(source, section("planner"));
  scenario.refine = ReadOptions<RefineOptions>(source, section("refine"));
  scenario.plan = ReadOptions<PlanOptions>(source, section("plan"));
  for (const char* name : {"planner", "refine", "plan"})
    if (const Entry entry = Get(root, "", name); entry.present() && entry.value.IsMap())
      for (const auto& key : entry.value) {
        const std::string dotted = std::string(name) + "." + key.first.as<std::string>();
        scenario.places[dotted] = source.Where(key.first, dotted);
      }
  return scenario;
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides,
                      const ScenarioRequest& request) {
  // The path goes into JSON output, which holds only UTF-8.
  if (!IsUtf8(path)) throw InputError(Excerpt(path) + ": the scenario's path is not UTF-8; rename the file");
  Source source(path);
  YAML::Node root = request.gripper_file.empty() ? ScenarioTree(path, source)
                                                 : OneStepTree(path, request.gripper_file, &source);
  for (const std::string& text : overrides) ApplyOverride(root, text, source);
  return ReadScenario(root, source, path, request);
}

std::vector<std::string> DerivedRecordKeys() {
  std::vector<std::string> keys = {"seed", "refine.enabled"};
  for (const FieldSpec& spec : PartKeys())
    if (spec.record == FieldRecord::kDerived) keys.push_back("part." + std::string(spec.key));
  return keys;
}

Scenario ScenarioFromRecord(const std::string& text, const std::string& where) {
  YAML::Node root = ParseYaml(text, where, true);
  if (!root.IsMap()) throw InputError(where + ": expected a map of the scenario's keys (a record's `effective`)");
  for (const std::string& key : DerivedRecordKeys()) {
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) root.remove(key);
    else if (YAML::Node section = root[key.substr(0, dot)]; section.IsMap()) section.remove(key.substr(dot + 1));
  }
  const Source source(where);
  CheckSection(source, root, root, "", kTopKeys);
  ScenarioRequest request;
  request.grasp_required = false;
  return ReadScenario(root, source, where, request);
}

std::vector<std::string> ScenarioKeys() {
  std::vector<std::string> keys;
  const Scenario scenario;
  const auto add = [&keys](const std::string& section) {
    return [&keys, section](const FieldSpec& spec, const auto&) { keys.push_back(Join(section, std::string(spec.key))); };
  };
  VisitConfigKeys(scenario, add(""));
  for (const FieldSpec& spec : PartKeys())
    if (spec.record != FieldRecord::kDerived) keys.push_back("part." + std::string(spec.key));
  VisitConfigKeys(scenario.part.mass_properties, add("part"));
  VisitSections(scenario, [&](const char* name, const auto& options) { VisitConfigKeys(options, add(name)); });
  return keys;
}

namespace {

// A default as the key table states it: a choice by its name, an unset optional as "unset".
template <typename T>
std::string DefaultText(const FieldSpec& spec, const T& field) {
  if constexpr (kIsAccessor<T>) {
    return DefaultText(spec, field.get());
  } else if constexpr (std::is_same_v<T, bool>) {
    if (spec.kind == FieldKind::kChoice) return "`" + spec.choices()[field ? 0 : 1] + "`";
    return field ? "`true`" : "`false`";
  } else if constexpr (std::is_enum_v<T>) {
    return "`" + std::string(ToString(field)) + "`";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return field.empty() ? "—" : "`" + field + "`";
  } else if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<Range>>) {
    return field ? "set" : "unset";
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return "—";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(field);
  } else {
    return FieldNumberText(field);
  }
}

// What the table says is valid: the declared range, the choices.
template <typename T>
std::string ValidText(const FieldSpec& spec) {
  switch (spec.kind) {
    case FieldKind::kChoice: return ChoicesText(spec);
    case FieldKind::kBool: return "`true` or `false`";
    case FieldKind::kText: return "UTF-8 text";
    case FieldKind::kRange: return "[low, high], " + RangeRuleText(spec).substr(std::string("must be [low, high] with ").size());
    case FieldKind::kPoint: return "[x, y], finite";
    case FieldKind::kPolygon: return "a list of [x, y]";
    case FieldKind::kPolygons: return "a list of vertex lists";
    case FieldKind::kInteger:
      if constexpr (std::is_integral_v<T>) return AllowedText<T>(spec);
      return AllowedText<std::int64_t>(spec);
    case FieldKind::kNumber: return AllowedText<double>(spec);
  }
  return "";
}

std::string Row(const std::string& key, const FieldSpec& spec, const std::string& default_text, const std::string& valid) {
  return "| `" + key + "` | " + std::string(spec.doc) + " | " + (spec.unit.empty() ? "—" : std::string(spec.unit)) +
         " | " + default_text + " | " + valid + " |\n";
}

}  // namespace

std::string ScenarioKeyTable() {
  const std::string header = "| key | meaning | unit | default | valid |\n|---|---|---|---|---|\n";
  std::string table = header;
  const Scenario scenario;
  const auto rows = [&table](const std::string& section) {
    return [&table, section](const FieldSpec& spec, const auto& field) {
      using T = std::remove_cvref_t<decltype(field)>;
      // The grasp's center and opening default to the part's centroid and the gripper's opening (doc).
      const bool follows = section == "grasp" && spec.key != "angle_deg";
      table += Row(Join(section, std::string(spec.key)), spec, follows ? "—" : DefaultText(spec, field),
                   ValidText<typename FieldValue<T>::type>(spec));
    };
  };
  VisitConfigKeys(scenario, rows(""));
  table += "\n" + header;
  for (const FieldSpec& spec : PartKeys()) {
    const std::string record = spec.record == FieldRecord::kDerived ? " (recorded only)" : "";
    table += Row("part." + std::string(spec.key), spec, "—", ValidText<double>(spec) + record);
  }
  VisitConfigKeys(scenario.part.mass_properties, rows("part"));
  VisitSections(scenario, [&](const char* name, const auto& options) {
    table += "\n" + header;
    VisitConfigKeys(options, rows(name));
  });
  return table;
}

std::string SensorsKeyTable() {
  std::string table = "| key | meaning | unit | default | valid |\n|---|---|---|---|---|\n";
  const auto rows = [&table](const std::string& prefix) {
    return [&table, prefix](const FieldSpec& spec, const auto& field) {
      using T = std::remove_cvref_t<decltype(field)>;
      table += Row(prefix + std::string(spec.key), spec, DefaultText(spec, field), ValidText<typename FieldValue<T>::type>(spec));
    };
  };
  const SensorsFile file;
  VisitConfigKeys(file, rows(""));
  const SensorOption sensor;
  VisitConfigKeys(sensor, rows("sensors[]."));
  return table;
}

SensorsFile LoadSensors(const std::string& path) {
  Keys top = SectionKeysOf<SensorsFile>();
  top.insert(top.begin(), "sensors");
  const YAML::Node root = ParseFile(path, "--sensors " + path + ": cannot open the file");
  const Source source(path);
  if (!root.IsMap()) throw InputError(path + ": expected a map with sensors (a list), pick_time_s, retry_time_s");
  CheckSection(source, root, root, "", top);
  SensorsFile file;
  ReadFields(source, Entry{root, root, ""}, &file);
  const Entry list = Get(root, "", "sensors");
  if (!list.present()) throw InputError(path + ": sensors: missing; give a list of {name, position_std, orientation_std_deg}");
  if (!list.value.IsSequence() || list.value.size() == 0)
    source.Fail(list, "must be a non-empty list of {name, position_std, orientation_std_deg}, got " + Describe(list.value));
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.value.size(); ++i) {
    const YAML::Node item = list.value[i];
    const std::string prefix = "sensors[" + std::to_string(i) + "]";
    CheckSection(source, item, item, prefix, SectionKeysOf<SensorOption>());
    if (!item.IsMap()) source.Fail(item, prefix, "must be a map {name, position_std, orientation_std_deg}");
    const auto get = [&](const char* name) { return Get(item, prefix, name); };
    // Every key is required but sensing_time_s. No silent default for along_axis_std either: the
    // scenario's along-axis error rarely fits another sensor (docs/tradeoff.md).
    const std::string along_missing =
        "missing: give the sensor's position std along the closing axis, in the scenario's unit "
        "(a camera's is its position_std; 0: none)";
    SensorOption sensor;
    VisitConfigKeys(sensor, [&](const FieldSpec& spec, const auto&) {
      const std::string key(spec.key);
      if (key != "sensing_time_s" && !get(key.c_str()).present())
        source.Fail(item, prefix + "." + key, key == "along_axis_std" ? along_missing : "missing");
    });
    ReadFields(source, Entry{item, item, prefix}, &sensor);
    if (!sensor.along_axis_std) source.Fail(get("along_axis_std"), along_missing);  // given as null
    if (sensor.name.empty() || sensor.name.find_first_of(",\"\n") != std::string::npos || !names.insert(sensor.name).second)
      source.Fail(get("name"), "must be a non-empty name without commas or quotes, used by no other sensor, got '" +
                                   sensor.name + "'");
    file.sensors.push_back(sensor);
  }
  return file;
}
}  // namespace pushgrasp
