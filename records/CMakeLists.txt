# The commands' JSON records, shared by the CLI and the Python module (python/).
pushgrasp_add_module(records
  src/results_json.cc
  src/record.cc
)
target_link_libraries(pushgrasp_records PUBLIC pushgrasp::scenario pushgrasp::candidates pushgrasp::planner
  nlohmann_json::nlohmann_json)
