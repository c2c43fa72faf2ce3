declutter_module(declutter_common common Eigen3::Eigen nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(declutter_common PUBLIC
  DECLUTTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DECLUTTER_GIT_REVISION="${DECLUTTER_GIT_REVISION}")
