# declutter_ros: RosBackend (control/ros/) over ROS 1 (roscpp, tf2_ros and the message packages from
# Debian 12: tools/setup.sh installs them). Optional: DECLUTTER_WITH_ROS is ON by default when the ROS
# packages are found; everything else builds and runs without them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROSCPP QUIET IMPORTED_TARGET roscpp)
# tf2_ros (the camera pose from tf; /tf from sim-bridge), visualization_msgs (RViz markers),
# rosgraph_msgs (/clock, /rosout): issue 22.
pkg_check_modules(TF2_ROS QUIET IMPORTED_TARGET tf2_ros)
find_path(DECLUTTER_ROS_MSGS_INCLUDE NAMES sensor_msgs/PointCloud2.h trajectory_msgs/JointTrajectory.h std_msgs/Header.h)
find_file(DECLUTTER_ROS_TRAJECTORY_MSGS NAMES trajectory_msgs/JointTrajectory.h)
find_file(DECLUTTER_ROS_MARKER_MSGS NAMES visualization_msgs/MarkerArray.h)
find_file(DECLUTTER_ROS_CLOCK_MSGS NAMES rosgraph_msgs/Clock.h)
find_file(DECLUTTER_ROS_TF_MSGS NAMES tf2_msgs/TFMessage.h)
find_program(DECLUTTER_ROSMASTER rosmaster)
set(_ros_found OFF)
if(ROSCPP_FOUND AND TF2_ROS_FOUND AND DECLUTTER_ROS_MSGS_INCLUDE AND DECLUTTER_ROS_TRAJECTORY_MSGS AND
   DECLUTTER_ROS_MARKER_MSGS AND DECLUTTER_ROS_CLOCK_MSGS AND DECLUTTER_ROS_TF_MSGS)
  set(_ros_found ON)
endif()
option(DECLUTTER_WITH_ROS "Build RosBackend (declutter_ros) and declutter sim-bridge over ROS 1" ${_ros_found})

if(DECLUTTER_WITH_ROS)
  if(NOT _ros_found)
    message(FATAL_ERROR "DECLUTTER_WITH_ROS is ON but roscpp / tf2_ros / sensor_msgs / trajectory_msgs / visualization_msgs / rosgraph_msgs / tf2_msgs were not found: "
                        "run tools/setup.sh or configure with -DDECLUTTER_WITH_ROS=OFF")
  endif()
  message(STATUS "declutter: building RosBackend over ROS 1 (roscpp ${ROSCPP_VERSION})")
  file(GLOB _ros_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  add_library(declutter_ros STATIC ${_ros_srcs})
  target_include_directories(declutter_ros PUBLIC "$<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>"
                                                  "$<INSTALL_INTERFACE:${DECLUTTER_INSTALL_INCLUDEDIR}>"
                                                  "${DECLUTTER_ROS_MSGS_INCLUDE}")
  target_link_libraries(declutter_ros PUBLIC declutter_control PkgConfig::ROSCPP PkgConfig::TF2_ROS)
  target_compile_definitions(declutter_ros PUBLIC DECLUTTER_WITH_ROS=1)
  declutter_install_library(declutter_ros control/ros)
else()
  message(STATUS "declutter: RosBackend not built (ROS 1 packages not found or DECLUTTER_WITH_ROS=OFF)")
endif()
