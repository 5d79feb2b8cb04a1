cmake_minimum_required(VERSION 3.25)
project(pushgrasp VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Settings for the whole build only when pushgrasp is the top-level project: as a subproject
# (add_subdirectory, FetchContent) it leaves the parent's build type, output directories and warnings
# alone and builds neither tests nor benchmarks unless asked.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()

option(PUSHGRASP_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(PUSHGRASP_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(PUSHGRASP_BUILD_EXAMPLES "Build the examples (examples/)" ${PROJECT_IS_TOP_LEVEL})
# The sanitizer job (scripts/test.sh, build-asan): ASan + UBSan, any UB report fails the run.
option(PUSHGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PUSHGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # Eigen's headers without UBSan's checks: see the file
    add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/ubsan_ignorelist.txt)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses in fuzz/ (clang only); the libraries get coverage instrumentation.
option(PUSHGRASP_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(PUSHGRASP_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The Python module (python/, docs/python.md): on by default when pybind11, Python's headers and NumPy are
# found (not in the sanitizer and fuzz builds, whose runtime a Python interpreter does not load).
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 QUIET CONFIG)
if(Python3_FOUND AND pybind11_FOUND AND NOT PUSHGRASP_SANITIZE AND NOT PUSHGRASP_FUZZ)
  set(python_default ON)
else()
  set(python_default OFF)
endif()
option(PUSHGRASP_BUILD_PYTHON "Build the pushgrasp Python module (needs pybind11, Python 3 headers, NumPy)" ${python_default})
if(PUSHGRASP_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into a shared module
endif()

find_package(box2d 2.4.1 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian ships NLopt's C and C++ libraries with one config name each; the C++ one is nlopt_cxx.
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Random's sobol, Boost.Math
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # drawing/: PNG, SVG and PDF pictures
# Under mpirun or srun the library splits its samples across processes (docs/cluster.md). OFF, or no
# MPI found: one process, no MPI dependency.
find_package(MPI QUIET COMPONENTS CXX)
option(PUSHGRASP_WITH_MPI "Split the work across MPI processes (needs MPI)" ${MPI_CXX_FOUND})
if(PUSHGRASP_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Each module's library is installed and exported as pushgrasp::<module> (pushgrasp_add_module).
include(cmake/pushgrasp_module.cmake)
add_subdirectory(evaluator)
add_subdirectory(candidates)
add_subdirectory(planner)
add_subdirectory(drawing)
add_subdirectory(io)
add_subdirectory(apps)

# The package: every module and pushgrasp::pushgrasp (all of them), found with find_package(pushgrasp).
add_library(pushgrasp_umbrella INTERFACE)
add_library(pushgrasp::pushgrasp ALIAS pushgrasp_umbrella)
set_target_properties(pushgrasp_umbrella PROPERTIES EXPORT_NAME pushgrasp)
target_link_libraries(pushgrasp_umbrella INTERFACE pushgrasp::evaluator pushgrasp::candidates pushgrasp::planner
  pushgrasp::drawing pushgrasp::io)
install(TARGETS pushgrasp_umbrella EXPORT pushgraspTargets)
set(PUSHGRASP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pushgrasp)
install(EXPORT pushgraspTargets NAMESPACE pushgrasp:: DESTINATION ${PUSHGRASP_CMAKE_DIR})
if(BUILD_SHARED_LIBS)
  set(BUILD_SHARED_LIBS_VALUE TRUE)
else()
  set(BUILD_SHARED_LIBS_VALUE FALSE)
endif()
configure_package_config_file(cmake/pushgraspConfig.cmake.in ${PROJECT_BINARY_DIR}/pushgraspConfig.cmake
  INSTALL_DESTINATION ${PUSHGRASP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pushgraspConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pushgraspConfig.cmake ${PROJECT_BINARY_DIR}/pushgraspConfigVersion.cmake
  DESTINATION ${PUSHGRASP_CMAKE_DIR})
if(PUSHGRASP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(PUSHGRASP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PUSHGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PUSHGRASP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(PUSHGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
