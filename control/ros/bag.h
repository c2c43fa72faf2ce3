#pragma once
/// @file
/// rosbag recording of an episode's inputs and reading a bag's frames offline (issue 22).
///
/// Recording: `BagRecorder` runs ROS's own recorder (`rosbag record`, the binary of Debian's
/// python3-rosbag) on the topics that make up an episode's inputs: the frames RosBackend perceived
/// (it republishes each on kSensedPointsTopic with the intrinsics it used on kSensedCameraInfoTopic,
/// so that the bag holds exactly the executor's inputs and recording asks the camera for nothing
/// more), the joint states, the arm and gripper commands, the driver's CameraInfo, /tf, /tf_static
/// and the markers.
///
/// Reading: `ReadBagFrames` reads the bag with rosbag's Python API (Debian 12's C++ rosbag headers
/// cannot be compiled: they include ROS 2's pluginlib), deserializes the messages with roscpp and
/// places each frame with tf2 from the bag's /tf_static and /tf, as RosBackend did live.

#include <sys/types.h>

#include <string>
#include <vector>

#include "perception/depth_frame.h"

namespace declutter::control {

/// Where RosBackend republishes each cloud it perceived (sensor_msgs/PointCloud2, unchanged).
inline constexpr const char* kSensedPointsTopic = "/declutter/sensed/points";
/// ... and the intrinsics it read it with (sensor_msgs/CameraInfo, the cloud's stamp and frame).
inline constexpr const char* kSensedCameraInfoTopic = "/declutter/sensed/camera_info";

/// `rosbag record` of `topics` into `path` (LZ4-compressed) for the lifetime of the object.
class BagRecorder {
 public:
  /// Starts the recorder (log: `path`.log) against `master_uri` and waits (at most `timeout_s`)
  /// until it subscribes to kSensedPointsTopic. Throws Error if rosbag's recorder is not installed,
  /// exits, or does not subscribe in time.
  BagRecorder(const std::string& path, const std::vector<std::string>& topics, const std::string& master_uri,
              double timeout_s);
  /// Stops it (SIGINT: it writes the bag's index) and waits at most 20 s.
  ~BagRecorder();
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;
  /// Stops now and checks that `path` was written; throws Error if not.
  void Stop();

 private:
  std::string path_;
  pid_t pid_ = 0;
};

/// rosbag's recorder executable ("" if not installed).
std::string RosbagRecordExecutable();

/// The frames of a bag: every PointCloud2 on `points_topic`, with the intrinsics of the CameraInfo
/// of the same stamp on `camera_info_topic` (else the Kinect defaults) and X_BC from the bag's tf
/// (`base_frame` <- the cloud's frame_id, at its stamp, else the latest). `scratch_dir` receives the
/// raw messages. Throws BadInput naming the bag when it cannot be read, holds no such frame, or a
/// frame's camera cannot be placed.
std::vector<perception::DepthFrame> ReadBagFrames(const std::string& bag_path, const std::string& scratch_dir,
                                                  const std::string& points_topic = kSensedPointsTopic,
                                                  const std::string& camera_info_topic = kSensedCameraInfoTopic,
                                                  const std::string& base_frame = "base_link");

}  // namespace declutter::control
