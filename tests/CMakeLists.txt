# One test binary for the whole suite (fast to link); every *_test.cc here is part of it.
file(GLOB PUSHGRASP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(NOT PUSHGRASP_WITH_MPI)  # the mpirun tests
  list(FILTER PUSHGRASP_TEST_SOURCES EXCLUDE REGEX "/mpi_test\\.cc$")
endif()
add_executable(pushgrasp_tests ${PUSHGRASP_TEST_SOURCES})
target_link_libraries(pushgrasp_tests PRIVATE pushgrasp::io pushgrasp::candidates pushgrasp::planner pushgrasp::drawing GTest::gtest_main GTest::gmock
  nlohmann_json::nlohmann_json
  PkgConfig::CAIRO)  # drawing_test.cc reads PNGs back
target_compile_definitions(pushgrasp_tests PRIVATE
  PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PUSHGRASP_BINARY="$<TARGET_FILE:pushgrasp>"
  $<$<BOOL:${PUSHGRASP_WITH_MPI}>:PUSHGRASP_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
add_dependencies(pushgrasp_tests pushgrasp)
include(GoogleTest)
gtest_discover_tests(pushgrasp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
