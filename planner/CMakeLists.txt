# The planner: bandit policies that decide which candidate gets the next pose sample, and their
# stopping rules; the NLopt refinement of a grasp; the whole plan pipeline. The bandit core sees arms
# only through the Arms interface (arms.h); the simulator-backed arms are one implementation of it.
add_library(pushgrasp_planner
  src/posterior.cc
  src/arms.cc
  src/simulator_arms.cc
  src/policies.cc
  src/bandit.cc
  src/refine.cc
  src/plan.cc
  src/tradeoff.cc
)
add_library(pushgrasp::planner ALIAS pushgrasp_planner)
target_include_directories(pushgrasp_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_planner PUBLIC pushgrasp::evaluator pushgrasp::candidates
  PRIVATE TBB::tbb Boost::headers NLopt::nlopt_cxx)
