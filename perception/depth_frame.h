#pragma once
/// @file
/// `DepthFrame`: the sensor input of the loop (docs/architecture.md), produced by the simulator's synthetic
/// Kinect or by a real Kinect driver.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/config_fields.h"

namespace declutter::perception {

/// Pinhole intrinsics of a depth camera, in pixels (Kinect v1 depth defaults, docs/facts/kinect.md §3.1).
/// Pixel (u, v) has its centre at integer coordinates; u grows to the right, v downward.
/// JSON {"width", "height", "fx", "fy", "cx", "cy"} (frame files, the Kinect config).
#define DECLUTTER_CAMERA_INTRINSICS_FIELDS(FIELD)                                                                      \
  FIELD(int, width, 640, InRange(1, 8192), "image width [px]")                                                         \
  FIELD(int, height, 480, InRange(1, 8192), "image height [px]")                                                       \
  FIELD(double, fx, 575.8157, Positive(), "focal length along u [px]")                                                 \
  FIELD(double, fy, 575.8157, Positive(), "focal length along v [px]")                                                 \
  FIELD(double, cx, 314.5, Any(), "principal point u [px]")                                                            \
  FIELD(double, cy, 235.5, Any(), "principal point v [px]")
struct CameraIntrinsics {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_CAMERA_INTRINSICS_FIELDS)
};

/// Label values of the ground-truth object-id image (`DepthFrame::labels`). Scene objects carry their
/// scene id (>= 0); the other values are these negative constants.
enum : std::int32_t {
  kLabelNothing = -1,  ///< background, floor, or no surface
  kLabelTable = -2,    ///< the table top
  kLabelRobot = -3,    ///< any part of the arm or gripper
  kLabelBin = -4,      ///< the bin
};

/// One depth image with everything needed to interpret it.
/// Frames: C is the camera's optical frame (x right, y down, z forward along the optical axis);
/// B is the robot base frame.
struct DepthFrame {
  CameraIntrinsics intrinsics;
  /// Planar depth z_C [m] per pixel, row-major (index v * width + u); NaN where there is no measurement.
  std::vector<float> depth_m;
  /// Camera optical frame in the robot base frame.
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  /// Acquisition time [s] (simulation time for simulated frames).
  double timestamp_s = 0.0;
  /// Optional RGB image, 3 bytes per pixel, same layout as depth_m (empty if absent).
  std::vector<std::uint8_t> rgb;
  /// Optional ground-truth label per pixel (scene object id or a kLabel* value; empty if absent).
  std::vector<std::int32_t> labels;
  /// Free-form description of how the frame was made (renderer string, noise settings, seed, ...).
  nlohmann::json metadata = nlohmann::json::object();

  /// Number of pixels (width * height).
  std::size_t size() const { return static_cast<std::size_t>(intrinsics.width) * intrinsics.height; }
  /// Depth at pixel (u, v).
  float depth(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * intrinsics.width + u]; }
  /// Back-projects pixel (u, v) at depth z [m] into the camera frame.
  Eigen::Vector3d PointC(int u, int v, double z) const {
    return {(u - intrinsics.cx) * z / intrinsics.fx, (v - intrinsics.cy) * z / intrinsics.fy, z};
  }
};

}  // namespace declutter::perception
