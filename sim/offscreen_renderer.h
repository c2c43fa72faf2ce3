#pragma once
/// @file
/// Headless off-screen rendering of a MuJoCo model through OSMesa (software OpenGL, no X server, no
/// GPU): metric depth, RGB and a per-pixel label image (segmentation ground truth) for a pinhole camera
/// with arbitrary intrinsics at an arbitrary pose.
///
/// The camera. MuJoCo 2.2 model cameras have only `fovy` and a centred principal point. This renderer
/// does not use the model camera's projection at all: it builds the OpenGL frustum itself from the
/// requested `CameraIntrinsics` (fx, cx, cy; fx must equal fy because `mjr_render` derives the
/// horizontal frustum from the viewport's aspect ratio), so an off-centre principal point such as the
/// Kinect's (314.5, 235.5) is rendered exactly and back-projection with the same intrinsics is exact.
/// Only the pose of the model camera (`cam_xpos`, `cam_xmat`) is read. Pixel (u, v) has its centre at
/// integer coordinates; u grows right, v down (the convention of `perception::CameraIntrinsics`).
///
/// Depth precision. The renderer sets the near and far clipping planes itself (`znear_m`, `zfar_m`,
/// metric, independent of the model's extent, so adding objects to a scene cannot change the sensor)
/// and converts the depth buffer with exactly those planes: z = n / (1 - d (1 - n/f)) (the extent-scaled
/// formula of docs/facts/kinect.md §3.4 with n, f the planes passed to OpenGL). With a 24-bit depth buffer
/// the depth step at distance z is dz = 2^-24 z^2 (1 - n/f) / n: with the defaults n = 0.05 m,
/// f = 20 m that is 0.0012 mm at 1 m and 0.019 mm at 4 m, over 100 times finer than the Kinect's own
/// 1/8-pixel disparity step (2.9 mm at 1 m, 46 mm at 4 m). `DepthStep()` computes the bound; the tests
/// measure the rendered error against analytic distances.

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "perception/depth_frame.h"

namespace declutter::sim {

/// The fields of RendererConfig (common/config_fields.h).
#define DECLUTTER_RENDERER_CONFIG_FIELDS(FIELD)                                                                        \
  FIELD(std::string, camera_name, "kinect", Any(), "model camera whose pose is rendered (CameraPose; not empty)")     \
  FIELD(double, znear_m, 0.05, Positive(), "near clipping plane; geometry closer is not seen")                         \
  FIELD(double, zfar_m, 20.0, Positive(), "far clipping plane (> znear_m); beyond it depth is NaN")

/// Settings of the off-screen renderer.
struct RendererConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_RENDERER_CONFIG_FIELDS)
  /// camera_name not empty, zfar_m > znear_m.
  static void CheckRelations(const RendererConfig& c, const ConfigPath& where);
};

/// Ground-truth label of geom `geom_id` by the MJCF naming contract: geom or body `object_K` -> K;
/// `table_top` -> kLabelTable; `bin_*` -> kLabelBin; a body whose name ends in `_link` or starts with
/// `gripper_` (or any of its ancestors') -> kLabelRobot; anything else (the floor) -> kLabelNothing.
std::int32_t GeomLabel(const mjModel* model, int geom_id);

/// Vertical field of view [deg] of a MuJoCo camera with focal length `fy_px` over `height_px` rows
/// (for writing the MJCF camera's `fovy`, which other viewers use; this renderer ignores it).
double FovyDegrees(double fy_px, int height_px);

/// Depth quantisation step [m] of a 24-bit depth buffer at distance `z_m` with planes `znear_m`,
/// `zfar_m` (see the file comment).
double DepthStep(double z_m, double znear_m, double zfar_m);

/// An OSMesa OpenGL context plus a MuJoCo rendering context for one model. One per renderer object;
/// the context is made current at every call, so several renderers can live in one process (used from
/// one thread at a time). Not copyable.
class OffscreenRenderer {
 public:
  /// Creates the OSMesa context and the MuJoCo rendering context for `model`, which must outlive the
  /// renderer. The off-screen buffer is the model's `<visual><global offwidth offheight>`;
  /// multisampling is switched off (a depth sensor does not antialias, and blended edge colours would
  /// corrupt the label image). Throws Error if OSMesa or OpenGL fails, BadInput for a bad config or a
  /// model without the named camera.
  OffscreenRenderer(const mjModel* model, const RendererConfig& config = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Pose X_BC of the configured model camera's optical frame (x right, y down, z forward) in the
  /// MuJoCo world frame B. Precondition: `data` is up to date (mj_forward or mj_kinematics ran).
  Eigen::Isometry3d CameraPose(const mjData& data) const;

  /// Renders the view of a camera at `X_BC` (optical frame in B) with intrinsics `K` (K.fx == K.fy,
  /// K.width x K.height within the off-screen buffer). Writes planar depth z_C [m] per pixel (row-major,
  /// top row first; NaN where no surface lies within the far plane) into `*depth_m` and, if `rgb` is not
  /// null, 3 bytes per pixel of colour into `*rgb`. Throws BadInput for bad intrinsics.
  void RenderDepth(mjData* data, const Eigen::Isometry3d& X_BC, const perception::CameraIntrinsics& K,
                   std::vector<float>* depth_m, std::vector<std::uint8_t>* rgb = nullptr);

  /// Renders only the colour of the same view (3 bytes per pixel, row-major, top row first) into
  /// `*rgb`, without reading depth back: for pictures (the rollout video). `shadows` turns on the
  /// lights' shadows (off for the sensor). Throws BadInput for bad intrinsics.
  void RenderRgb(mjData* data, const Eigen::Isometry3d& X_BC, const perception::CameraIntrinsics& K,
                 std::vector<std::uint8_t>* rgb, bool shadows = false);

  /// Renders the label image (see `GeomLabel`) of the same view: one int32 per pixel, row-major.
  void RenderLabels(mjData* data, const Eigen::Isometry3d& X_BC, const perception::CameraIntrinsics& K,
                    std::vector<std::int32_t>* labels);

  /// `glGetString(GL_RENDERER)`, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const { return gl_renderer_; }
  /// `glGetString(GL_VERSION)`.
  const std::string& gl_version() const { return gl_version_; }
  /// The settings in use.
  const RendererConfig& config() const { return config_; }
  /// The model rendered.
  const mjModel* model() const { return model_; }
  /// Off-screen buffer size [px].
  int buffer_width() const { return buffer_width_; }
  int buffer_height() const { return buffer_height_; }

 private:
  struct Gl;  // OSMesa and MuJoCo rendering state (keeps GL headers out of this header)
  void Prepare(mjData* data, const Eigen::Isometry3d& X_BC, const perception::CameraIntrinsics& K,
               bool segment, bool shadows = false);
  void ReadBack(const perception::CameraIntrinsics& K, bool rgb, bool depth);

  const mjModel* model_;
  RendererConfig config_;
  int camera_id_ = -1;
  int buffer_width_ = 0;
  int buffer_height_ = 0;
  std::vector<std::int32_t> geom_labels_;  ///< GeomLabel per model geom
  std::string gl_renderer_;
  std::string gl_version_;
  std::unique_ptr<Gl> gl_;
  std::vector<std::uint8_t> rgb_scratch_;
  std::vector<float> depth_scratch_;
};

}  // namespace declutter::sim
