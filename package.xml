<?xml version="1.0"?>
<!-- The ROS 1 package manifest of declutter, so that roslaunch finds the launch files and the
     `declutter` executable: put this folder on ROS_PACKAGE_PATH after building (README, "Running on
     the real robot"). declutter builds with plain CMake (tools/setup.sh), not with catkin. -->
<package format="2">
  <name>declutter</name>
  <version>0.1.0</version>
  <description>Push-and-grasp table clearing with symbolic planning for a Barrett WAM with a two-finger
    gripper and a Kinect: RosBackend, the simulated robot as a ROS node (sim-bridge), RViz markers.</description>
  <maintainer email="dev@declutter.invalid">declutter developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosout</exec_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
