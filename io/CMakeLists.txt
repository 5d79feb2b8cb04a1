# Files in and out: parts from DXF (dxflib) and SVG (svgpp over libxml2) outlines flattened into
# polygons, and the YAML scenario reader (the only user of yaml-cpp). dxflib, svgpp, libxml2 and
# yaml-cpp stay private to it.
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
find_package(LibXml2 REQUIRED)
add_library(pushgrasp_io
  src/curves.cc
  src/dxf_reader.cc
  src/svg_reader.cc
  src/part_file.cc
  src/config.cc
)
add_library(pushgrasp::io ALIAS pushgrasp_io)
target_include_directories(pushgrasp_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_io PUBLIC pushgrasp::evaluator pushgrasp::candidates pushgrasp::planner
  PRIVATE PkgConfig::DXFLIB LibXml2::LibXml2 Boost::headers yaml-cpp)
