# The `pushgrasp` Python package: the compiled _pushgrasp module plus the pure-Python layer, laid out in
# build/python/pushgrasp so that PYTHONPATH=build/python imports it (docs/python.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

# Every pushgrasp library the module links, in one place (a renamed target is a one-line change).
set(PUSHGRASP_PYTHON_LIBRARIES pushgrasp::records pushgrasp::scenario pushgrasp::io pushgrasp::candidates pushgrasp::planner
    pushgrasp::drawing)

set(package_dir ${CMAKE_BINARY_DIR}/python/pushgrasp)
pybind11_add_module(_pushgrasp module.cc)
target_link_libraries(_pushgrasp PRIVATE ${PUSHGRASP_PYTHON_LIBRARIES})
target_compile_definitions(_pushgrasp PRIVATE PUSHGRASP_VERSION="${PROJECT_VERSION}")
set_target_properties(_pushgrasp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

set(package_files __init__.py _pushgrasp.pyi py.typed)
foreach(file ${package_files})
  configure_file(pushgrasp/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: the interpreter's package directory under the prefix
# (Debian: lib/python3.X/dist-packages, which its python3 searches under /usr/local).
if(NOT DEFINED PUSHGRASP_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sys, sysconfig; v = '%d.%d' % sys.version_info[:2]; print(f'lib/python{v}/dist-packages' if 'posix_local' in sysconfig.get_scheme_names() else sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE python_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(PUSHGRASP_PYTHON_INSTALL_DIR ${python_dir} CACHE STRING "Python package directory, relative to the prefix")
endif()
install(TARGETS _pushgrasp LIBRARY DESTINATION ${PUSHGRASP_PYTHON_INSTALL_DIR}/pushgrasp)
foreach(file ${package_files})
  install(FILES ${package_dir}/${file} DESTINATION ${PUSHGRASP_PYTHON_INSTALL_DIR}/pushgrasp)
endforeach()

if(PUSHGRASP_BUILD_TESTS)
  # One ctest per test file, so that `ctest -j` runs them side by side.
  foreach(test simulate evaluate planning tradeoff render errors interrupt records)
    add_test(NAME Python.${test}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${test}.py)
    set_tests_properties(Python.${test} PROPERTIES LABELS slow
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PUSHGRASP_CLI=$<TARGET_FILE:pushgrasp>;PUSHGRASP_SOURCE=${PROJECT_SOURCE_DIR}")
  endforeach()
  # A bare python3 first on the PATH: configuring falls back to /usr/bin/python3 (configure only).
  add_test(NAME Python.interpreter_fallback
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/interpreter_fallback.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/interpreter_fallback)
  set_tests_properties(Python.interpreter_fallback PROPERTIES TIMEOUT 600 LABELS slow)
  # `cmake --install` into a scratch prefix: the package lands in PUSHGRASP_PYTHON_INSTALL_DIR and imports.
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/install_test)
  add_test(NAME Python.install
           COMMAND sh -c "rm -rf '${prefix}' && '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix '${prefix}' >/dev/null && cd / && PYTHONPATH='${prefix}/${PUSHGRASP_PYTHON_INSTALL_DIR}' '${Python3_EXECUTABLE}' -c 'import pushgrasp, sys; assert pushgrasp.__file__.startswith(sys.argv[1]), pushgrasp.__file__; s = pushgrasp.Scenario(part=pushgrasp.Part([[0, 0], [30, 0], [30, 30], [0, 30]]), grasp=pushgrasp.Grasp(center=(15, 15), opening=80)); assert pushgrasp.simulate(s).success' '${prefix}'")
  set_tests_properties(Python.install PROPERTIES LABELS slow)
endif()
