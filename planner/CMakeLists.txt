# The planner: bandit policies that decide which candidate gets the next pose sample, and their
# stopping rules; the NLopt refinement of a grasp; the whole plan pipeline. The bandit core sees arms
# only through the Arms interface (arms.h); the simulator-backed arms are one implementation of it.
pushgrasp_add_module(planner
  src/posterior.cc
  src/arms.cc
  src/simulator_arms.cc
  src/stop_condition.cc
  src/policies.cc
  src/bandit.cc
  src/refine.cc
  src/plan.cc
  src/tradeoff.cc
)
target_link_libraries(pushgrasp_planner PUBLIC pushgrasp::evaluator pushgrasp::candidates
  PRIVATE TBB::tbb Boost::headers NLopt::nlopt_cxx)
