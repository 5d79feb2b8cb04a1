# `pushgrasp serve`'s tests: the server in-process over HTTP (gtest, fast), and the page in headless
# Chromium driven by puppeteer-core (tests/browser/, slow; needs `npm ci` there: scripts/install-deps.sh).
add_executable(pushgrasp_serve_tests serve_test.cc)
target_link_libraries(pushgrasp_serve_tests PRIVATE pushgrasp_serve GTest::gtest_main PkgConfig::HTTPLIB)
# The CLI too: the served report is compared with `plan --out`'s.
target_compile_definitions(pushgrasp_serve_tests PRIVATE PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(pushgrasp_serve_tests pushgrasp)
set(PUSHGRASP_SERVE_SLOW_TESTS "ServeTest.LiveEvaluation*:ServeTest.TheReportDownload*:ServeTest.TheSensingStudy*")  # thousands of simulations
gtest_discover_tests(pushgrasp_serve_tests TEST_FILTER "-${PUSHGRASP_SERVE_SLOW_TESTS}" DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS fast)
gtest_discover_tests(pushgrasp_serve_tests TEST_FILTER "${PUSHGRASP_SERVE_SLOW_TESTS}" TEST_LIST pushgrasp_serve_slow_tests
  DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS slow)

find_program(PUSHGRASP_NODE node)
if(PUSHGRASP_NODE)
  add_test(NAME Serve.Browser
    COMMAND ${PUSHGRASP_NODE} ${PROJECT_SOURCE_DIR}/tests/browser/workbench_test.mjs
      --pushgrasp $<TARGET_FILE:pushgrasp> --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(Serve.Browser PROPERTIES TIMEOUT 180 LABELS slow)
endif()
