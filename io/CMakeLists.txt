# Files in and out: parts from DXF (dxflib) and SVG (svgpp over libxml2) outlines flattened into
# polygons, and the YAML scenario reader (the only user of yaml-cpp). dxflib, svgpp, libxml2 and
# yaml-cpp stay private to it.
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
find_package(LibXml2 REQUIRED)
pushgrasp_add_module(io
  src/curves.cc
  src/dxf_reader.cc
  src/svg_reader.cc
  src/part_file.cc
  src/config.cc
)
target_link_libraries(pushgrasp_io PUBLIC pushgrasp::evaluator pushgrasp::candidates pushgrasp::planner
  PRIVATE PkgConfig::DXFLIB LibXml2::LibXml2 Boost::headers yaml-cpp)
