// Any bytes as a scenario file: either a scenario or InputError, nothing else (no crash, no hang).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One file per fuzzing process: the loader reads paths, not memory.
  static const std::string path = "/tmp/pushgrasp_fuzz_scenario_" + std::to_string(getpid()) + ".yaml";
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return 0;
  std::fwrite(data, 1, size, file);
  std::fclose(file);
  try {
    pushgrasp::LoadScenario(path);
  } catch (const pushgrasp::InputError&) {
  }
  return 0;
}
