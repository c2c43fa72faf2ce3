declutter_module(declutter_perception perception declutter_common ${PCL_LIBRARIES})
target_include_directories(declutter_perception SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(declutter_perception PUBLIC ${PCL_DEFINITIONS})
