// Any bytes as a .dxf part file: ReadPartFile returns loops or throws InputError, nothing else (no
// crash, no hang, no allocation beyond what the file can hold); loops have finite vertices.
#include "part_file_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  pushgrasp::fuzz::ReadAsPartFile(data, size, ".dxf", false);
  return 0;
}
