<?xml version="1.0"?>
<!-- declutter on the real WAM: robot_state_publisher (/tf of the arm and gripper from the robot
     description and the driver's /joint_states, the camera's calibration as the description's fixed
     joint) and the executor. The robot's drivers (arm and gripper controllers, Kinect) run elsewhere
     with the topics of the RosBackend configuration. -->
<launch>
  <arg name="declutter" default="$(find declutter)/build/declutter"/>
  <arg name="config" doc="RosBackend configuration of the robot"/>
  <arg name="executor_config" default=""/>
  <arg name="out" default="episodes/ros_launch"/>
  <arg name="bag" default=""/>
  <arg name="rviz" default="false" doc="start RViz with launch/declutter.rviz (Debian package rviz)"/>
  <param name="robot_description" command="$(arg declutter) robot-description --config $(arg config)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find declutter)/launch/declutter.rviz"/>

  <include file="$(find declutter)/launch/executor.launch">
    <arg name="declutter" value="$(arg declutter)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="executor_config" value="$(arg executor_config)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="bag" value="$(arg bag)"/>
  </include>
</launch>
