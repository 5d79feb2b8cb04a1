// Any bytes as a candidates CSV: either candidates or InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/evaluator/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    pushgrasp::ReadCandidatesCsv(in, "fuzz.csv");
  } catch (const pushgrasp::InputError&) {
  }
  return 0;
}
