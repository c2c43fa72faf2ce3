#pragma once
/// @file
/// The Kinect v1 depth noise model (docs/facts/kinect.md §3.2-3.4), applied to a clean rendered depth image.
///
/// Per pixel, in this order (each part switchable):
/// 1. Projector shadows: the pixel's surface point is moved into the frame of the IR projector
///    (`projector_x_m` along the camera's x axis) and compared with the projector's own rendered depth;
///    a point the projector cannot see gets no pattern and no measurement.
/// 2. Lateral noise (Nguyen, Izadi, Lovell 2012): the measurement is taken from a pixel displaced by
///    N(0, sigma_L^2) in u and in v (rounded to the nearest pixel), sigma_L = 0.8 + 0.035 theta /
///    (pi/2 - theta) px, so depth edges fray as on the sensor.
/// 3. Disparity (Khoshelham & Elberink 2012): d = f b / z px with baseline b and focal length f; axial
///    noise (Nguyen: sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m, plus 0.0001 theta^2 / (sqrt(z)
///    (pi/2 - theta)^2) m for theta > 60 deg) is converted to disparity, sigma_d = f b sigma_z / z^2,
///    added to d, and d is rounded to 1/8 px as on the sensor; z' = f b / d'. So every output depth is
///    one of the sensor's quantised steps f b / (k / 8).
/// 4. Range: z' outside 0.8-4.0 m (near mode: 0.4-3.0 m) is invalid.
/// Invalid pixels are NaN. theta, the angle between the surface normal and the viewing ray, comes from
/// the clean depth's gradients (one-sided differences on the side with the smaller depth jump, so
/// surfaces keep their own normal at occluding edges); beyond `max_incidence_rad` the pattern is lost
/// and the pixel is invalid. With `enabled = false` the output is the clean depth, unchanged.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "perception/depth_frame.h"

namespace declutter::sim {

/// The fields of KinectNoiseConfig (common/config_fields.h).
#define DECLUTTER_KINECT_NOISE_CONFIG_FIELDS(FIELD)                                                                    \
  FIELD(bool, enabled, true, Any(), "false: \"noise: off\", the clean rendered depth, every part below off")           \
  FIELD(double, baseline_m, 0.075, InOpenRange(0, 1), "IR camera to projector distance: the disparity baseline")      \
  FIELD(double, projector_x_m, 0.075, InOpenRange(-1, 1),                                                              \
        "projector position on the camera's optical x axis (+: right in the image)")                                   \
  FIELD(bool, quantise_disparity, true, Any(), "round disparity to 1/subpixel_steps px")                               \
  FIELD(int, subpixel_steps, 8, InRange(1, 1024), "disparity resolution: 1/8 px")                                      \
  FIELD(bool, axial_noise, true, Any(), "Nguyen axial noise sigma_z(z), applied to disparity")                         \
  FIELD(bool, steep_angle_noise, true, Any(), "Nguyen's extra axial term for incidence angles above 60 deg")           \
  FIELD(bool, lateral_noise, true, Any(), "Nguyen lateral noise sigma_L(theta) [px]")                                  \
  FIELD(bool, projector_shadows, true, Any(), "pixels the projector cannot light are invalid")                         \
  FIELD(double, shadow_tolerance_m, 0.005, InRangeBelowHigh(0, 1),                                                     \
        "a point this much behind the projector's surface is in shadow")                                               \
  FIELD(bool, range_limits, true, Any(), "pixels outside the sensor's range are invalid")                              \
  FIELD(bool, near_mode, false, Any(), "Kinect for Windows near mode: 0.4-3.0 m instead of 0.8-4.0 m")                 \
  FIELD(double, max_incidence_rad, 85.0 * M_PI / 180.0, InRangeAboveLow(0, M_PI / 2),                                  \
        "surfaces seen more obliquely than this are invalid (85 deg)")

/// Settings of the Kinect v1 noise model (JSON "noise" of the Kinect config).
struct KinectNoiseConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_KINECT_NOISE_CONFIG_FIELDS)

  /// Nearest valid depth [m] (0.8 m, near mode 0.4 m).
  double min_range_m() const { return near_mode ? 0.4 : 0.8; }
  /// Farthest valid depth [m] (4.0 m, near mode 3.0 m).
  double max_range_m() const { return near_mode ? 3.0 : 4.0; }
};

/// Nguyen axial standard deviation sigma_z [m] at depth `z_m` and incidence `theta_rad` (the steep-angle
/// term only if `steep_angle` and theta > 60 deg).
double AxialSigma(double z_m, double theta_rad, bool steep_angle);
/// Nguyen lateral standard deviation sigma_L [px] at incidence `theta_rad`.
double LateralSigmaPx(double theta_rad);

/// The projector's view used for shadows: its pose is the camera's shifted by `projector_x_m` along the
/// camera's x axis (same orientation); its image is rendered wider (focal length 0.75 f, centred
/// principal point) so that it covers the camera's field over the whole range: a camera point outside
/// the projector image counts as lit (the real projector's field is wider than the camera's).
struct ProjectorView {
  perception::CameraIntrinsics intrinsics;  ///< the projector image's intrinsics
  std::vector<float> depth_m;               ///< its clean planar depth, NaN where nothing
};
/// Intrinsics of the projector's shadow render for camera intrinsics `K`.
perception::CameraIntrinsics ProjectorIntrinsics(const perception::CameraIntrinsics& K);
/// Pose X_BP of the projector (optical frame, same orientation as C) for camera pose `X_BC`.
Eigen::Isometry3d ProjectorPose(const Eigen::Isometry3d& X_BC, const KinectNoiseConfig& config);

/// Applies the noise model to the clean planar depth `clean_depth_m` (NaN where no surface) of a camera
/// with intrinsics `K`, writing the measured depth into `*depth_m` (resized; NaN = invalid).
/// `projector` is needed only if shadows are on (null: shadows skipped). Draws from `rng` only, one
/// 53-bit draw per pixel (plus rare extra draws of the ziggurat's slow path), so the same rng state and
/// inputs give the same output bit for bit. Pass 1 (incidence angles, shadows) runs row by row a few
/// rows ahead of pass 2 (lateral shift, axial noise, quantisation) in a 32-row ring, so its results
/// stay in the cache; the ring (160 KB at 640 px) is kept per calling thread between calls. About
/// 8.5 ms of one core per 640 x 480 frame (`declutter bench render`). Throws BadInput if the image
/// size does not match `K` or the projector view is malformed.
void ApplyKinectNoise(const std::vector<float>& clean_depth_m, const perception::CameraIntrinsics& K,
                      const KinectNoiseConfig& config, const ProjectorView* projector, Rng* rng,
                      std::vector<float>* depth_m);

}  // namespace declutter::sim
