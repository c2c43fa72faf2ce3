// The MuJoCo world: naming contract, gripper geometry from gripper.json, the joint controller, the
// camera and the arm's home pose, grasping by friction.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/gripper_dimensions.h"
#include "common/world_spec.h"
#include "perception/depth_frame.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::sim;

namespace {

Scene EmptyScene() {
  Scene s;
  s.name = "empty";
  s.world = DefaultWorldSpec();
  return s;
}

SceneObject Box(int id, Eigen::Vector3d size, Eigen::Vector3d pos) {
  SceneObject o;
  o.id = ObjectId(id);
  o.shape = ShapeType::kBox;
  o.size_m = size;
  o.position_m = pos;
  return o;
}

int Id(const mjModel* m, mjtObj type, const char* name) { return mj_name2id(m, type, name); }

}  // namespace

TEST_CASE("World follows the MJCF naming contract", "[sim][world]") {
  Scene scene = EmptyScene();
  scene.objects.push_back(Box(3, {0.05, 0.05, 0.05}, {0.55, 0.0, 0.025}));
  SimWorld world(scene);
  const mjModel* m = world.model();
  CHECK(m->opt.timestep == 0.002);
  for (const char* body : {"base_link", "shoulder_yaw_link", "shoulder_pitch_link", "upper_arm_link", "forearm_link",
                           "wrist_yaw_link", "wrist_pitch_link", "wrist_palm_link", "gripper_palm",
                           "gripper_finger_left", "gripper_finger_right", "object_3"}) {
    INFO(body);
    CHECK(Id(m, mjOBJ_BODY, body) >= 0);
  }
  for (int i = 0; i < 7; ++i) {
    const std::string j = "wam_j" + std::to_string(i + 1);
    CHECK(m->jnt_qposadr[Id(m, mjOBJ_JOINT, j.c_str())] == i);
    CHECK(Id(m, mjOBJ_ACTUATOR, (j + "_motor").c_str()) == i);
  }
  CHECK(m->jnt_qposadr[Id(m, mjOBJ_JOINT, "gripper_left")] == 7);
  CHECK(m->jnt_qposadr[Id(m, mjOBJ_JOINT, "gripper_right")] == 8);
  CHECK(m->jnt_qposadr[Id(m, mjOBJ_JOINT, "object_3")] == 9);
  CHECK(Id(m, mjOBJ_ACTUATOR, "gripper_left_servo") == 7);
  CHECK(Id(m, mjOBJ_ACTUATOR, "gripper_right_servo") == 8);
  for (const char* geom : {"floor", "table_top", "bin_floor", "bin_wall_xneg", "bin_wall_xpos", "bin_wall_yneg",
                           "bin_wall_ypos", "object_3", "gripper_palm", "gripper_finger_left", "gripper_finger_right"}) {
    INFO(geom);
    CHECK(Id(m, mjOBJ_GEOM, geom) >= 0);
  }
  CHECK(Id(m, mjOBJ_SITE, "tool_plate") >= 0);
  CHECK(Id(m, mjOBJ_SITE, "gripper_tcp") >= 0);
  CHECK(Id(m, mjOBJ_CAMERA, "kinect") >= 0);
  CHECK(m->vis.global.offwidth == 640);
  CHECK(m->vis.global.offheight == 480);
  // Every geom is environment, object or robot (body name ending in _link or starting with gripper_).
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string geom = mj_id2name(m, mjOBJ_GEOM, g) ? mj_id2name(m, mjOBJ_GEOM, g) : "";
    const std::string body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]) ? mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]) : "";
    INFO(geom << " on " << body);
    const bool robot = (body.size() > 5 && body.compare(body.size() - 5, 5, "_link") == 0) || body.rfind("gripper_", 0) == 0;
    const bool env = geom == "floor" || geom == "table_top" || geom.rfind("bin_", 0) == 0;
    const bool object = geom.rfind("object_", 0) == 0 && body == geom;
    CHECK((robot ? 1 : 0) + (env ? 1 : 0) + (object ? 1 : 0) == 1);
  }
  // The table top is at z = table.top_z_m.
  const int table = Id(m, mjOBJ_GEOM, "table_top");
  CHECK(m->geom_pos[3 * table + 2] + m->geom_size[3 * table + 2] == Approx(scene.world.table.top_z_m).margin(1e-12));
}

TEST_CASE("Gripper boxes in the MJCF equal gripper.json", "[sim][world]") {
  const GripperDimensions g = DefaultGripperDimensions();
  SimWorld world(EmptyScene());
  const mjModel* m = world.model();
  mjData* d = world.data();
  const int palm = Id(m, mjOBJ_GEOM, "gripper_palm");
  const int left = Id(m, mjOBJ_GEOM, "gripper_finger_left");
  const int right = Id(m, mjOBJ_GEOM, "gripper_finger_right");
  CHECK(2 * m->geom_size[3 * palm] == Approx(g.open_outer_width_m()));
  CHECK(2 * m->geom_size[3 * palm + 1] == Approx(g.finger_depth_m));
  CHECK(2 * m->geom_size[3 * palm + 2] == Approx(g.palm_height_m()));
  for (int f : {left, right}) {
    CHECK(2 * m->geom_size[3 * f] == Approx(g.finger_thickness_m));
    CHECK(2 * m->geom_size[3 * f + 1] == Approx(g.finger_depth_m));
    CHECK(2 * m->geom_size[3 * f + 2] == Approx(g.finger_length_m));
    CHECK(m->geom_friction[3 * f] == Approx(g.finger_friction));
    CHECK(m->geom_friction[3 * f + 1] == Approx(g.finger_torsional_friction_m));
    CHECK(m->geom_condim[f] == 4);
    CHECK(m->body_mass[m->geom_bodyid[f]] == Approx(g.finger_mass_kg));
  }
  CHECK(m->body_mass[m->geom_bodyid[palm]] == Approx(g.palm_mass_kg));
  // Servo stiffness and force limit.
  for (int a : {7, 8}) {
    CHECK(m->actuator_gainprm[a * mjNGAIN] == Approx(g.finger_kp_n_per_m));
    CHECK(m->actuator_forcelimited[a] == 1);
    CHECK(m->actuator_forcerange[2 * a + 1] == Approx(g.finger_force_limit_n));
  }
  // Inner-face gap, fingertip plane and TCP, measured in the tool-plate frame, open and closed.
  const int tool = Id(m, mjOBJ_SITE, "tool_plate");
  auto in_tool = [&](const double* p_B) {
    const Eigen::Vector3d p(p_B[0], p_B[1], p_B[2]);
    const Eigen::Vector3d o(d->site_xpos[3 * tool], d->site_xpos[3 * tool + 1], d->site_xpos[3 * tool + 2]);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * tool);
    return Eigen::Vector3d(R.transpose() * (p - o));
  };
  const double stroke = 0.5 * (g.opening_width_m - g.closed_width_m);
  for (double q : {0.0, stroke}) {
    d->qpos[7] = d->qpos[8] = q;
    mj_kinematics(m, d);
    const Eigen::Vector3d pl = in_tool(d->geom_xpos + 3 * left), pr = in_tool(d->geom_xpos + 3 * right);
    const double gap = (pl.x() - 0.5 * g.finger_thickness_m) - (pr.x() + 0.5 * g.finger_thickness_m);
    CHECK(gap == Approx(q == 0.0 ? g.closed_width_m : g.opening_width_m).margin(1e-12));
    CHECK(world.GripperOpening() == Approx(gap).margin(1e-12));
    CHECK(pl.z() + 0.5 * g.finger_length_m == Approx(g.tcp_from_mount_m).margin(1e-12));
    const Eigen::Vector3d tcp = in_tool(d->site_xpos + 3 * Id(m, mjOBJ_SITE, "gripper_tcp"));
    CHECK((tcp - Eigen::Vector3d(0, 0, g.tcp_from_mount_m)).norm() < 1e-12);
  }
}

TEST_CASE("Controller holds the home pose", "[sim][world]") {
  SimWorld world(EmptyScene());
  const control::JointVector home = world.ArmPositions();
  REQUIRE(world.Step(1500) == SimStatus::kOk);  // 3 s
  const control::JointVector err = world.ArmPositions() - home;
  INFO("joint error " << err.transpose());
  CHECK(err.cwiseAbs().maxCoeff() < 0.01);
  CHECK(world.ArmVelocities().cwiseAbs().maxCoeff() < 0.01);
  CHECK(world.time_s() == Approx(3.0));
}

TEST_CASE("Controller tracks a joint move and gravity compensation matters", "[sim][world]") {
  SimWorld world(EmptyScene());
  control::JointVector q = world.ArmPositions();
  const control::JointVector start = q;
  control::JointVector goal = start;
  goal << 0.3, -1.0, 0.2, 1.8, 0.2, 0.5, 0.3;
  // A 2 s smooth move (cosine blend), then 1 s hold.
  for (int k = 1; k <= 1000; ++k) {
    const double s = 0.5 - 0.5 * std::cos(M_PI * k / 1000.0);
    const double ds = 0.5 * M_PI * std::sin(M_PI * k / 1000.0) / 2.0;
    world.SetArmTarget(start + s * (goal - start), ds * (goal - start));
    REQUIRE(world.Step(1) == SimStatus::kOk);
  }
  world.SetArmTarget(goal);
  world.Step(500);
  CHECK((world.ArmPositions() - goal).cwiseAbs().maxCoeff() < 0.01);
  // Without gravity compensation the same gains sag measurably.
  SimWorldConfig cfg;
  cfg.controller.gravity_compensation = false;
  SimWorld sag(EmptyScene(), cfg);
  sag.ResetArm(goal);
  sag.Step(500);
  CHECK((sag.ArmPositions() - goal).cwiseAbs().maxCoeff() > 0.01);
}

TEST_CASE("Home pose keeps the arm out of the Kinect's view", "[sim][world]") {
  SimWorld world(EmptyScene());
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int cam = world.camera_id();
  const Eigen::Vector3d p_BC(d->cam_xpos[3 * cam], d->cam_xpos[3 * cam + 1], d->cam_xpos[3 * cam + 2]);
  const Eigen::Matrix3d R_BC = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->cam_xmat + 9 * cam);
  const perception::CameraIntrinsics k;
  int robot_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    const bool robot = (body.size() > 5 && body.compare(body.size() - 5, 5, "_link") == 0) || body.rfind("gripper_", 0) == 0;
    if (!robot) continue;
    ++robot_geoms;
    // The corners of a box that bounds the geom (cylinders: radius, radius, half-length).
    const double* s = m->geom_size + 3 * g;
    Eigen::Vector3d half(s[0], s[1], s[2]);
    if (m->geom_type[g] == mjGEOM_CYLINDER || m->geom_type[g] == mjGEOM_CAPSULE) half = Eigen::Vector3d(s[0], s[0], s[1] + (m->geom_type[g] == mjGEOM_CAPSULE ? s[0] : 0));
    const Eigen::Vector3d p(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner = p + R * Eigen::Vector3d((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                                            (c & 4 ? 1 : -1) * half.z());
      // MuJoCo camera frame: looks along -z, y up; optical frame C: x right, y down, z forward.
      const Eigen::Vector3d pc = R_BC.transpose() * (corner - p_BC);
      const double z = -pc.z();
      INFO(mj_id2name(m, mjOBJ_GEOM, g) << " corner " << corner.transpose());
      if (z <= 0) continue;
      const double u = k.cx + k.fx * pc.x() / z, v = k.cy - k.fy * pc.y() / z;
      const bool in_view = u >= 0 && u < k.width && v >= 0 && v < k.height;
      CHECK_FALSE(in_view);
    }
  }
  CHECK(robot_geoms >= 12);
}

TEST_CASE("Fingers hold a 0.5 kg box by friction while the arm moves", "[sim][world]") {
  // A pose with the gripper pointing straight down, 0.28 m above the table.
  control::JointVector q0;
  q0 << 0, 0.9, 0, 1.6, 0, 0.64, 0;
  SimWorld probe(EmptyScene());
  probe.ResetArm(q0);
  const Eigen::Isometry3d X_BT = probe.X_BTcp();
  REQUIRE(X_BT.linear().col(2).z() < -0.99);
  Scene scene = EmptyScene();
  SceneObject box = Box(0, {0.05, 0.04, 0.04}, X_BT * Eigen::Vector3d(0, 0, -0.0225));
  box.orientation = Eigen::Quaterniond(X_BT.linear());
  box.mass_kg = 0.5;
  box.friction = 0.6;
  scene.objects.push_back(box);
  SimWorld world(scene);
  world.ResetArm(q0);
  world.CloseGripper();
  world.Step(250);  // 0.5 s
  REQUIRE(world.status() == SimStatus::kOk);
  CHECK(world.GripperOpening() == Approx(0.05).margin(0.003));  // soft contacts: ~1 mm per finger at 20 N
  auto box_in_tcp = [&] { return Eigen::Vector3d(world.X_BTcp().inverse() * world.ObjectPose(0).translation()); };
  const Eigen::Vector3d held = box_in_tcp();
  // Swing J1 by 0.4 rad and J4 by -0.3 rad over 2 s, then hold 0.5 s.
  const control::JointVector start = world.ArmPositions();
  control::JointVector delta = control::JointVector::Zero();
  delta[0] = 0.4;
  delta[3] = -0.3;
  for (int k = 1; k <= 1000; ++k) {
    world.SetArmTarget(start + (0.5 - 0.5 * std::cos(M_PI * k / 1000.0)) * delta);
    world.Step(1);
  }
  world.Step(250);
  REQUIRE(world.status() == SimStatus::kOk);
  const double slip = (box_in_tcp() - held).norm();
  INFO("slip " << slip << " m; held at " << held.transpose());
  CHECK(slip < 0.01);
  CHECK(held.z() == Approx(-0.0225).margin(0.01));
  CHECK(std::abs(held.x()) < 0.002);  // the coupled fingers centre the box
  // Opening drops it.
  world.OpenGripper();
  world.Step(250);
  CHECK((box_in_tcp() - held).norm() > 0.05);
}

TEST_CASE("Bad states become a status, not a crash", "[sim][world]") {
  Scene scene = EmptyScene();
  scene.objects.push_back(Box(0, {0.05, 0.05, 0.05}, {0.55, 0.0, 0.025}));
  SimWorld world(scene);
  REQUIRE(world.Step(10) == SimStatus::kOk);
  // A NaN in the state: MuJoCo resets it; we record it.
  world.data()->qvel[world.model()->nv - 1] = std::nan("");
  CHECK(world.Step(5) == SimStatus::kUnstable);
  CHECK_FALSE(world.status_message().empty());
  CHECK(world.Step(5) == SimStatus::kUnstable);  // sticky
  // An absurd speed.
  SimWorld fast(scene);
  fast.data()->qvel[world.model()->nv - 6] = 100.0;  // object 0, 100 m/s along x
  CHECK(fast.Step(1) == SimStatus::kUnstable);
  INFO(fast.status_message());
  CHECK(fast.status_message().find("object 0") != std::string::npos);
  // Placing the objects again clears the status.
  fast.RestoreObjects(scene);
  CHECK(fast.status() == SimStatus::kOk);
  CHECK(fast.Step(10) == SimStatus::kOk);
}

TEST_CASE("Settle is bounded in time and reports whether objects came to rest", "[sim][world]") {
  Scene scene = EmptyScene();
  scene.objects.push_back(Box(0, {0.05, 0.05, 0.05}, {0.55, 0.0, 0.30}));  // dropped from 0.3 m
  SimWorld world(scene);
  const SettleResult quick = world.Settle(0.05, 0.005);
  CHECK_FALSE(quick.settled);
  CHECK(quick.time_s <= 0.05 + 0.011);
  const SettleResult full = world.Settle(3.0, 0.005);
  CHECK(full.settled);
  CHECK(full.max_speed_mps < 0.005);
  CHECK(world.ObjectPose(0).translation().z() == Approx(0.025).margin(0.002));
}

TEST_CASE("Light objects released over the bin stay in it", "[sim][world]") {
  // The bench's lightest objects (50 g) released at the TCP drop height over each of the bin's drop
  // points hit its floor at about 3 m/s. Nearly upright cylinders land on their rim: with a thin
  // floor slab MuJoCo's MPR collision pushed a quarter of them through the floor (they then rolled
  // away across the room). Every drop must come to rest in the bin.
  const WorldSpec w = DefaultWorldSpec();
  int dropped = 0, kept = 0;
  for (int k = 0; k < 4; ++k) {
    for (int yaw = 0; yaw < 3; ++yaw) {
      for (int tilt = 0; tilt < 4; ++tilt) {
        Scene one = EmptyScene();
        SceneObject o;
        o.id = ObjectId(0);
        const bool box = tilt == 3;
        o.shape = box ? ShapeType::kBox : ShapeType::kCylinder;
        o.radius_m = 0.021 + 0.0005 * yaw;
        o.height_m = 0.044 + 0.002 * k;
        o.size_m = Eigen::Vector3d(0.043, 0.059, 0.071);
        o.mass_kg = 0.05;
        o.friction = 0.5 + 0.15 * yaw;
        const Eigen::Vector2d xy = w.bin.center_m + w.bin.DropOffset(k);
        // Released 7 mm below the TCP (the object's centre under the fingertip plane), a few
        // millimetres apart so that the impact falls at different points of a time step.
        o.position_m = Eigen::Vector3d(xy.x(), xy.y(), w.bin.drop_height_m - 0.007 - 0.0015 * tilt);
        o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.1 * yaw + 0.4 * k, Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(box ? 0.3 : 0.01 + 0.025 * tilt, Eigen::Vector3d::UnitX()));
        one.objects.push_back(o);
        SimWorld world(one);
        world.Step(750);  // 1.5 s; the fall takes 0.32 s
        const Eigen::Vector3d p = world.ObjectPose(0).translation();
        INFO("drop point " << k << ", yaw " << yaw << ", tilt " << tilt << (box ? " (box)" : " (cylinder)")
                           << ": ended at " << p.transpose());
        CHECK(world.status() == SimStatus::kOk);
        CHECK(w.bin.Contains(p));
        ++dropped;
        kept += w.bin.Contains(p) && p.z() > w.bin.floor_z_m - 0.005;
      }
    }
  }
  CHECK(kept == dropped);
}
