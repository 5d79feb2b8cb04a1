# Parts in: DXF (dxflib) and SVG (svgpp over libxml2) outlines flattened into polygons, and part files.
# dxflib, svgpp and libxml2 stay private to it.
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
find_package(LibXml2 REQUIRED)
pushgrasp_add_module(io
  src/curves.cc
  src/dxf_reader.cc
  src/svg_reader.cc
  src/part_file.cc
)
target_link_libraries(pushgrasp_io PUBLIC pushgrasp::evaluator
  PRIVATE PkgConfig::DXFLIB Boost::headers ${CMAKE_DL_LIBS})
# libxml2's headers only: svg_reader.cc loads the library when it first reads an SVG (dlopen).
target_include_directories(pushgrasp_io PRIVATE ${LIBXML2_INCLUDE_DIRS})
