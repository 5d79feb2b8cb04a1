# pushgrasp_add_module(<module> <source>...): the library pushgrasp_<module>, aliased and exported as
# pushgrasp::<module>; its public headers (<module>/include/pushgrasp/<module>/) are installed.
function(pushgrasp_add_module module)
  add_library(pushgrasp_${module} ${ARGN})
  add_library(pushgrasp::${module} ALIAS pushgrasp_${module})
  set_target_properties(pushgrasp_${module} PROPERTIES EXPORT_NAME ${module})
  target_compile_features(pushgrasp_${module} PUBLIC cxx_std_20)  # the headers are C++20
  target_include_directories(pushgrasp_${module} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS pushgrasp_${module} EXPORT pushgraspTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
