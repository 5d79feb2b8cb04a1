# The YAML scenario reader: a scenario file and its `--set` overrides into the libraries' plain structs,
# and the sensors file of `tradeoff`. yaml-cpp stays private to it.
pushgrasp_add_module(scenario
  src/config.cc
)
target_link_libraries(pushgrasp_scenario PUBLIC pushgrasp::io pushgrasp::evaluator pushgrasp::candidates pushgrasp::planner
  PRIVATE yaml-cpp)
