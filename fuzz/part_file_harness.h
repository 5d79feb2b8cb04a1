// Shared by fuzz_dxf, fuzz_svg and fuzz_part: the bytes written to a file with the extension (the
// reader takes paths), read as a part file, and checked.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/io/part_file.h"

namespace pushgrasp::fuzz {

inline void Check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "harness check failed: %s\n", what);
  std::abort();
}

inline void ReadAsPartFile(const uint8_t* data, size_t size, const std::string& extension, bool make_part) {
  static const std::string base = "/tmp/pushgrasp_fuzz_part_" + std::to_string(getpid());
  const std::string path = base + extension;
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return;
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    const PartFile read = ReadPartFile(path, {}, "mm");
    Check(!read.loops.empty(), "a part file read gives at least one loop");
    for (const Polygon& loop : read.loops) {
      Check(loop.size() >= 3, "every loop has 3 or more vertices");
      for (const Vec2& p : loop) Check(std::isfinite(p.x()) && std::isfinite(p.y()), "vertices are finite");
    }
    if (!make_part) return;
    const Part part = MakePart("fuzz", read.loops.front(), {read.loops.begin() + 1, read.loops.end()});
    double pieces = 0, largest = 0;
    for (const Polygon& piece : part.pieces) pieces += std::abs(SignedArea(piece));
    for (const Vec2& p : part.outline) largest = std::max({largest, std::abs(p.x()), std::abs(p.y())});
    // As fuzz_polygon: both sums round each cross product, each as large as the largest coordinate squared.
    const double outline = std::abs(SignedArea(part.outline));
    const double tolerance = 1e-6 * outline + 1e-12 * static_cast<double>(part.outline.size()) * largest * largest;
    Check(std::abs(pieces - outline) <= tolerance, "the convex pieces' areas add up to the outline's");
  } catch (const InputError&) {
  }
}

}  // namespace pushgrasp::fuzz
