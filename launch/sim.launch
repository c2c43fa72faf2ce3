<?xml version="1.0"?>
<!-- declutter on the simulated robot, as on the real one: `declutter sim-bridge` (the simulated WAM,
     gripper and Kinect behind the real drivers' topics), robot_state_publisher (/tf from the robot
     description and /joint_states) and the executor (declutter run, backend ros), which ends the
     launch when its episode ends. Needs this folder on ROS_PACKAGE_PATH and a built build/declutter
     (README, "Running on the real robot"):

       ROS_PACKAGE_PATH=$PWD roslaunch declutter sim.launch scene:=$PWD/scenes/regression/separated.json

     For the real robot use robot.launch (robot_state_publisher and the executor only). -->
<launch>
  <arg name="declutter" default="$(find declutter)/build/declutter" doc="the declutter executable"/>
  <arg name="scene" default="$(find declutter)/scenes/regression/separated.json" doc="scene file of the simulated table"/>
  <arg name="seed" default="3" doc="episode seed: the Kinect noise, as `declutter run --seed`"/>
  <arg name="config" default="$(find declutter)/control/ros/wam_ros.json" doc="RosBackend configuration (topics, names, limits)"/>
  <arg name="executor_config" default="" doc="executor configuration file (empty: the defaults)"/>
  <arg name="out" default="episodes/ros_launch" doc="episode record folder (relative to ROS_HOME, ~/.ros)"/>
  <arg name="bag" default="" doc="record the episode's inputs into this .bag (empty: no bag)"/>
  <arg name="rviz" default="false" doc="start RViz with launch/declutter.rviz (Debian package rviz)"/>
  <arg name="sim_time" default="true" doc="simulated time on /clock (else real time)"/>
  <arg name="real_time_factor" default="1" doc="with sim_time: simulated seconds per second, 0 = as fast as possible (the commands' latency grows with it)"/>

  <param name="/use_sim_time" value="$(arg sim_time)"/>
  <param name="robot_description" command="$(arg declutter) robot-description --config $(arg config)"/>

  <!-- The simulated robot: /tf comes from robot_state_publisher, so the bridge publishes none. -->
  <node if="$(arg sim_time)" pkg="declutter" type="declutter" name="sim_bridge" output="screen"
        args="sim-bridge --scene $(arg scene) --seed $(arg seed) --cloud-rate-hz 0 --config $(arg config) --tf off
              --sim-time --real-time-factor $(arg real_time_factor)"/>
  <node unless="$(arg sim_time)" pkg="declutter" type="declutter" name="sim_bridge" output="screen"
        args="sim-bridge --scene $(arg scene) --seed $(arg seed) --cloud-rate-hz 0 --config $(arg config) --tf off"/>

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
