#include "sim/offscreen_renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"

namespace declutter::sim {

using perception::CameraIntrinsics;

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }
bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Name(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? std::string(name) : std::string();
}

/// K if `name` is "object_K" with K a non-negative integer, else -1.
std::int32_t ObjectIdFromName(const std::string& name) {
  static const std::string kPrefix = "object_";
  if (!StartsWith(name, kPrefix) || name.size() == kPrefix.size() || name.size() > kPrefix.size() + 9) return -1;
  std::int32_t id = 0;
  for (std::size_t i = kPrefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    id = id * 10 + (name[i] - '0');
  }
  return id;
}

void CheckIntrinsics(const CameraIntrinsics& K, int buffer_width, int buffer_height) {
  DECLUTTER_THROW_UNLESS(K.width > 0 && K.height > 0, "intrinsics: width and height must be > 0", K.width, K.height);
  DECLUTTER_THROW_UNLESS(K.width <= buffer_width && K.height <= buffer_height,
                         "intrinsics: image larger than the model's off-screen buffer "
                         "(<visual><global offwidth offheight>)",
                         K.width, K.height, buffer_width, buffer_height);
  DECLUTTER_THROW_UNLESS(K.fx > 0 && std::isfinite(K.fx), "intrinsics: fx must be > 0", K.fx);
  // mjr_render sets the horizontal frustum from the viewport's aspect ratio: square pixels only.
  DECLUTTER_THROW_UNLESS(std::abs(K.fx - K.fy) <= 1e-9 * K.fx,
                         "intrinsics: the MuJoCo renderer needs fx == fy (square pixels)", K.fx, K.fy);
  DECLUTTER_THROW_UNLESS(std::isfinite(K.cx) && std::isfinite(K.cy), "intrinsics: cx, cy must be finite", K.cx, K.cy);
}

}  // namespace

void RendererConfig::CheckRelations(const RendererConfig& c, const ConfigPath& where) {
  if (c.camera_name.empty()) where.Fail("camera_name", "must not be empty");
  if (!(c.zfar_m > c.znear_m)) where.Fail("zfar_m", "must be finite and > znear_m (got " + std::to_string(c.zfar_m) + ")");
}

std::int32_t GeomLabel(const mjModel* m, int geom_id) {
  DECLUTTER_THROW_UNLESS(geom_id >= 0 && geom_id < m->ngeom, geom_id, m->ngeom);
  const std::string geom = Name(m, mjOBJ_GEOM, geom_id);
  const int body_id = m->geom_bodyid[geom_id];
  if (const std::int32_t id = ObjectIdFromName(geom); id >= 0) return id;
  if (const std::int32_t id = ObjectIdFromName(Name(m, mjOBJ_BODY, body_id)); id >= 0) return id;
  if (geom == "table_top") return perception::kLabelTable;
  if (StartsWith(geom, "bin_")) return perception::kLabelBin;
  // Robot: the geom's body or any ancestor below the world is an arm link or a gripper part.
  for (int b = body_id, guard = 0; b > 0 && guard < m->nbody; b = m->body_parentid[b], ++guard) {
    const std::string body = Name(m, mjOBJ_BODY, b);
    if (EndsWith(body, "_link") || StartsWith(body, "gripper_")) return perception::kLabelRobot;
  }
  return perception::kLabelNothing;
}

double FovyDegrees(double fy_px, int height_px) { return 2.0 * std::atan(0.5 * height_px / fy_px) * 180.0 / M_PI; }

double DepthStep(double z_m, double znear_m, double zfar_m) {
  // d = (1 - n/z) / (1 - n/f)  =>  dz/dd = z^2 (1 - n/f) / n; one step of a 24-bit buffer is 2^-24.
  return std::ldexp(1.0, -24) * z_m * z_m * (1.0 - znear_m / zfar_m) / znear_m;
}

struct OffscreenRenderer::Gl {
  OSMesaContext osmesa = nullptr;
  std::vector<std::uint8_t> osmesa_buffer;  // the default framebuffer OSMesa draws into (unused: FBO)
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  bool scene_made = false;
  bool context_made = false;
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model, const RendererConfig& config)
    : model_(model), config_(config), gl_(std::make_unique<Gl>()) {
  DECLUTTER_THROW_UNLESS(model != nullptr, "OffscreenRenderer: null model");
  ValidateConfig(config_, "renderer config");
  camera_id_ = mj_name2id(model, mjOBJ_CAMERA, config_.camera_name.c_str());
  if (camera_id_ < 0) throw BadInput("OffscreenRenderer: the model has no camera named '" + config_.camera_name + "'");
  buffer_width_ = model->vis.global.offwidth;
  buffer_height_ = model->vis.global.offheight;
  DECLUTTER_THROW_UNLESS(buffer_width_ > 0 && buffer_height_ > 0, buffer_width_, buffer_height_);
  geom_labels_.resize(model->ngeom);
  for (int g = 0; g < model->ngeom; ++g) geom_labels_[g] = GeomLabel(model, g);

  // RGBA colour, 24-bit depth, 8-bit stencil, no accumulation buffer (docs/facts/mujoco.md).
  gl_->osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!gl_->osmesa)
    throw Error("OffscreenRenderer: OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8) failed (is libosmesa6 installed?)");
  gl_->osmesa_buffer.resize(static_cast<std::size_t>(4) * buffer_width_ * buffer_height_);
  if (!OSMesaMakeCurrent(gl_->osmesa, gl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, buffer_width_, buffer_height_)) {
    OSMesaDestroyContext(gl_->osmesa);
    gl_->osmesa = nullptr;
    throw Error("OffscreenRenderer: OSMesaMakeCurrent failed for a " + std::to_string(buffer_width_) + "x" +
                std::to_string(buffer_height_) + " buffer");
  }
  const auto gl_string = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("unknown");
  };
  gl_renderer_ = gl_string(GL_RENDERER);
  gl_version_ = gl_string(GL_VERSION);

  mjv_defaultOption(&gl_->option);
  for (int i = 0; i < mjNGROUP; ++i) gl_->option.sitegroup[i] = 0;  // sites are not physical surfaces
  mjv_defaultCamera(&gl_->camera);
  gl_->camera.type = mjCAMERA_FIXED;
  gl_->camera.fixedcamid = camera_id_;
  mjv_defaultScene(&gl_->scene);
  mjv_makeScene(model, &gl_->scene, 2000);
  gl_->scene_made = true;

  // A shallow copy of the model struct with multisampling off: mjr_makeContext only reads the model.
  mjModel render_model = *model;
  render_model.vis.quality.offsamples = 0;
  mjr_defaultContext(&gl_->context);
  mjr_makeContext(&render_model, &gl_->context, mjFONTSCALE_100);
  gl_->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context);
  if (gl_->context.currentBuffer != mjFB_OFFSCREEN)
    throw Error("OffscreenRenderer: the MuJoCo off-screen framebuffer is not available (renderer " + gl_renderer_ + ")");
  const std::size_t n = static_cast<std::size_t>(buffer_width_) * buffer_height_;
  rgb_scratch_.resize(3 * n);
  depth_scratch_.resize(n);
}

OffscreenRenderer::~OffscreenRenderer() {
  if (gl_->osmesa) OSMesaMakeCurrent(gl_->osmesa, gl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, buffer_width_, buffer_height_);
  if (gl_->context_made) mjr_freeContext(&gl_->context);
  if (gl_->scene_made) mjv_freeScene(&gl_->scene);
  if (gl_->osmesa) OSMesaDestroyContext(gl_->osmesa);
}

Eigen::Isometry3d OffscreenRenderer::CameraPose(const mjData& data) const {
  // MuJoCo camera frame: x right, y up, looking along -z. Optical frame C: x right, y down, z forward.
  Eigen::Matrix3d R_BM;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_BM(r, c) = data.cam_xmat[9 * camera_id_ + 3 * r + c];
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() = R_BM * Eigen::Vector3d(1, -1, -1).asDiagonal();
  X_BC.translation() = Eigen::Vector3d(data.cam_xpos[3 * camera_id_], data.cam_xpos[3 * camera_id_ + 1],
                                       data.cam_xpos[3 * camera_id_ + 2]);
  return X_BC;
}

void OffscreenRenderer::Prepare(mjData* data, const Eigen::Isometry3d& X_BC, const CameraIntrinsics& K, bool segment,
                                bool shadows) {
  CheckIntrinsics(K, buffer_width_, buffer_height_);
  if (!OSMesaMakeCurrent(gl_->osmesa, gl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, buffer_width_, buffer_height_))
    throw Error("OffscreenRenderer: OSMesaMakeCurrent failed");
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context);
  mjv_updateScene(model_, data, &gl_->option, nullptr, &gl_->camera, mjCAT_STATIC | mjCAT_DYNAMIC, &gl_->scene);

  // The OpenGL camera, built from X_BC and K instead of the model camera's fovy (see the header).
  // mjr_render calls glFrustum(c - h, c + h, bottom, top, n, f) with h = W/H (top - bottom)/2, so for a
  // pixel centre u (GL window x = u + 0.5): fx = W n / (2h) = H n / (top - bottom) = fy,
  // cx = W (h - c) / (2h) - 1/2, and, rows counted from the top, cy = H top / (top - bottom) - 1/2.
  const double n = config_.znear_m;
  const Eigen::Vector3d pos = X_BC.translation();
  const Eigen::Vector3d forward = X_BC.linear().col(2);
  const Eigen::Vector3d up = -X_BC.linear().col(1);
  mjvGLCamera cam;
  for (int i = 0; i < 3; ++i) {
    cam.pos[i] = static_cast<float>(pos[i]);
    cam.forward[i] = static_cast<float>(forward[i]);
    cam.up[i] = static_cast<float>(up[i]);
  }
  cam.frustum_near = static_cast<float>(n);
  cam.frustum_far = static_cast<float>(config_.zfar_m);
  cam.frustum_center = static_cast<float>(n / K.fx * (0.5 * K.width - K.cx - 0.5));
  cam.frustum_top = static_cast<float>(n / K.fy * (K.cy + 0.5));
  cam.frustum_bottom = static_cast<float>(n / K.fy * (K.cy + 0.5 - K.height));
  gl_->scene.camera[0] = cam;
  gl_->scene.camera[1] = cam;
  gl_->scene.stereo = mjSTEREO_NONE;
  gl_->scene.enabletransform = 0;

  mjvScene& s = gl_->scene;
  s.flags[mjRND_SHADOW] = shadows ? 1 : 0;
  s.flags[mjRND_REFLECTION] = 0;
  s.flags[mjRND_SKYBOX] = 0;
  s.flags[mjRND_FOG] = 0;
  s.flags[mjRND_HAZE] = 0;
  s.flags[mjRND_WIREFRAME] = 0;
  s.flags[mjRND_SEGMENT] = segment ? 1 : 0;
  s.flags[mjRND_IDCOLOR] = segment ? 1 : 0;
  const mjrRect viewport = {0, 0, K.width, K.height};
  mjr_render(viewport, &gl_->scene, &gl_->context);
}

void OffscreenRenderer::ReadBack(const CameraIntrinsics& K, bool rgb, bool depth) {
  const mjrRect viewport = {0, 0, K.width, K.height};
  mjr_readPixels(rgb ? rgb_scratch_.data() : nullptr, depth ? depth_scratch_.data() : nullptr, viewport,
                 &gl_->context);
}

void OffscreenRenderer::RenderDepth(mjData* data, const Eigen::Isometry3d& X_BC, const CameraIntrinsics& K,
                                    std::vector<float>* depth_m, std::vector<std::uint8_t>* rgb) {
  DECLUTTER_THROW_UNLESS(depth_m != nullptr, "RenderDepth: null output");
  Prepare(data, X_BC, K, /*segment=*/false);
  ReadBack(K, rgb != nullptr, /*depth=*/true);
  const int W = K.width, H = K.height;
  depth_m->resize(static_cast<std::size_t>(W) * H);
  // z = n / (1 - d (1 - n/f)) with the planes actually passed to glFrustum; d = 1: nothing drawn.
  const double n = config_.znear_m;
  const double k = 1.0 - config_.znear_m / config_.zfar_m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < H; ++v) {
    const float* src = &depth_scratch_[static_cast<std::size_t>(H - 1 - v) * W];  // GL rows are bottom-up
    float* dst = &(*depth_m)[static_cast<std::size_t>(v) * W];
    for (int u = 0; u < W; ++u) {
      const double d = src[u];
      dst[u] = d >= 1.0 ? nan : static_cast<float>(n / (1.0 - d * k));
    }
  }
  if (rgb) {
    rgb->resize(3 * static_cast<std::size_t>(W) * H);
    for (int v = 0; v < H; ++v)
      std::copy_n(&rgb_scratch_[3 * static_cast<std::size_t>(H - 1 - v) * W], 3 * W,
                  &(*rgb)[3 * static_cast<std::size_t>(v) * W]);
  }
}

void OffscreenRenderer::RenderRgb(mjData* data, const Eigen::Isometry3d& X_BC, const CameraIntrinsics& K,
                                  std::vector<std::uint8_t>* rgb, bool shadows) {
  DECLUTTER_THROW_UNLESS(rgb != nullptr, "RenderRgb: null output");
  Prepare(data, X_BC, K, /*segment=*/false, shadows);
  ReadBack(K, /*rgb=*/true, /*depth=*/false);
  const int W = K.width, H = K.height;
  rgb->resize(3 * static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v)
    std::copy_n(&rgb_scratch_[3 * static_cast<std::size_t>(H - 1 - v) * W], 3 * W, &(*rgb)[3 * static_cast<std::size_t>(v) * W]);
}

void OffscreenRenderer::RenderLabels(mjData* data, const Eigen::Isometry3d& X_BC, const CameraIntrinsics& K,
                                     std::vector<std::int32_t>* labels) {
  DECLUTTER_THROW_UNLESS(labels != nullptr, "RenderLabels: null output");
  Prepare(data, X_BC, K, /*segment=*/true);
  ReadBack(K, /*rgb=*/true, /*depth=*/false);
  // With mjRND_IDCOLOR each abstract geom is drawn in the colour segid + 1 (r + 256 g + 65536 b);
  // black is the background. Map segid -> abstract geom -> model geom -> label.
  const mjvScene& s = gl_->scene;
  std::vector<std::int32_t> segid_label(static_cast<std::size_t>(s.ngeom) + 1, perception::kLabelNothing);
  for (int i = 0; i < s.ngeom; ++i) {
    const mjvGeom& g = s.geoms[i];
    if (g.segid < 0 || g.segid >= s.ngeom) continue;
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < model_->ngeom) segid_label[g.segid] = geom_labels_[g.objid];
  }
  const int W = K.width, H = K.height;
  labels->resize(static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v) {
    const std::uint8_t* src = &rgb_scratch_[3 * static_cast<std::size_t>(H - 1 - v) * W];
    std::int32_t* dst = &(*labels)[static_cast<std::size_t>(v) * W];
    for (int u = 0; u < W; ++u) {
      const int code = src[3 * u] | (src[3 * u + 1] << 8) | (src[3 * u + 2] << 16);
      const int segid = code - 1;
      dst[u] = (segid >= 0 && segid < s.ngeom) ? segid_label[segid] : perception::kLabelNothing;
    }
  }
}

}  // namespace declutter::sim
