add_executable(pushgrasp_bench simulate_benchmark.cc)
target_link_libraries(pushgrasp_bench PRIVATE pushgrasp_config benchmark::benchmark)
target_compile_definitions(pushgrasp_bench PRIVATE PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
