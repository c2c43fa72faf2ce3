// URDF (models/wam.urdf, the source of the kinematics) against the DH table and against the MJCF
// world (models/wam.xml + the gripper built from models/gripper.json).

#include <catch2/catch.hpp>

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/gripper_dimensions.h"
#include "common/paths.h"
#include "common/rng.h"
#include "control/robot_description.h"
#include "sim/offscreen_renderer.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::sim;

namespace {

/// The URDF's chain base_link -> tool_plate, read with urdfdom (independent of our MJCF).
struct UrdfChain {
  std::vector<Eigen::Isometry3d> origin;  // joint origin in the parent link frame
  std::vector<Eigen::Vector3d> axis;      // joint axis in the child frame (zero for fixed joints)
  std::vector<double> lower, upper;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return X;
}

UrdfChain LoadChain() {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(DataPath("models/wam.urdf"));
  REQUIRE(model);
  std::vector<urdf::JointConstSharedPtr> joints;
  urdf::LinkConstSharedPtr link = model->getLink("tool_plate");
  REQUIRE(link);
  while (link->parent_joint) {
    joints.insert(joints.begin(), link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  REQUIRE(link->name == "base_link");
  UrdfChain c;
  for (const auto& j : joints) {
    c.origin.push_back(ToIsometry(j->parent_to_joint_origin_transform));
    if (j->type == urdf::Joint::REVOLUTE) {
      c.axis.emplace_back(j->axis.x, j->axis.y, j->axis.z);
      c.lower.push_back(j->limits->lower);
      c.upper.push_back(j->limits->upper);
    } else {
      REQUIRE(j->type == urdf::Joint::FIXED);
      c.axis.push_back(Eigen::Vector3d::Zero());
    }
  }
  REQUIRE(c.lower.size() == 7);
  return c;
}

Eigen::Isometry3d UrdfFk(const UrdfChain& c, const control::JointVector& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  int k = 0;
  for (std::size_t i = 0; i < c.origin.size(); ++i) {
    X = X * c.origin[i];
    if (c.axis[i].squaredNorm() > 0) X = X * Eigen::AngleAxisd(q[k++], c.axis[i].normalized());
  }
  return X;
}

/// Barrett's standard DH (docs/facts/wam.md §1.1), d7 = 0.06, frame 0 at the shoulder 0.346 m above the mount.
Eigen::Isometry3d DhFk(const control::JointVector& q) {
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
  const double d[7] = {0, 0, 0.55, 0, 0.3, 0, 0.06};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 0.346;
  for (int i = 0; i < 7; ++i) {
    X = X * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(a[i], 0, d[i]) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return X;
}

double RotationError(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

control::JointVector RandomQ(const UrdfChain& c, Rng* rng) {
  control::JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = rng->Uniform(c.lower[i], c.upper[i]);
  return q;
}

}  // namespace

TEST_CASE("URDF matches Barrett's DH table", "[sim][models]") {
  const UrdfChain chain = LoadChain();
  const Eigen::Isometry3d X0 = UrdfFk(chain, control::JointVector::Zero());
  CHECK(X0.translation().z() == Approx(1.256).margin(1e-12));
  CHECK(X0.translation().head<2>().norm() < 1e-12);
  Rng rng(20260101);
  double max_p = 0, max_r = 0;
  for (int n = 0; n < 1000; ++n) {
    const control::JointVector q = RandomQ(chain, &rng);
    const Eigen::Isometry3d Xu = UrdfFk(chain, q), Xd = DhFk(q);
    max_p = std::max(max_p, (Xu.translation() - Xd.translation()).norm());
    max_r = std::max(max_r, RotationError(Xu.linear(), Xd.linear()));
  }
  CHECK(max_p < 1e-9);
  CHECK(max_r < 1e-9);
}

TEST_CASE("MJCF TCP matches the URDF at 1000 random joint vectors", "[sim][models]") {
  const UrdfChain chain = LoadChain();
  const GripperDimensions g = DefaultGripperDimensions();
  Scene scene;
  scene.world = DefaultWorldSpec();
  ModelPtr m = CompileMjcf(BuildWorldXml(scene));
  DataPtr d(mj_makeData(m.get()));
  const int tcp = mj_name2id(m.get(), mjOBJ_SITE, "gripper_tcp");
  const int tool = mj_name2id(m.get(), mjOBJ_SITE, "tool_plate");
  REQUIRE(tcp >= 0);
  REQUIRE(tool >= 0);
  // The MJCF joints carry the URDF's limits.
  for (int i = 0; i < 7; ++i) {
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, ("wam_j" + std::to_string(i + 1)).c_str());
    REQUIRE(j == i);
    CHECK(m->jnt_limited[j] == 1);
    CHECK(m->jnt_range[2 * j] == chain.lower[i]);
    CHECK(m->jnt_range[2 * j + 1] == chain.upper[i]);
  }
  Rng rng(7);
  double max_p = 0, max_r = 0, max_tool = 0;
  for (int n = 0; n < 1000; ++n) {
    const control::JointVector q = RandomQ(chain, &rng);
    for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
    mj_kinematics(m.get(), d.get());
    const Eigen::Isometry3d X_BT = UrdfFk(chain, q) * Eigen::Translation3d(0, 0, g.tcp_from_mount_m);
    const Eigen::Vector3d p(d->site_xpos[3 * tcp], d->site_xpos[3 * tcp + 1], d->site_xpos[3 * tcp + 2]);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * tcp);
    const Eigen::Vector3d p_tool(d->site_xpos[3 * tool], d->site_xpos[3 * tool + 1], d->site_xpos[3 * tool + 2]);
    max_p = std::max(max_p, (p - X_BT.translation()).norm());
    max_r = std::max(max_r, RotationError(R, X_BT.linear()));
    max_tool = std::max(max_tool, (p_tool - UrdfFk(chain, q).translation()).norm());
  }
  INFO("max position error " << max_p << " m, rotation error " << max_r << " rad");
  CHECK(max_p < 1e-9);
  CHECK(max_r < 1e-9);
  CHECK(max_tool < 1e-9);
}

TEST_CASE("MJCF arm inertials, damping and effort limits match the URDF", "[sim][models]") {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(DataPath("models/wam.urdf"));
  REQUIRE(urdf);
  Scene scene;
  scene.world = DefaultWorldSpec();
  ModelPtr m = CompileMjcf(BuildWorldXml(scene));
  const char* links[7] = {"shoulder_yaw_link", "shoulder_pitch_link", "upper_arm_link", "forearm_link",
                          "wrist_yaw_link",    "wrist_pitch_link",    "wrist_palm_link"};
  for (int i = 0; i < 7; ++i) {
    INFO(links[i]);
    const auto link = urdf->getLink(links[i]);
    REQUIRE(link);
    const int b = mj_name2id(m.get(), mjOBJ_BODY, links[i]);
    REQUIRE(b >= 0);
    double mass = m->body_mass[b];
    if (i == 6) {  // the gripper is welded to wrist_palm_link in MuJoCo's body tree, but separate bodies
      CHECK(mj_name2id(m.get(), mjOBJ_BODY, "gripper_palm") > b);
    }
    CHECK(mass == Approx(link->inertial->mass).epsilon(1e-12));
    CHECK(m->body_ipos[3 * b] == Approx(link->inertial->origin.position.x).margin(1e-12));
    CHECK(m->body_ipos[3 * b + 1] == Approx(link->inertial->origin.position.y).margin(1e-12));
    CHECK(m->body_ipos[3 * b + 2] == Approx(link->inertial->origin.position.z).margin(1e-12));
    // Principal moments: the eigenvalues of the URDF tensor.
    Eigen::Matrix3d I;
    const auto& in = *link->inertial;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    Eigen::Vector3d mj(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    std::sort(mj.data(), mj.data() + 3);
    CHECK((ev - mj).norm() < 1e-10);
    const auto joint = link->parent_joint;
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, joint->name.c_str());
    REQUIRE(j >= 0);
    CHECK(m->dof_damping[m->jnt_dofadr[j]] == Approx(joint->dynamics->damping).epsilon(1e-12));
    CHECK(m->dof_frictionloss[m->jnt_dofadr[j]] == 0.0);
    CHECK(m->dof_armature[m->jnt_dofadr[j]] > 0.0);
    const int a = mj_name2id(m.get(), mjOBJ_ACTUATOR, (joint->name + "_motor").c_str());
    REQUIRE(a == i);
    CHECK(m->actuator_ctrllimited[a] == 1);
    CHECK(m->actuator_ctrlrange[2 * a] == -joint->limits->effort);
    CHECK(m->actuator_ctrlrange[2 * a + 1] == joint->limits->effort);
  }
}

namespace {

/// Pose of `link` in the root link of a URDF model for joint values `q` (by joint name; revolute:
/// angle about the axis, prismatic: slide along it), walking the parent joints with urdfdom.
Eigen::Isometry3d UrdfLinkPose(const urdf::ModelInterface& model, const std::string& link_name,
                               const std::map<std::string, double>& q) {
  urdf::LinkConstSharedPtr link = model.getLink(link_name);
  REQUIRE(link);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  while (link->parent_joint) {
    const urdf::JointConstSharedPtr& j = link->parent_joint;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    const auto it = q.find(j->name);
    const double v = it == q.end() ? 0.0 : it->second;
    if (j->type == urdf::Joint::REVOLUTE) motion = Eigen::AngleAxisd(v, axis.normalized());
    if (j->type == urdf::Joint::PRISMATIC) motion.translation() = v * axis;
    X = ToIsometry(j->parent_to_joint_origin_transform) * motion * X;
    link = model.getLink(j->parent_link_name);
  }
  return X;
}

Eigen::Isometry3d MjBodyPose(const mjModel* m, const mjData* d, const char* name) {
  const int b = mj_name2id(m, mjOBJ_BODY, name);
  REQUIRE(b >= 0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  X.linear() = Eigen::Quaterniond(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3])
                   .toRotationMatrix();
  return X;
}

}  // namespace

TEST_CASE("The generated robot description (WAM + gripper + camera) matches the MJCF world", "[sim][models]") {
  const GripperDimensions g = DefaultGripperDimensions();
  Scene scene;
  scene.world = DefaultWorldSpec();
  control::RobotDescriptionOptions names;
  const std::string text = control::RobotDescriptionUrdf(g, scene.world, names);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  REQUIRE(urdf);
  CHECK(urdf->getRoot()->name == "base_link");
  // The gripper's joints and limits come from models/gripper.json.
  for (const std::string& finger : names.gripper_joint_names) {
    const urdf::JointConstSharedPtr j = urdf->getJoint(finger);
    REQUIRE(j);
    CHECK(j->type == urdf::Joint::PRISMATIC);
    CHECK(j->limits->upper == Approx(0.5 * (g.opening_width_m - g.closed_width_m)).epsilon(1e-12));
  }
  for (const std::string& arm : names.arm_joint_names) CHECK(urdf->getJoint(arm));
  CHECK_FALSE(urdf->getJoint("wam_j1"));

  ModelPtr m = CompileMjcf(BuildWorldXml(scene));
  DataPtr d(mj_makeData(m.get()));
  const int tcp = mj_name2id(m.get(), mjOBJ_SITE, "gripper_tcp");
  const int jl = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "gripper_left")];
  const int jr = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "gripper_right")];
  Rng rng(22);
  double max_p = 0, max_r = 0;
  auto compare = [&](const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
    max_p = std::max(max_p, (A.translation() - B.translation()).norm());
    max_r = std::max(max_r, RotationError(A.linear(), B.linear()));
  };
  const UrdfChain chain = LoadChain();
  for (int n = 0; n < 200; ++n) {
    std::map<std::string, double> q;
    const control::JointVector qa = RandomQ(chain, &rng);
    for (int i = 0; i < 7; ++i) {
      d->qpos[i] = qa[i];
      q[names.arm_joint_names[i]] = qa[i];
    }
    const double stroke = 0.5 * (g.opening_width_m - g.closed_width_m);
    d->qpos[jl] = q[names.gripper_joint_names[0]] = rng.Uniform(0.0, stroke);
    d->qpos[jr] = q[names.gripper_joint_names[1]] = rng.Uniform(0.0, stroke);
    mj_kinematics(m.get(), d.get());
    compare(UrdfLinkPose(*urdf, "gripper_palm", q), MjBodyPose(m.get(), d.get(), "gripper_palm"));
    compare(UrdfLinkPose(*urdf, "gripper_finger_left", q), MjBodyPose(m.get(), d.get(), "gripper_finger_left"));
    compare(UrdfLinkPose(*urdf, "gripper_finger_right", q), MjBodyPose(m.get(), d.get(), "gripper_finger_right"));
    Eigen::Isometry3d X_tcp = Eigen::Isometry3d::Identity();
    X_tcp.translation() = Eigen::Vector3d(d->site_xpos[3 * tcp], d->site_xpos[3 * tcp + 1], d->site_xpos[3 * tcp + 2]);
    X_tcp.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * tcp);
    compare(UrdfLinkPose(*urdf, "gripper_tcp", q), X_tcp);
  }
  INFO("gripper links: max position error " << max_p << " m, rotation error " << max_r << " rad");
  CHECK(max_p < 1e-9);
  CHECK(max_r < 1e-9);
  // The camera's optical frame where the simulated Kinect renders from.
  mj_forward(m.get(), d.get());
  OffscreenRenderer renderer(m.get());
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*d);
  const Eigen::Isometry3d X_urdf = UrdfLinkPose(*urdf, names.camera_frame, {});
  CHECK((X_urdf.translation() - X_BC.translation()).norm() < 1e-9);
  CHECK(RotationError(X_urdf.linear(), X_BC.linear()) < 1e-9);
  CHECK(control::CameraPoseFromMount(scene.world.camera).isApprox(X_BC, 1e-12));
}
