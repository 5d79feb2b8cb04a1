# The commands' JSON records, shared by the CLI and the Python module (python/), and plan's report
# (drawn by drawing/), shared by the CLI and the workbench.
pushgrasp_add_module(records
  src/results_json.cc
  src/record.cc
  src/plan_report.cc
  src/tradeoff_report_input.cc
)
target_link_libraries(pushgrasp_records PUBLIC pushgrasp::scenario pushgrasp::candidates pushgrasp::planner pushgrasp::drawing
  nlohmann_json::nlohmann_json)
