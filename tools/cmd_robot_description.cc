// `declutter robot-description`: the WAM + gripper + camera URDF for ROS (robot_state_publisher,
// RViz, MoveIt), generated from models/wam.urdf, models/gripper.json and models/world.json.

#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "common/world_spec.h"
#include "control/robot_description.h"
#include "tools/cli.h"
#ifdef DECLUTTER_WITH_ROS
#include "control/ros/ros_config.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter robot-description [--config ROBOT.json] [--out FILE]\n\n"
    "Prints the robot description (URDF) that `declutter sim-bridge` sets as the parameter\n"
    "robot_description: models/wam.urdf with the IRI gripper added from models/gripper.json (palm on\n"
    "tool_plate, two prismatic finger joints in metres of slide, 0 = closed, the TCP link gripper_tcp)\n"
    "and the Kinect's optical frame fixed on base_link. With --config the joint and frame names are\n"
    "those of the RosBackend configuration (joint_names, gripper_joint_names, camera_frame: the names\n"
    "the robot's /joint_states and clouds use) and the camera sits at its calibrated pose\n"
    "(camera_position_m, camera_quaternion_wxyz), which robot_state_publisher then publishes on\n"
    "/tf_static for RosBackend's tf lookup; without it, the built-in WAM names (control/ros/wam_ros.json)\n"
    "and models/world.json's camera mount. The launch files give it to robot_state_publisher:\n"
    "  <param name=\"robot_description\" command=\"declutter robot-description --config ROBOT.json\"/>\n\n"
    "options:\n"
    "  --config FILE   RosBackend configuration for the names (needs a build with ROS)\n"
    "  --out FILE      write the URDF to FILE instead of stdout\n\n"
    "exit codes: 0 ok, 2 bad configuration or arguments, 6 --config in a build without ROS.\n";

int RunRobotDescription(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"config"}, {"out"}}, "robot-description");
  args.RequirePositional(0, "no positional arguments");
  control::RobotDescriptionOptions names;
  if (args.Has("config")) {
#ifdef DECLUTTER_WITH_ROS
    const control::RosBackendConfig c = LoadConfigFile<control::RosBackendConfig>(args.Str("config", ""));
    names.arm_joint_names = c.joint_names;
    names.gripper_joint_names = c.gripper_joint_names;
    names.camera_frame = c.camera_frame;
    names.camera_pose = c.X_BC();  // the calibration: robot_state_publisher puts it on /tf_static
#else
    std::fprintf(stderr, "robot-description: --config reads a RosBackend configuration: it needs a build with ROS\n");
    return static_cast<int>(ExitCode::kUnavailable);
#endif
  }
  if (names.gripper_joint_names.size() != 2)
    throw BadInput("robot-description: the gripper needs exactly 2 joints (gripper_joint_names), got " +
                   std::to_string(names.gripper_joint_names.size()));
  const std::string urdf = control::RobotDescriptionUrdf(DefaultGripperDimensions(), DefaultWorldSpec(), names);
  if (args.Has("out")) {
    WriteTextFile(args.Str("out", ""), urdf);
  } else {
    std::fwrite(urdf.data(), 1, urdf.size(), stdout);
  }
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered = RegisterCommand(
    {"robot-description", "print the WAM + gripper + camera URDF for robot_state_publisher and RViz", kHelp,
     &RunRobotDescription});

}  // namespace
}  // namespace declutter::tools
