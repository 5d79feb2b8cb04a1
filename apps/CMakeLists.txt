# The CLI is a thin layer over the libraries. One cmd_<name>.cc per subcommand; each registers itself in main.cc (see cli.h).
# Two programs share it: pushgrasp, whose `serve` runs pushgrasp-serve (serve_exec.cc), and
# pushgrasp-serve, the same program with the workbench's HTTP server linked in (serve_run.cc), so that
# the server's libraries (OpenSSL's start-up above all, ~5 ms) are loaded by `serve` alone.
add_library(pushgrasp_cli OBJECT main.cc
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
target_link_libraries(pushgrasp_cli PUBLIC pushgrasp::records pushgrasp::scenario pushgrasp::io pushgrasp::candidates pushgrasp::planner pushgrasp::drawing
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(pushgrasp_cli PUBLIC PUSHGRASP_VERSION="${PROJECT_VERSION}")
add_subdirectory(serve)  # the workbench behind `pushgrasp serve` (docs/serve.md)
add_executable(pushgrasp serve_exec.cc)
target_link_libraries(pushgrasp PRIVATE pushgrasp_cli)
add_executable(pushgrasp-serve serve_run.cc)
target_link_libraries(pushgrasp-serve PRIVATE pushgrasp_cli pushgrasp_serve)
add_dependencies(pushgrasp pushgrasp-serve)  # a built pushgrasp can always serve
install(TARGETS pushgrasp pushgrasp-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# docs/rank_convergence.{svg,png} from the ranking benchmark's convergence table (bench/rank_convergence.csv).
# Relative paths, so that the pictures' subtitle names the file as the repository does.
add_custom_target(docs_convergence
  COMMAND pushgrasp plot-convergence bench/rank_convergence.csv
    --out docs/rank_convergence.svg --out docs/rank_convergence.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS pushgrasp)
