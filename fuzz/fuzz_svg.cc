// Any bytes as a .svg part file: ReadPartFile returns loops or throws InputError, nothing else;
// loops have finite vertices.
#include "part_file_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  pushgrasp::fuzz::ReadAsPartFile(data, size, ".svg", false);
  return 0;
}
