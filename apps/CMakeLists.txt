# The CLI is a thin layer over the libraries. One cmd_<name>.cc per subcommand; each registers itself in main.cc (see cli.h).
# Three programs share it, so that libraries only some runs need are loaded by those alone:
# - pushgrasp, one process without MPI, whose `serve` runs pushgrasp-serve (serve_exec.cc) and which,
#   started by mpirun or srun, runs pushgrasp-mpi (main.cc): MPI's libraries cost ~3 ms a start;
# - pushgrasp-mpi, the same with MPI;
# - pushgrasp-serve, the same with the workbench's HTTP server linked in (serve_run.cc; OpenSSL's
#   start-up above all, ~5 ms).
add_library(pushgrasp_cli OBJECT main.cc
  exec_beside.cc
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
add_executable(pushgrasp serve_exec.cc $<TARGET_OBJECTS:pushgrasp_processes_single>)
target_link_libraries(pushgrasp PRIVATE pushgrasp_cli)
target_link_options(pushgrasp PRIVATE LINKER:--as-needed)  # (MPI's libraries, now unused, dropped)
add_executable(pushgrasp-serve serve_run.cc)
target_link_libraries(pushgrasp-serve PRIVATE pushgrasp_cli pushgrasp_serve)
add_dependencies(pushgrasp pushgrasp-serve)  # a built pushgrasp can always serve
install(TARGETS pushgrasp pushgrasp-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(PUSHGRASP_WITH_MPI)
  add_executable(pushgrasp-mpi serve_exec.cc)
  target_link_libraries(pushgrasp-mpi PRIVATE pushgrasp_cli)
  target_compile_definitions(pushgrasp_cli PRIVATE PUSHGRASP_MPI_PROGRAM="pushgrasp-mpi")
  add_dependencies(pushgrasp pushgrasp-mpi)  # a built pushgrasp can always run under mpirun
  install(TARGETS pushgrasp-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# docs/rank_convergence.{svg,png} from the ranking benchmark's convergence table (bench/rank_convergence.csv).
# Relative paths, so that the pictures' subtitle names the file as the repository does.
add_custom_target(docs_convergence
  COMMAND pushgrasp plot-convergence bench/rank_convergence.csv
    --out docs/rank_convergence.svg --out docs/rank_convergence.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS pushgrasp)
