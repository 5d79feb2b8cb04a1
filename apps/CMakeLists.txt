# The CLI is a thin layer over the libraries. One cmd_<name>.cc per subcommand; each registers itself in main.cc (see cli.h).
add_executable(pushgrasp main.cc
  output_files.cc
  cmd_simulate.cc
  cmd_evaluate.cc
  cmd_sweep.cc
  cmd_tradeoff.cc
  cmd_candidates.cc
  cmd_rank.cc
  cmd_plan.cc
  cmd_render.cc
  cmd_plot_convergence.cc
  cmd_part.cc
  cmd_replay.cc
  cmd_serve.cc
)
add_subdirectory(serve)  # the workbench behind `pushgrasp serve` (docs/serve.md)
target_link_libraries(pushgrasp PRIVATE pushgrasp_serve pushgrasp::records pushgrasp::scenario pushgrasp::io pushgrasp::candidates pushgrasp::planner pushgrasp::drawing
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(pushgrasp PRIVATE PUSHGRASP_VERSION="${PROJECT_VERSION}")
install(TARGETS pushgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# docs/rank_convergence.{svg,png} from the ranking benchmark's convergence table (bench/rank_convergence.csv).
# Relative paths, so that the pictures' subtitle names the file as the repository does.
add_custom_target(docs_convergence
  COMMAND pushgrasp plot-convergence bench/rank_convergence.csv
    --out docs/rank_convergence.svg --out docs/rank_convergence.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS pushgrasp)
