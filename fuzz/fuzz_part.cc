// `pushgrasp part`'s code path: byte 0 even, the rest is a .dxf, odd a .svg; ReadPartFile, then
// MakePart on the outline and holes as the command does. Either a part (checked: convex pieces whose
// areas add up to the part's) or InputError.
#include "part_file_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  pushgrasp::fuzz::ReadAsPartFile(data + 1, size - 1, data[0] % 2 ? ".svg" : ".dxf", true);
  return 0;
}
