declutter_module(declutter_common common Eigen3::Eigen nlohmann_json::nlohmann_json PNG::PNG PkgConfig::CAIRO)
# Where the data files are when no DECLUTTER_DATA_DIR is set: one translation unit knows it.
set_source_files_properties("${CMAKE_SOURCE_DIR}/common/paths.cc" PROPERTIES
  COMPILE_DEFINITIONS "DECLUTTER_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")

# The build's revision (stored in every episode record) lives in one generated source file that
# is refreshed on every build (cmake/build_info.cmake): a commit recompiles that file alone.
set(_build_info "${CMAKE_BINARY_DIR}/generated/build_info.cc")
add_custom_target(declutter_build_info
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${_build_info}
          -P "${CMAKE_SOURCE_DIR}/cmake/build_info.cmake"
  BYPRODUCTS "${_build_info}"
  COMMENT "build revision"
  VERBATIM)
target_sources(declutter_common PRIVATE "${_build_info}")
add_dependencies(declutter_common declutter_build_info)
