<?xml version="1.0"?>
<!-- The executor alone: declutter run (backend ros) with a RosBackend configuration; the launch ends
     when its episode ends (required). Included by sim.launch and robot.launch. -->
<launch>
  <arg name="declutter" default="$(find declutter)/build/declutter"/>
  <arg name="config" default="$(find declutter)/control/ros/wam_ros.json"/>
  <arg name="executor_config" default=""/>
  <arg name="out" default="episodes/ros_launch"/>
  <arg name="bag" default=""/>
  <arg name="_executor_config" value="$(eval '--executor-config ' + arg('executor_config') if arg('executor_config') else '')"/>
  <arg name="_bag" value="$(eval '--bag ' + arg('bag') if arg('bag') else '')"/>
  <node pkg="declutter" type="declutter" name="declutter" output="screen" required="true"
        args="run --backend ros --config $(arg config) $(arg _executor_config) --out $(arg out) $(arg _bag)"/>
</launch>
