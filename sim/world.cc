#include "sim/world.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "perception/depth_frame.h"

namespace declutter::sim {
namespace {

/// Shortest text that reads back as the same double.
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  // Prefer a shorter form when it round-trips (readable MJCF).
  for (int prec = 1; prec < 17; ++prec) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", prec, x);
    if (std::strtod(shorter, nullptr) == x) return shorter;
  }
  return buf;
}

std::string Vec(std::initializer_list<double> v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ' ';
    s += Num(x);
  }
  return s;
}

/// MuJoCo routes warnings through a global hook; keep them off MUJOCO_LOG.TXT and stderr spam:
/// SimWorld reads the warning counters in mjData instead.
void QuietWarning(const char* msg) { (void)msg; }

void InstallWarningHook() {
  static const bool installed = [] {
    mju_user_warning = &QuietWarning;
    return true;
  }();
  (void)installed;
}

/// Appends the XML fragment `xml` (one or more elements) as children of `parent`.
void AppendFragment(tinyxml2::XMLElement* parent, const std::string& xml) {
  tinyxml2::XMLDocument frag;
  const std::string wrapped = "<fragment>" + xml + "</fragment>";
  DECLUTTER_DEMAND(frag.Parse(wrapped.c_str()) == tinyxml2::XML_SUCCESS, frag.ErrorStr(), xml);
  for (const tinyxml2::XMLNode* n = frag.RootElement()->FirstChild(); n; n = n->NextSibling()) {
    parent->InsertEndChild(n->DeepClone(parent->GetDocument()));
  }
}

tinyxml2::XMLElement* FindSiteParent(tinyxml2::XMLElement* e, const char* site_name, tinyxml2::XMLElement** site) {
  for (tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::strcmp(c->Name(), "site") == 0 && c->Attribute("name") && std::strcmp(c->Attribute("name"), site_name) == 0) {
      *site = c;
      return e;
    }
    if (tinyxml2::XMLElement* found = FindSiteParent(c, site_name, site)) return found;
  }
  return nullptr;
}

tinyxml2::XMLElement* ChildOrNew(tinyxml2::XMLElement* parent, const char* name) {
  tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  if (!e) e = parent->InsertNewChildElement(name);
  return e;
}

/// Contact softness of the finger pads. MuJoCo's soft contacts let a held object creep along the
/// pads at a speed proportional to its load and to the square of the contact's time constant: with
/// the pads' parameters averaged with the object's defaults (time constant 15 ms), 50 g objects
/// held by their top 2 cm crept 1-1.5 cm toward the fingertips while the arm swung them to the bin
/// and fell out (bench seeds 2, 45, 58, 82). solmix makes the pads' own values govern their
/// contacts; a 5 ms time constant (2.5 time steps, as the bin's) cuts the creep about fourfold
/// (tests/control/motion_sim_test.cc). Friction stays that of gripper.json.
constexpr const char* kPadContact = "solref=\"0.005 1\" solimp=\"0.95 0.99 0.001\" solmix=\"1000\"";

std::string GripperXml(const GripperDimensions& g, const char* pos, const char* quat) {
  const double palm_h = g.palm_height_m();
  const double stroke = 0.5 * (g.opening_width_m - g.closed_width_m);
  const double finger_x = 0.5 * g.closed_width_m + 0.5 * g.finger_thickness_m;  // finger centre when closed
  const double finger_z = palm_h + 0.5 * g.finger_length_m;
  const double damping = 2.0 * std::sqrt(g.finger_kp_n_per_m * g.finger_mass_kg);  // critical damping
  std::ostringstream x;
  x << "<body name=\"gripper_palm\" childclass=\"robot\" pos=\"" << pos << "\"" << (quat ? std::string(" quat=\"") + quat + "\"" : "")
    << ">"
    << "<geom name=\"gripper_palm\" type=\"box\" pos=\"" << Vec({0, 0, 0.5 * palm_h}) << "\" size=\""
    << Vec({0.5 * g.open_outer_width_m(), 0.5 * g.finger_depth_m, 0.5 * palm_h}) << "\" mass=\"" << Num(g.palm_mass_kg)
    << "\" rgba=\"0.25 0.25 0.28 1\"/>"
    << "<site name=\"gripper_tcp\" pos=\"" << Vec({0, 0, g.tcp_from_mount_m}) << "\" size=\"0.004\"/>";
  const char* names[2] = {"left", "right"};
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    x << "<body name=\"gripper_finger_" << names[side] << "\" pos=\"" << Vec({s * finger_x, 0, finger_z}) << "\">"
      << "<joint name=\"gripper_" << names[side] << "\" type=\"slide\" axis=\"" << Vec({s, 0, 0})
      << "\" limited=\"true\" range=\"0 " << Num(stroke) << "\" damping=\"" << Num(damping) << "\" armature=\"0.001\"/>"
      << "<geom name=\"gripper_finger_" << names[side] << "\" type=\"box\" size=\""
      << Vec({0.5 * g.finger_thickness_m, 0.5 * g.finger_depth_m, 0.5 * g.finger_length_m}) << "\" mass=\""
      << Num(g.finger_mass_kg) << "\" friction=\"" << Num(g.finger_friction)
      << " " << Num(g.finger_torsional_friction_m) << " 0.0001\" condim=\"4\" " << kPadContact << " rgba=\"0.2 0.2 0.22 1\"/>"
      << "</body>";
  }
  x << "</body>";
  return x.str();
}

std::string GripperActuatorXml(const GripperDimensions& g) {
  const double stroke = 0.5 * (g.opening_width_m - g.closed_width_m);
  const double overdrive = g.finger_force_limit_n / g.finger_kp_n_per_m;
  std::ostringstream x;
  for (const char* side : {"left", "right"}) {
    x << "<position name=\"gripper_" << side << "_servo\" joint=\"gripper_" << side << "\" kp=\""
      << Num(g.finger_kp_n_per_m) << "\" ctrllimited=\"true\" ctrlrange=\"" << Vec({-overdrive, stroke})
      << "\" forcelimited=\"true\" forcerange=\"" << Vec({-g.finger_force_limit_n, g.finger_force_limit_n}) << "\"/>";
  }
  return x.str();
}

std::string EnvironmentXml(const WorldSpec& w) {
  std::ostringstream x;
  const char* env = " contype=\"1\" conaffinity=\"3\"";
  x << "<light name=\"ceiling\" directional=\"true\" pos=\"0.6 0 3\" dir=\"0 0 -1\" diffuse=\"0.7 0.7 0.7\" specular=\"0.1 0.1 0.1\"/>"
    << "<light name=\"side\" directional=\"true\" pos=\"2 2 2\" dir=\"-1 -1 -1\" diffuse=\"0.3 0.3 0.3\" specular=\"0 0 0\"/>";
  x << "<geom name=\"floor\" type=\"plane\" pos=\"" << Vec({0, 0, w.floor_z_m}) << "\" size=\"4 4 0.1\" rgba=\"0.45 0.45 0.42 1\""
    << env << "/>";
  const TableSpec& t = w.table;
  x << "<geom name=\"table_top\" type=\"box\" pos=\"" << Vec({t.center_m.x(), t.center_m.y(), t.top_z_m - 0.5 * t.thickness_m})
    << "\" size=\"" << Vec({0.5 * t.size_m.x(), 0.5 * t.size_m.y(), 0.5 * t.thickness_m}) << "\" friction=\""
    << Num(t.friction) << " 0.005 0.0001\" rgba=\"0.62 0.5 0.36 1\"" << env << "/>";
  const BinSpec& b = w.bin;
  const double th = b.wall_thickness_m;
  // Dropped objects hit the bin at about 3 m/s: a stiffer contact than MuJoCo's default (time
  // constant 5 ms instead of 20 ms, still above 2 time steps), and a floor block about as thick as
  // the bin is wide. MuJoCo 2.2.2 collides cylinders with boxes by MPR, which measures the
  // penetration along the line between the two geoms' centres: on a thin slab hit away from its
  // centre that line is nearly horizontal, the contact normal tilts sideways and a light cylinder
  // landing on its rim is pushed into the slab and out through its underside (with a 5 cm slab, 26
  // of 96 drops of a 50 g cylinder at the four drop points fell through; tests/sim/world_test.cc).
  // Under a block whose centre lies well below its top face the line stays close to the normal.
  const double inner_width = std::min(b.outer_size_m.x(), b.outer_size_m.y()) - 2 * th;
  const double slab = std::max({th, 0.05, std::min(inner_width, b.floor_z_m - w.floor_z_m - 0.05)});
  const double bottom = b.floor_z_m - slab;  // underside of the bin's floor slab
  const double hx = 0.5 * b.outer_size_m.x(), hy = 0.5 * b.outer_size_m.y();
  const double wall_z = b.floor_z_m + 0.5 * (b.wall_height_m - slab);  // walls from the slab's underside to the rim
  const double wall_hz = 0.5 * (b.wall_height_m + slab);
  const char* bin_rgba = " rgba=\"0.2 0.35 0.6 1\" solref=\"0.005 1\"";
  x << "<geom name=\"bin_floor\" type=\"box\" pos=\"" << Vec({b.center_m.x(), b.center_m.y(), b.floor_z_m - 0.5 * slab})
    << "\" size=\"" << Vec({hx, hy, 0.5 * slab}) << "\"" << bin_rgba << env << "/>";
  x << "<geom name=\"bin_wall_xneg\" type=\"box\" pos=\"" << Vec({b.center_m.x() - hx + 0.5 * th, b.center_m.y(), wall_z})
    << "\" size=\"" << Vec({0.5 * th, hy, wall_hz}) << "\"" << bin_rgba << env << "/>";
  x << "<geom name=\"bin_wall_xpos\" type=\"box\" pos=\"" << Vec({b.center_m.x() + hx - 0.5 * th, b.center_m.y(), wall_z})
    << "\" size=\"" << Vec({0.5 * th, hy, wall_hz}) << "\"" << bin_rgba << env << "/>";
  x << "<geom name=\"bin_wall_yneg\" type=\"box\" pos=\"" << Vec({b.center_m.x(), b.center_m.y() - hy + 0.5 * th, wall_z})
    << "\" size=\"" << Vec({hx - th, 0.5 * th, wall_hz}) << "\"" << bin_rgba << env << "/>";
  x << "<geom name=\"bin_wall_ypos\" type=\"box\" pos=\"" << Vec({b.center_m.x(), b.center_m.y() + hy - 0.5 * th, wall_z})
    << "\" size=\"" << Vec({hx - th, 0.5 * th, wall_hz}) << "\"" << bin_rgba << env << "/>";
  if (bottom > w.floor_z_m + 1e-6) {  // a stand from the floor up to the bin
    x << "<geom name=\"bin_stand\" type=\"box\" pos=\"" << Vec({b.center_m.x(), b.center_m.y(), 0.5 * (bottom + w.floor_z_m)})
      << "\" size=\"" << Vec({0.8 * hx, 0.8 * hy, 0.5 * (bottom - w.floor_z_m)}) << "\" rgba=\"0.3 0.3 0.3 1\"" << env << "/>";
  }
  // The Kinect: MuJoCo cameras look along their -z with +y up in the image.
  const CameraMountSpec& c = w.camera;
  const Eigen::Vector3d z_cam = -(c.look_at_m - c.position_m).normalized();
  Eigen::Vector3d y_cam = c.image_up_m - c.image_up_m.dot(z_cam) * z_cam;
  DECLUTTER_THROW_UNLESS(y_cam.norm() > 1e-6, "world.camera.image_up_m is parallel to the optical axis");
  y_cam.normalize();
  const Eigen::Vector3d x_cam = y_cam.cross(z_cam);
  const perception::CameraIntrinsics k;
  const double fovy_deg = 2.0 * std::atan(0.5 * k.height / k.fy) * 180.0 / M_PI;
  x << "<camera name=\"kinect\" mode=\"fixed\" pos=\"" << Vec({c.position_m.x(), c.position_m.y(), c.position_m.z()})
    << "\" xyaxes=\"" << Vec({x_cam.x(), x_cam.y(), x_cam.z(), y_cam.x(), y_cam.y(), y_cam.z()}) << "\" fovy=\""
    << Num(fovy_deg) << "\"/>";
  return x.str();
}

std::string ObjectXml(const SceneObject& o) {
  std::ostringstream x;
  const std::string name = "object_" + std::to_string(o.id.value());
  const Eigen::Quaterniond q = o.orientation.normalized();
  x << "<body name=\"" << name << "\" pos=\"" << Vec({o.position_m.x(), o.position_m.y(), o.position_m.z()}) << "\" quat=\""
    << Vec({q.w(), q.x(), q.y(), q.z()}) << "\">"
    << "<freejoint name=\"" << name << "\"/>"
    << "<geom name=\"" << name << "\" class=\"object\" ";
  if (o.shape == ShapeType::kBox) {
    x << "type=\"box\" size=\"" << Vec({0.5 * o.size_m.x(), 0.5 * o.size_m.y(), 0.5 * o.size_m.z()}) << "\"";
  } else {
    x << "type=\"cylinder\" size=\"" << Vec({o.radius_m, 0.5 * o.height_m}) << "\"";
  }
  x << " mass=\"" << Num(o.mass_kg) << "\" friction=\"" << Num(o.friction) << " 0.005 0.0001\" rgba=\""
    << Vec({o.rgba[0], o.rgba[1], o.rgba[2], o.rgba[3]}) << "\"/></body>";
  return x.str();
}

double BoundingRadius(const SceneObject& o) {
  if (o.shape == ShapeType::kBox) return 0.5 * o.size_m.norm();
  return std::hypot(o.radius_m, 0.5 * o.height_m);
}

}  // namespace

WorldSources DefaultWorldSources() {
  WorldSources s;
  s.wam_mjcf_path = DataPath("models/wam.xml");
  s.gripper = DefaultGripperDimensions();
  return s;
}

std::string BuildWorldXml(const Scene& scene, const WorldSources& sources) {
  const std::string path = sources.wam_mjcf_path.empty() ? DataPath("models/wam.xml") : sources.wam_mjcf_path;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw BadInput(path + ": cannot parse MJCF: " + doc.ErrorStr());
  }
  tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::strcmp(root->Name(), "mujoco") != 0) throw BadInput(path + ": root element must be <mujoco>");
  tinyxml2::XMLElement* worldbody = root->FirstChildElement("worldbody");
  if (!worldbody) throw BadInput(path + ": no <worldbody>");
  tinyxml2::XMLElement* site = nullptr;
  tinyxml2::XMLElement* mount = FindSiteParent(worldbody, "tool_plate", &site);
  if (!mount) throw BadInput(path + ": no site named \"tool_plate\" to mount the gripper on");

  root->SetAttribute("model", ("declutter_" + (scene.name.empty() ? std::string("scene") : scene.name)).c_str());
  // Options and sizes.
  tinyxml2::XMLElement* option = ChildOrNew(root, "option");
  option->SetAttribute("timestep", "0.002");
  option->SetAttribute("cone", "elliptic");
  option->SetAttribute("impratio", "10");
  // Multi-point convex collisions: without them a cylinder standing on a box touches it at one
  // point per step and never comes to rest.
  ChildOrNew(option, "flag")->SetAttribute("multiccd", "enable");
  tinyxml2::XMLElement* size = ChildOrNew(root, "size");
  // Room for 20 objects in clutter (about 300 contacts, 3 rows each with elliptic cones). MuJoCo
  // 2.2.2 sizes its solver stack from njmax quadratically (njmax 1000: about 40 MB per mjData).
  size->SetAttribute("njmax", "1000");
  size->SetAttribute("nconmax", "300");
  tinyxml2::XMLElement* visual = ChildOrNew(root, "visual");
  tinyxml2::XMLElement* global = ChildOrNew(visual, "global");
  global->SetAttribute("offwidth", "640");
  global->SetAttribute("offheight", "480");
  // Default class of scene objects.
  tinyxml2::XMLElement* defaults = ChildOrNew(root, "default");
  AppendFragment(defaults, "<default class=\"object\"><geom contype=\"1\" conaffinity=\"3\" condim=\"3\"/></default>");

  // The gripper on the tool plate.
  const char* site_pos = site->Attribute("pos") ? site->Attribute("pos") : "0 0 0";
  const char* site_quat = site->Attribute("quat");
  AppendFragment(mount, GripperXml(sources.gripper, site_pos, site_quat));
  // Environment and objects.
  AppendFragment(worldbody, EnvironmentXml(scene.world));
  for (const SceneObject& o : scene.objects) AppendFragment(worldbody, ObjectXml(o));
  // Finger servos after the arm motors.
  tinyxml2::XMLElement* actuator = ChildOrNew(root, "actuator");
  AppendFragment(actuator, GripperActuatorXml(sources.gripper));
  // The fingers move symmetrically, like the real gripper's linkage (a joint coupling, not a weld).
  AppendFragment(ChildOrNew(root, "equality"),
                 "<joint name=\"gripper_coupling\" joint1=\"gripper_left\" joint2=\"gripper_right\" polycoef=\"0 1 0 0 0\"/>");

  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

ModelPtr CompileMjcf(const std::string& xml) {
  InstallWarningHook();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "declutter_world.xml";
  DECLUTTER_DEMAND(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) == 0, "mjVFS full");
  const int index = mj_findFileVFS(vfs.get(), name);
  DECLUTTER_DEMAND(index >= 0);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw Error(std::string("MuJoCo could not compile the world: ") + error);
  return ModelPtr(m);
}

SimWorld::SimWorld(const Scene& scene, SimWorldConfig config, const WorldSources& sources)
    : scene_(scene), gripper_(sources.gripper), config_(config) {
  ValidateConfig(config_, "SimWorldConfig");
  model_ = CompileMjcf(BuildWorldXml(scene, sources));
  data_ = DataPtr(mj_makeData(model_.get()));
  const mjModel* m = model_.get();
  for (int i = 0; i < control::kNumJoints; ++i) {
    const std::string jn = "wam_j" + std::to_string(i + 1);
    const int j = mj_name2id(m, mjOBJ_JOINT, jn.c_str());
    DECLUTTER_DEMAND(j >= 0 && m->jnt_qposadr[j] == i && m->jnt_dofadr[j] == i, jn);
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, (jn + "_motor").c_str());
    DECLUTTER_DEMAND(a == i, jn + "_motor must be actuator " + std::to_string(i));
  }
  const int jl = mj_name2id(m, mjOBJ_JOINT, "gripper_left");
  const int jr = mj_name2id(m, mjOBJ_JOINT, "gripper_right");
  DECLUTTER_DEMAND(jl >= 0 && jr >= 0);
  finger_left_qpos_ = m->jnt_qposadr[jl];
  finger_right_qpos_ = m->jnt_qposadr[jr];
  DECLUTTER_DEMAND(finger_left_qpos_ == 7 && finger_right_qpos_ == 8, finger_left_qpos_, finger_right_qpos_);
  DECLUTTER_DEMAND(m->nu == control::kNumJoints + 2, m->nu);
  tcp_site_ = mj_name2id(m, mjOBJ_SITE, "gripper_tcp");
  tool_site_ = mj_name2id(m, mjOBJ_SITE, "tool_plate");
  camera_id_ = mj_name2id(m, mjOBJ_CAMERA, "kinect");
  DECLUTTER_DEMAND(tcp_site_ >= 0 && tool_site_ >= 0 && camera_id_ >= 0);
  for (const SceneObject& o : scene_.objects) {
    const std::string name = "object_" + std::to_string(o.id.value());
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    DECLUTTER_DEMAND(b >= 0 && g >= 0 && j >= 0, name);
    object_body_.push_back(b);
    object_geom_.push_back(g);
    object_qpos_.push_back(m->jnt_qposadr[j]);
    object_dof_.push_back(m->jnt_dofadr[j]);
    object_radius_m_.push_back(BoundingRadius(o));
  }
  control::JointVector home;
  for (int i = 0; i < control::kNumJoints; ++i) home[i] = scene_.world.home_q_rad[i];
  ResetArm(home);
  OpenGripper();
  const double stroke = 0.5 * (gripper_.opening_width_m - gripper_.closed_width_m);
  data_->qpos[finger_left_qpos_] = stroke;
  data_->qpos[finger_right_qpos_] = stroke;
  Forward();
}

SimWorld::~SimWorld() = default;
SimWorld::SimWorld(SimWorld&&) noexcept = default;
SimWorld& SimWorld::operator=(SimWorld&&) noexcept = default;

void SimWorld::ResetArm(const control::JointVector& q) {
  DECLUTTER_THROW_UNLESS(q.allFinite(), q.transpose());
  for (int i = 0; i < control::kNumJoints; ++i) {
    data_->qpos[i] = q[i];
    data_->qvel[i] = 0.0;
  }
  q_target_ = q;
  qd_target_.setZero();
  status_ = SimStatus::kOk;
  status_message_.clear();
  bad_qacc_count_ = data_->warning[mjWARN_BADQACC].number;
  Forward();
}

void SimWorld::SetArmTarget(const control::JointVector& q, const control::JointVector& qd) {
  DECLUTTER_THROW_UNLESS(q.allFinite() && qd.allFinite(), q.transpose(), qd.transpose());
  q_target_ = q;
  qd_target_ = qd;
}

control::JointVector SimWorld::ArmPositions() const { return Eigen::Map<const control::JointVector>(data_->qpos); }
control::JointVector SimWorld::ArmVelocities() const { return Eigen::Map<const control::JointVector>(data_->qvel); }

void SimWorld::SetGripperOpening(double gap_m) {
  DECLUTTER_THROW_UNLESS(std::isfinite(gap_m), gap_m);
  const double gap = std::clamp(gap_m, gripper_.closed_width_m, gripper_.opening_width_m);
  const double target = 0.5 * (gap - gripper_.closed_width_m);
  data_->ctrl[control::kNumJoints] = target;
  data_->ctrl[control::kNumJoints + 1] = target;
}

void SimWorld::OpenGripper() { SetGripperOpening(gripper_.opening_width_m); }

void SimWorld::CloseGripper() {
  const double overdrive = gripper_.finger_force_limit_n / gripper_.finger_kp_n_per_m;
  data_->ctrl[control::kNumJoints] = -overdrive;
  data_->ctrl[control::kNumJoints + 1] = -overdrive;
}

double SimWorld::GripperOpening() const {
  return gripper_.closed_width_m + data_->qpos[finger_left_qpos_] + data_->qpos[finger_right_qpos_];
}

SimStatus SimWorld::Step(int n) {
  DECLUTTER_THROW_UNLESS(n >= 0, n);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const ControllerConfig& c = config_.controller;
  for (int k = 0; k < n; ++k) {
    mj_step1(m, d);  // positions and velocities: qfrc_bias at the current state
    for (int i = 0; i < control::kNumJoints; ++i) {
      double tau = c.kp[i] * (q_target_[i] - d->qpos[i]) + c.kd[i] * (qd_target_[i] - d->qvel[i]);
      if (c.gravity_compensation) tau += d->qfrc_bias[i];
      const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
      d->ctrl[i] = std::isfinite(tau) ? std::clamp(tau, lo, hi) : 0.0;
    }
    mj_step2(m, d);
    if (step_observer_) step_observer_(*d);
  }
  mj_kinematics(m, d);
  CheckState();
  return status_;
}

void SimWorld::CheckState() {
  if (status_ != SimStatus::kOk) return;
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  std::ostringstream why;
  if (d->warning[mjWARN_BADQACC].number != bad_qacc_count_ || d->warning[mjWARN_BADQPOS].number > 0 ||
      d->warning[mjWARN_BADQVEL].number > 0) {
    why << "MuJoCo reported a bad state (qacc/qpos/qvel not finite) at t = " << d->time << " s and reset it";
  } else if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0) {
    why << "MuJoCo ran out of contact/constraint space (nconmax " << m->nconmax << ", njmax " << m->njmax
        << ") at t = " << d->time << " s: contacts were dropped";
  } else {
    for (int i = 0; i < m->nq; ++i) {
      if (!std::isfinite(d->qpos[i])) {
        why << "qpos[" << i << "] is not finite at t = " << d->time << " s";
        break;
      }
    }
    for (int i = 0; why.tellp() == 0 && i < m->nv; ++i) {
      if (!std::isfinite(d->qvel[i])) why << "qvel[" << i << "] is not finite at t = " << d->time << " s";
    }
    for (int k = 0; why.tellp() == 0 && k < num_objects(); ++k) {
      const double v = ObjectSpeed(k);
      if (v > config_.max_object_speed_mps) {
        why << "object " << scene_.objects[k].id << " moves at " << v << " m/s (> " << config_.max_object_speed_mps
            << ") at t = " << d->time << " s";
      }
    }
  }
  if (why.tellp() > 0) {
    status_ = SimStatus::kUnstable;
    status_message_ = why.str();
  }
}

SettleResult SimWorld::Settle(double max_time_s, double speed_threshold_mps) {
  DECLUTTER_THROW_UNLESS(max_time_s >= 0.0 && speed_threshold_mps > 0.0, max_time_s, speed_threshold_mps);
  const double dt = model_->opt.timestep;
  const int chunk = std::max(1, static_cast<int>(std::lround(0.01 / dt)));  // check every 10 ms
  const double t0 = time_s();
  double calm_since = t0;
  SettleResult r;
  const long max_chunks = static_cast<long>(std::ceil(max_time_s / (chunk * dt))) + 1;
  for (long c = 0; c < max_chunks; ++c) {
    double vmax = 0.0;
    for (int k = 0; k < num_objects(); ++k) vmax = std::max(vmax, ObjectSpeed(k));
    r.max_speed_mps = vmax;
    if (vmax >= speed_threshold_mps) calm_since = time_s();
    if (time_s() - calm_since >= config_.settle_window_s - 1e-9) {
      r.settled = true;
      break;
    }
    if (time_s() - t0 >= max_time_s) break;
    if (Step(chunk) != SimStatus::kOk) break;
  }
  r.time_s = time_s() - t0;
  r.status = status_;
  return r;
}

void SimWorld::Forward() { mj_forward(model_.get(), data_.get()); }

double SimWorld::time_s() const { return data_->time; }

Eigen::Isometry3d SimWorld::ObjectPose(int index) const {
  DECLUTTER_THROW_UNLESS(index >= 0 && index < num_objects(), index);
  const double* q = data_->qpos + object_qpos_[index];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  X.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return X;
}

double SimWorld::ObjectSpeed(int index) const {
  const double* v = data_->qvel + object_dof_[index];
  const double lin = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double ang = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
  return lin + ang * object_radius_m_[index];
}

Scene SimWorld::CurrentScene() const {
  Scene s = scene_;
  for (int k = 0; k < num_objects(); ++k) {
    const double* q = data_->qpos + object_qpos_[k];
    s.objects[k].position_m = Eigen::Vector3d(q[0], q[1], q[2]);
    Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
    quat.normalize();
    if (quat.w() < 0) quat.coeffs() = -quat.coeffs();  // one sign for the same rotation
    s.objects[k].orientation = quat;
  }
  return s;
}

void SimWorld::RestoreObjects(const Scene& scene) {
  DECLUTTER_THROW_UNLESS(static_cast<int>(scene.objects.size()) == num_objects(), scene.objects.size(), num_objects());
  for (int k = 0; k < num_objects(); ++k) {
    DECLUTTER_THROW_UNLESS(scene.objects[k].id == scene_.objects[k].id, scene.objects[k].id, scene_.objects[k].id);
    double* q = data_->qpos + object_qpos_[k];
    const SceneObject& o = scene.objects[k];
    const Eigen::Quaterniond quat = o.orientation.normalized();
    q[0] = o.position_m.x();
    q[1] = o.position_m.y();
    q[2] = o.position_m.z();
    q[3] = quat.w();
    q[4] = quat.x();
    q[5] = quat.y();
    q[6] = quat.z();
    for (int i = 0; i < 6; ++i) data_->qvel[object_dof_[k] + i] = 0.0;
  }
  status_ = SimStatus::kOk;
  status_message_.clear();
  bad_qacc_count_ = data_->warning[mjWARN_BADQACC].number;
  Forward();
}

Eigen::Isometry3d SimWorld::SitePose(int site_id) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double* p = data_->site_xpos + 3 * site_id;
  const double* R = data_->site_xmat + 9 * site_id;
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
  return X;
}

Eigen::Isometry3d SimWorld::X_BTcp() const { return SitePose(tcp_site_); }
Eigen::Isometry3d SimWorld::X_BToolPlate() const { return SitePose(tool_site_); }

}  // namespace declutter::sim
