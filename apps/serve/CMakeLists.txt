# `pushgrasp serve`: the local web workbench (docs/serve.md). The server is a library of its own so
# that tests/serve/ can run it in-process; the page's files (web/) and the bundled configs are
# compiled into it, so the binary looks up no file at run time.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # Debian's libcpp-httplib-dev

file(GLOB PUSHGRASP_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*)
file(GLOB PUSHGRASP_BUNDLED_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.yaml ${PROJECT_SOURCE_DIR}/configs/parts/*.yaml)
set(PUSHGRASP_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/assets.cc)
add_custom_command(OUTPUT ${PUSHGRASP_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PUSHGRASP_ASSETS_CC} -DWEB_DIR=${PROJECT_SOURCE_DIR}/web
    -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/configs
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${PUSHGRASP_WEB_FILES} ${PUSHGRASP_BUNDLED_CONFIGS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding web/ and the bundled configs")

add_library(pushgrasp_serve STATIC server.cc workbench.cc ${PUSHGRASP_ASSETS_CC})
target_include_directories(pushgrasp_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgrasp_serve PUBLIC pushgrasp::records pushgrasp::scenario pushgrasp::planner pushgrasp::candidates
  nlohmann_json::nlohmann_json PRIVATE PkgConfig::HTTPLIB)
target_compile_definitions(pushgrasp_serve PRIVATE PUSHGRASP_VERSION="${PROJECT_VERSION}")
