# The examples: built in pushgrasp's tree, or on their own against an installed pushgrasp
# (cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>).
cmake_minimum_required(VERSION 3.25)
project(pushgrasp_examples LANGUAGES CXX)
if(NOT TARGET pushgrasp::pushgrasp)
  find_package(pushgrasp REQUIRED)
endif()
foreach(example evaluate_grasp plan_part)
  add_executable(${example} ${example}.cc)
  target_link_libraries(${example} PRIVATE pushgrasp::pushgrasp)
endforeach()
