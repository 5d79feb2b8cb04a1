# A consumer of the installed package: find_package(pushgrasp), one scenario file evaluated.
cmake_minimum_required(VERSION 3.25)
project(pushgrasp_consumer LANGUAGES CXX)
find_package(pushgrasp 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE pushgrasp::pushgrasp)
