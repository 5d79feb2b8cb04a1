# Candidate pre-grasp poses of a part: generation, filters, symmetry dedup and the CSV file format.
pushgrasp_add_module(candidates
  src/candidate.cc
  src/symmetry.cc
  src/generator.cc
  src/candidate_csv.cc
)
target_link_libraries(pushgrasp_candidates PUBLIC pushgrasp::evaluator)
