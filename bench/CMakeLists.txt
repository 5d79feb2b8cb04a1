add_executable(pushgrasp_bench simulate_benchmark.cc)
target_link_libraries(pushgrasp_bench PRIVATE pushgrasp::scenario benchmark::benchmark)
target_compile_definitions(pushgrasp_bench PRIVATE PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Per-sample cost under shape tolerance against the nominal part (issue 21; docs/uncertainty.md).
add_executable(variation_benchmark variation_benchmark.cc)
target_link_libraries(variation_benchmark PRIVATE pushgrasp::scenario benchmark::benchmark)
target_compile_definitions(variation_benchmark PRIVATE PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Sample efficiency of the planner's policies (issue 5); bench/rank_bench.py runs it and updates its
# section of bench/RESULTS.md.
add_executable(rank_benchmark rank_benchmark.cc)
target_link_libraries(rank_benchmark PRIVATE pushgrasp::scenario pushgrasp::planner TBB::tbb)
add_custom_target(bench_rank
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/rank_bench.py --program $<TARGET_FILE:rank_benchmark>
  DEPENDS rank_benchmark
  USES_TERMINAL)

# Speed of `pushgrasp evaluate` from the CLI's own timing; updates its section of bench/RESULTS.md.
add_custom_target(bench_plan
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/plan_bench.py --binary $<TARGET_FILE:pushgrasp>
  DEPENDS pushgrasp
  USES_TERMINAL)

add_custom_target(bench_evaluate
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_bench.py --binary $<TARGET_FILE:pushgrasp>
  DEPENDS pushgrasp
  USES_TERMINAL)

# Speed of `evaluate` under mpirun at 1 and 2 processes against 1 and 2 threads; updates its section
# of bench/RESULTS.md.
if(PUSHGRASP_WITH_MPI)
  add_custom_target(bench_mpi
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_bench.py --binary $<TARGET_FILE:pushgrasp>
            --mpirun ${MPIEXEC_EXECUTABLE}
    DEPENDS pushgrasp
    USES_TERMINAL)
endif()

add_custom_target(bench_tradeoff
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tradeoff_bench.py --binary $<TARGET_FILE:pushgrasp>
  DEPENDS pushgrasp
  USES_TERMINAL)

# Quality against lift quality on bundled and invented parts (issue 30; bench/RESULTS.md, "The lift").
add_executable(lift_table lift_table.cc)
target_link_libraries(lift_table PRIVATE pushgrasp::scenario)
# Latency of `pushgrasp serve`'s live evaluation (500 samples); updates its section of bench/RESULTS.md.
add_custom_target(bench_serve
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_bench.py --binary $<TARGET_FILE:pushgrasp>
  DEPENDS pushgrasp
  USES_TERMINAL)

# The paper's Fig. 2: its three numbers fitted over every candidate, and its grid on both engines
# (issue 29; docs/sweep.md); updates its section of bench/RESULTS.md.
add_custom_target(bench_paper_fig2
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/paper_fig2.py --binary $<TARGET_FILE:pushgrasp>
  DEPENDS pushgrasp
  USES_TERMINAL)
