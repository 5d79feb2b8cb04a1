// `pushgrasp part FILE`: reads a part from a DXF or SVG file (io/part_file.h), prints what was read —
// loops, vertex counts, area, centroid, diameter, units — and optionally writes it as a part YAML file
// (for part.file) and draws it.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli.h"
#include "output_files.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/io/part_file.h"

namespace pushgrasp {
namespace {

struct PartArgs {
  std::string file, out, picture, name, units = "mm";
  PartFileOptions options;
};

// The shortest text that reads back as the same double, so that the YAML gives the same part.
std::string Exact(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string VertexList(const Polygon& polygon) {
  std::string text = "[";
  for (std::size_t i = 0; i < polygon.size(); ++i)
    text += (i ? ", [" : "[") + Exact(polygon[i].x()) + ", " + Exact(polygon[i].y()) + "]";
  return text + "]";
}

void WritePartYaml(std::ostream& out, const Part& part, const PartArgs& args) {
  out << "# Read from " << args.file << " by pushgrasp part; lengths in " << args.units
      << " (the scenario's units must match).\n";
  out << "name: " << part.name << "\n";
  out << "vertices: " << VertexList(part.outline) << "\n";
  if (!part.holes.empty()) {
    out << "holes:\n";
    for (const Polygon& hole : part.holes) out << "  - " << VertexList(hole) << "\n";
  }
}

int RunPart(const PartArgs& args) {
  if (args.units != "mm" && args.units != "m") throw InputError("--units " + args.units + ": must be mm or m");
  if (!IsCadFile(args.file)) throw InputError(args.file + ": pushgrasp part reads .dxf and .svg files");
  if (!args.picture.empty()) RequireImageFormat("--picture", args.picture);
  if (const FieldError error = args.options.Validate())
    throw InputError((error.field == "chord_tolerance" ? "--chord-tolerance: " : "--file-units: ") + error.message());
  // Checked before the reading: never the drawing itself, and writable.
  OutputSet outputs({args.file});
  std::ostream* yaml = args.out.empty() || !WritesOutput() ? nullptr : &outputs.Open("--out", args.out);
  const std::string picture = args.picture.empty() || !WritesOutput() ? "" : outputs.Add("--picture", args.picture);
  PartFile read = ReadPartFile(args.file, args.options, args.units);
  std::vector<Polygon> holes(read.loops.begin() + 1, read.loops.end());
  const std::string name = args.name.empty() ? std::filesystem::path(args.file).stem().string() : args.name;
  Part part;
  try {
    part = MakePart(name, read.loops.front(), std::move(holes));
  } catch (const InputError& e) {
    throw InputError(args.file + ": " + e.what());
  }
  if (!WritesOutput()) return kExitOk;
  for (const std::string& note : read.notes) std::cerr << "pushgrasp: note: " << args.file << ": " << note << "\n";

  const char* u = args.units.c_str();
  std::printf("part:          %s, from %s\n", part.name.c_str(), args.file.c_str());
  std::printf("units:         %s (the file in %s: %s)\n", u, read.file_units.c_str(), read.units_from.c_str());
  std::printf("loops:         %zu: the outline, %zu vertices", read.loops.size(), part.outline.size());
  for (std::size_t h = 0; h < part.holes.size(); ++h) std::printf("; hole %zu, %zu vertices", h, part.holes[h].size());
  std::printf("\ncurves:        %d flattened into %d vertices, chord tolerance %.6g %s\n", read.curves,
              read.curve_vertices, read.chord_tolerance, u);
  std::printf("area:          %.6g %s²\n", part.area, u);
  std::printf("centroid:      (%.6g, %.6g) %s\n", part.centroid.x(), part.centroid.y(), u);
  std::printf("diameter:      %.6g %s\n", part.diameter, u);
  std::printf("mean radius:   %.6g %s\n", part.mean_radius, u);
  if (yaml != nullptr) WritePartYaml(*yaml, part, args);
  if (!picture.empty()) {
    char subtitle[256];
    std::snprintf(subtitle, sizeof subtitle, "%zu loop(s), %zu outline vertices; area %.6g %s², diameter %.6g %s",
                  read.loops.size(), part.outline.size(), part.area, u, part.diameter, u);
    WritePartPicture(part, args.units, part.name + ": read from " + std::filesystem::path(args.file).filename().string(),
                     subtitle, picture);
  }
  outputs.Commit();
  if (yaml != nullptr) std::printf("wrote %s\n", args.out.c_str());
  if (!picture.empty()) std::printf("wrote %s\n", args.picture.c_str());
  return kExitOk;
}

}  // namespace

void AddPartCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<PartArgs>();
  CLI::App* command =
      app.add_subcommand("part", "read a part from a DXF or SVG file: print what was read, write it as YAML, draw it");
  command->add_option("FILE", args->file, "the part's .dxf or .svg file (see docs/cad.md)")->required();
  command->add_option("--out", args->out, "write the part as a YAML part file (for part.file)")->type_name("PART.yaml");
  command->add_option("--picture", args->picture, "draw the part; .png, .svg or .pdf")->type_name("FILE");
  command->add_option("--name", args->name, "the part's name (default: the file's stem)");
  command->add_option("--units", args->units, "the unit to give lengths in: mm (default) or m")->type_name("UNIT");
  command->add_option("--layer", args->options.layer, "DXF: read only this layer");
  command->add_option("--element-id", args->options.element_id, "SVG: read only the element with this id")
      ->type_name("ID");
  command->add_option("--chord-tolerance", args->options.chord_tolerance,
                      "largest distance of a flattened curve from the true one, in --units (default: 0.1% of the "
                      "drawing's size)")
      ->type_name("LENGTH");
  command->add_option("--file-units", args->options.file_units,
                      "the unit of the file's coordinates, overriding the file's own (mm, cm, dm, m, in, ft, px, pt)")
      ->type_name("UNIT");
  command->callback([args, action] { *action = [args] { return RunPart(*args); }; });
}

}  // namespace pushgrasp
