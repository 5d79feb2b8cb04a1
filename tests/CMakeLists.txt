# One test binary for the whole suite (fast to link); every *_test.cc here is part of it.
file(GLOB PUSHGRASP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(NOT PUSHGRASP_WITH_MPI)  # the mpirun tests
  list(FILTER PUSHGRASP_TEST_SOURCES EXCLUDE REGEX "/mpi_test\\.cc$")
endif()
add_executable(pushgrasp_tests ${PUSHGRASP_TEST_SOURCES})
target_link_libraries(pushgrasp_tests PRIVATE pushgrasp::scenario pushgrasp::records pushgrasp::candidates pushgrasp::planner pushgrasp::drawing GTest::gtest_main GTest::gmock
  nlohmann_json::nlohmann_json
  PkgConfig::CAIRO)  # drawing_test.cc reads PNGs back
target_compile_definitions(pushgrasp_tests PRIVATE
  PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PUSHGRASP_BINARY="$<TARGET_FILE:pushgrasp>"
  $<$<BOOL:${PUSHGRASP_WITH_MPI}>:PUSHGRASP_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
target_include_directories(pushgrasp_tests PRIVATE ${PROJECT_SOURCE_DIR})  # the modules' internal headers
add_dependencies(pushgrasp_tests pushgrasp)
include(GoogleTest)
# Two tiers, as ctest labels: `slow` for the end-to-end tests (they run the pushgrasp binary, MPI, a
# browser), the statistical ones (many simulations to bound an error rate) and the CMake export;
# `fast` for the unit and theory tests (`ctest --test-dir build -L fast`). The README's test command
# runs both.
set(PUSHGRASP_SLOW_TESTS "*Cli*.*:*Files.*:Mpi*.*:OutputSafety.*:PartCommand.*:ScenarioInput.*:PlannerLucb.*:PlannerTopTwo.*:PlannerPolicy.*:PlanTest.*:QualityMeasures.*:AccuracyAgreement.*:Fidelity.*:TradeoffCrossValidation.*")
gtest_discover_tests(pushgrasp_tests TEST_FILTER "-${PUSHGRASP_SLOW_TESTS}" DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS fast)
gtest_discover_tests(pushgrasp_tests TEST_FILTER "${PUSHGRASP_SLOW_TESTS}" TEST_LIST pushgrasp_slow_tests
  DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS slow)
# The physics tests once more on Box2D throughout (test_parts.h's TestSimulationOptions): both engines
# are held to the same theory.
add_test(NAME physics_on_box2d_engine COMMAND pushgrasp_tests
  --gtest_filter=*PushFunction.*:PushTheory.*:SqueezeFunction.*:Fidelity.*:Outcome.*:OutcomeScenes.*:Simulator.*:SimulatorShape.*:CornerCases.*)
set_tests_properties(physics_on_box2d_engine PROPERTIES TIMEOUT 900 ENVIRONMENT PUSHGRASP_TEST_ENGINE=box2d LABELS slow)

# The include order (docs/design.md, "Pipeline and modules"): a module includes only those below it,
# no two files include each other; and the checker catches each break on trees of its own.
find_program(PUSHGRASP_PYTHON3 python3)
if(PUSHGRASP_PYTHON3)
  add_test(NAME layering COMMAND ${PUSHGRASP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME layering_self_test COMMAND ${PUSHGRASP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py --self-test)
  set_tests_properties(layering layering_self_test PROPERTIES LABELS fast)
else()
  message(STATUS "No python3: the layering test (scripts/check-layers.py) is not added")
endif()

# The installed package, used as a user's project would (tests/cmake_export/); not in the sanitizer
# build, whose libraries need its compiler flags to link.
if(NOT PUSHGRASP_SANITIZE AND NOT PUSHGRASP_FUZZ)
  add_test(NAME cmake_export COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_export -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
  set_tests_properties(cmake_export PROPERTIES TIMEOUT 600 LABELS slow)
endif()
# The library inside a program that initialised MPI itself (mpi_embed.cc), under mpirun -np 2.
if(PUSHGRASP_WITH_MPI)
  add_executable(pushgrasp_mpi_embed mpi_embed.cc)
  target_link_libraries(pushgrasp_mpi_embed PRIVATE pushgrasp::evaluator MPI::MPI_CXX)
  add_test(NAME Mpi.EmbeddedProgram
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:pushgrasp_mpi_embed>)
  set_tests_properties(Mpi.EmbeddedProgram PROPERTIES TIMEOUT 120 LABELS slow
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
if(PUSHGRASP_BUILD_EXAMPLES)
  add_test(NAME example_evaluate_grasp COMMAND evaluate_grasp)
  set_tests_properties(example_evaluate_grasp PROPERTIES LABELS fast)
endif()
add_subdirectory(serve)  # pushgrasp serve: the server's tests and the real-browser test
