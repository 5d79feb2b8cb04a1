# Candidate pre-grasp poses of a part: generation, filters, symmetry dedup and the CSV file format.
add_library(pushgrasp_candidates
  src/candidate.cc
  src/symmetry.cc
  src/generator.cc
  src/candidate_csv.cc
)
add_library(pushgrasp::candidates ALIAS pushgrasp_candidates)
target_include_directories(pushgrasp_candidates PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_candidates PUBLIC pushgrasp::evaluator)
