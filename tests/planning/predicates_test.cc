// Predicates from ground truth: small sim::Scene values built in code, through
// sim::GroundTruthTabletopScene into the symbolic state.

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "common/gripper_dimensions.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"

using namespace declutter;
using namespace declutter::planning;

namespace {

sim::SceneObject Box(int id, double x, double y, Eigen::Vector3d size, double bottom_z = 0.0) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.shape = sim::ShapeType::kBox;
  o.size_m = size;
  o.position_m = Eigen::Vector3d(x, y, bottom_z + 0.5 * size.z());
  return o;
}

sim::Scene MakeScene(std::vector<sim::SceneObject> objects) {
  sim::Scene s;
  s.name = "test";
  s.objects = std::move(objects);
  s.world = WorldSpec();  // table centre (0.65, 0), 0.80 x 1.00 m, top at z = 0
  return s;
}

SymbolicState Compute(const sim::Scene& scene, const PredicateConfig& config = {}) {
  const GripperModel gripper(DefaultGripperDimensions());
  SymbolicState st = ComputeSymbolicState(sim::GroundTruthTabletopScene(scene), gripper, config);
  // Every fact carries the check that produced it.
  for (const auto& f : st.facts) CHECK_FALSE(f.reason.empty());
  return st;
}

// The direction name of object `o` closest to `v` (directions are chosen by PCA, so tests look them up).
std::string Dir(const SymbolicState& st, const std::string& o, const Eigen::Vector3d& v) {
  const SymbolicObject* obj = st.FindObject(o);
  REQUIRE(obj != nullptr);
  for (int k = 0; k < 4; ++k)
    if (obj->geometry.push[k].direction_B.dot(v.normalized()) > 0.99) return DirectionNames()[k];
  FAIL("no push direction of " << o << " along " << v.transpose());
  return "";
}

std::vector<Fact> FactsOf(const SymbolicState& st, const std::string& predicate) {
  std::vector<Fact> out;
  for (const auto& f : st.facts)
    if (f.atom.predicate == predicate) out.push_back(f);
  return out;
}

GroundAtom BlockDir(const std::string& blocker, const std::string& pushed, const std::string& dir) {
  return {"block_dir", {blocker, pushed, dir}};
}

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY();
// 4 cm along x (the closing axis), 6 cm along y, 5 cm high: graspable, fingers close along x.
const Eigen::Vector3d kSize(0.04, 0.06, 0.05);

// Predicates whose grasps close across kSize's 4 cm side only: a 6 cm side fits the 7 cm opening
// (grasp_width_margin_m 0 since issue 15), so the tests about one closing direction keep the 6 cm
// side out with a 1.5 cm margin.
PredicateConfig OneClosingDirection(PredicateConfig c = {}) {
  c.geometry.grasp_width_margin_m = 0.015;
  return c;
}

PredicateConfig FixedPushes(double multiple) {
  PredicateConfig c;
  c.geometry.push_length_rule = PushLengthRule::kFixedMultiple;
  c.geometry.push_fixed_multiple = multiple;
  return c;
}

}  // namespace

TEST_CASE("Two boxes with room for the pusher: each blocks only the other's push towards it", "[planning][predicates]") {
  // 16 cm between the faces: more than the 14 cm the pusher needs behind an object (3 cm gap + the
  // closed fingers' 9 cm + the palm's overhang of 2 cm), and pushes of 5 x 4 cm = 20 cm reach the
  // other box.
  const double gap = 0.16;
  const auto st = Compute(MakeScene({Box(0, 0.50, 0.0, kSize), Box(1, 0.50 + 0.04 + gap, 0.0, kSize)}), FixedPushes(5.0));
  std::cout << FormatState(st);
  const auto blocks = FactsOf(st, "block_dir");
  REQUIRE(blocks.size() == 2);
  CHECK(st.Holds(BlockDir("o1", "o0", Dir(st, "o0", kX))));
  CHECK(st.Holds(BlockDir("o0", "o1", Dir(st, "o1", -kX))));
  for (const auto& f : blocks) CHECK(f.reason.find("swept hull") != std::string::npos);
  CHECK(FactsOf(st, "block_grasp").empty());
  CHECK(FactsOf(st, "on").empty());
}

TEST_CASE("Two boxes 10 cm apart: pushes towards each other blocked by the sweep, away by the pusher", "[planning][predicates]") {
  // The 10 cm gap is narrower than the 14 cm the thesis' pusher (fingers along the push)
  // needs behind an object, so the push away from the other box is blocked too, by the pusher at its
  // start pose (B3/B4).
  PredicateConfig thesis_pusher = FixedPushes(3.0);
  thesis_pusher.geometry.push_across = false;
  const auto scene = MakeScene({Box(0, 0.50, 0.0, kSize), Box(1, 0.64, 0.0, kSize)});
  const auto st = Compute(scene, thesis_pusher);
  std::cout << FormatState(st);
  const Fact* towards = st.Find(BlockDir("o1", "o0", Dir(st, "o0", kX)));
  REQUIRE(towards != nullptr);
  CHECK(towards->reason.find("swept hull") != std::string::npos);
  const Fact* away = st.Find(BlockDir("o1", "o0", Dir(st, "o0", -kX)));
  REQUIRE(away != nullptr);
  CHECK(away->reason.find("at the push start") != std::string::npos);
  CHECK(away->reason.find("swept hull") == std::string::npos);
  CHECK_FALSE(st.Holds(BlockDir("o1", "o0", Dir(st, "o0", kY))));
  CHECK_FALSE(st.Holds(BlockDir("o1", "o0", Dir(st, "o0", -kY))));
  CHECK(FactsOf(st, "block_dir").size() == 4);
  // With its fingers across the push, the pusher needs 3 + 6 cm behind the object: the push away
  // is free (the pushes towards each other stay blocked by the sweep).
  const auto turned = Compute(scene, FixedPushes(3.0));
  CHECK_FALSE(turned.Holds(BlockDir("o1", "o0", Dir(turned, "o0", -kX))));
  CHECK(turned.Holds(BlockDir("o1", "o0", Dir(turned, "o0", kX))));
  CHECK(FactsOf(turned, "block_dir").size() == 2);
  for (const auto& p : turned.FindObject("o0")->geometry.push) {
    if (p.direction_B.dot(-kX) < 0.99) continue;
    CHECK(p.across);
    CHECK(p.length_reason.find("fingers across the push") != std::string::npos);
    // x_G across the push, y_G along it, still pointing down; the fingers' leading face 1 cm
    // (push_min_gap_m: 2 cm clearer of o1 than the 3 cm gap) behind o0's: the TCP half the finger
    // depth further back.
    const Eigen::Matrix3d R = p.X_BG_start.linear();
    CHECK(std::abs(R.col(0).dot(kX)) < 1e-9);
    CHECK(R.col(1).dot(-kX) == Approx(1.0));
    CHECK(R.col(2).z() == Approx(-1.0));
    CHECK(p.gap_m == Approx(0.01));
    const GripperDimensions g = DefaultGripperDimensions();
    CHECK(p.X_BG_start.translation().x() == Approx(0.50 + 0.5 * kSize.x() + 0.01 + 0.5 * g.finger_depth_m));
  }
}

TEST_CASE("Grasps block each other exactly when the open fingers come within the clearance", "[planning][predicates]") {
  const GripperDimensions g = DefaultGripperDimensions();
  const PredicateConfig config = OneClosingDirection();
  // Fingers close along x; the outer finger face is opening/2 + thickness from the TCP, the other
  // box's face half its width + gap: the finger is within the clearance iff gap < threshold.
  const double threshold = 0.5 * g.opening_width_m + g.finger_thickness_m - 0.5 * kSize.x() + config.grasp_clearance_m;
  for (const double delta : {-0.002, 0.002}) {
    const double gap = threshold + delta;
    const auto st = Compute(MakeScene({Box(0, 0.50, 0.0, kSize), Box(1, 0.50 + kSize.x() + gap, 0.0, kSize)}), config);
    INFO("gap " << gap << " threshold " << threshold);
    std::cout << FormatState(st);
    const bool expect = delta < 0;
    CHECK(st.Holds({"block_grasp", {"o0", "o1"}}) == expect);
    CHECK(st.Holds({"block_grasp", {"o1", "o0"}}) == expect);
    if (expect) {
      const Fact* f = st.Find({"block_grasp", {"o0", "o1"}});
      CHECK(f->reason.find("finger") != std::string::npos);
      CHECK(f->reason.find("within") != std::string::npos);
    }
    // Push until graspable: a push apart makes the grasp clear within a few steps.
    if (expect) {
      const auto& push = st.FindObject("o1")->geometry.push;
      for (const auto& p : push)
        if (p.direction_B.dot(kX) > 0.99) {
          CHECK(p.length_m > 0);
          CHECK(p.length_m <= 0.03 + 1e-9);
        }
    }
  }
}

TEST_CASE("A box on a box: on, no push, the bottom one cannot be grasped", "[planning][predicates]") {
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.06, 0.06, 0.05}), Box(1, 0.60, 0.0, {0.04, 0.04, 0.04}, 0.05)}));
  std::cout << FormatState(st);
  REQUIRE(st.Holds({"on", {"o1", "o0"}}));
  CHECK_FALSE(st.Holds({"on", {"o0", "o1"}}));
  CHECK(st.Find({"on", {"o1", "o0"}})->reason.find("overlap") != std::string::npos);
  // The domain's push precondition forbids pushing either object of an on fact; the grasp of the
  // bottom one is blocked by the top one (and by the on fact).
  CHECK(st.Holds({"block_grasp", {"o1", "o0"}}));
  CHECK_FALSE(st.Holds({"block_grasp", {"o0", "o1"}}));
  const auto problem = ToProblem(st);
  const std::string pddl = WriteProblemPddl(problem);
  CHECK(pddl.find("(on o1 o0)") != std::string::npos);
  CHECK(pddl.find("(block_grasp o1 o0)") != std::string::npos);
}

TEST_CASE("Side by side is not on, whatever the heights", "[planning][predicates]") {
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.06, 0.06, 0.03}), Box(1, 0.70, 0.0, {0.04, 0.04, 0.12})}));
  CHECK(FactsOf(st, "on").empty());
}

TEST_CASE("An object at the table edge: the push off the table is blocked", "[planning][predicates]") {
  const double edge_x = WorldSpec().table.center_m.x() + 0.5 * WorldSpec().table.size_m.x();
  SECTION("fixed-length pushes") {
    const auto st = Compute(MakeScene({Box(0, edge_x - 0.04, 0.0, kSize)}), FixedPushes(1.0));
    std::cout << FormatState(st);
    const Fact* off = st.Find(BlockDir("o0", "o0", Dir(st, "o0", kX)));
    REQUIRE(off != nullptr);
    CHECK(off->reason.find("off the table") != std::string::npos);
    CHECK(FactsOf(st, "block_dir").size() == 1);
  }
  SECTION("push until graspable, away from a neighbour that blocks the grasp") {
    const auto st = Compute(MakeScene({Box(0, edge_x - 0.03, 0.0, kSize), Box(1, edge_x - 0.03 - 0.08, 0.0, kSize)}),
                            OneClosingDirection());
    std::cout << FormatState(st);
    REQUIRE(st.Holds({"block_grasp", {"o1", "o0"}}));
    const Fact* off = st.Find(BlockDir("o0", "o0", Dir(st, "o0", kX)));
    REQUIRE(off != nullptr);
    CHECK(off->reason.find("leaves the table") != std::string::npos);
  }
}

TEST_CASE("Two touching boxes: a push that moves them apart or along the contact is not blocked by the other's hull",
          "[planning][predicates]") {
  // 7 cm deep along x, so that the pusher (6 cm deep) stays within the box's width when pushing
  // sideways. Touching, and (as perception noise would make them) 2 mm interpenetrating.
  const Eigen::Vector3d size(0.07, 0.05, 0.05);
  for (const double overlap : {0.0, 0.002}) {
    INFO("overlap " << overlap);
    const auto st = Compute(MakeScene({Box(0, 0.55, 0.0, size), Box(1, 0.55 + 0.07 - overlap, 0.0, size)}), FixedPushes(2.0));
    std::cout << FormatState(st);
    for (const auto& [blocker, pushed, dir] : {std::tuple{"o0", "o1", Eigen::Vector3d(kX)}, std::tuple{"o1", "o0", Eigen::Vector3d(-kX)}}) {
      // Away: the hulls do not block (B1); only the pusher, which would have to stand in the other box.
      const Fact* away = st.Find(BlockDir(blocker, pushed, Dir(st, pushed, dir)));
      REQUIRE(away != nullptr);
      CHECK(away->reason.find("swept hull") == std::string::npos);
      CHECK(away->reason.find("at the push start") != std::string::npos);
      // Along the contact: free.
      CHECK_FALSE(st.Holds(BlockDir(blocker, pushed, Dir(st, pushed, kY))));
      CHECK_FALSE(st.Holds(BlockDir(blocker, pushed, Dir(st, pushed, -kY))));
      // Towards: the sweep drives into the other box.
      const Fact* towards = st.Find(BlockDir(blocker, pushed, Dir(st, pushed, -dir)));
      REQUIRE(towards != nullptr);
      CHECK(towards->reason.find("swept hull") != std::string::npos);
    }
  }
}

TEST_CASE("A box wider than the opening is not graspable, with the reason", "[planning][predicates]") {
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.08, 0.08, 0.05}), Box(1, 0.60, 0.25, {0.03, 0.03, 0.01})}));
  std::cout << FormatState(st);
  const Fact* wide = st.Find({"block_grasp", {"o0", "o0"}});
  REQUIRE(wide != nullptr);
  CHECK(wide->reason.find("too wide") != std::string::npos);
  CHECK_FALSE(st.FindObject("o0")->geometry.grasp.graspable);
  // 1 cm high: the fingers (TCP at least 1 cm above the table) cannot pinch it.
  const Fact* low = st.Find({"block_grasp", {"o1", "o1"}});
  REQUIRE(low != nullptr);
  CHECK(low->reason.find("too low") != std::string::npos);
  // Ungraspable objects are left out of the goal.
  CHECK(ToProblem(st).goal_removed.empty());
}

TEST_CASE("Push costs follow the clearance of the pusher at its start pose", "[planning][predicates]") {
  const PredicateConfig c;
  const std::vector<std::pair<double, int>> table = {{0.05, 1},  {0.045, 2}, {0.04, 3},  {0.035, 5}, {0.03, 8}, {0.025, 13},
                                                     {0.02, 21}, {0.015, 34}, {0.01, 55}, {0.005, 91}, {0.0, 149}, {-0.01, 149}};
  for (const auto& [d, cost] : table) CHECK(PushCost(d, c) == cost);
  CHECK(PushCost(1.0, c) == 1);
  // In a scene: o1's pusher for the push away from o0 (+x): its palm, 13 cm long along the push,
  // reaches 14 cm behind o1's face at the 3 cm gap, 1 cm short of o0 (15 cm gap); the fingertips
  // are at the lowest push height (1.5 cm), so the palm's lower edge is 1 cm above o0's top:
  // clearance hypot(1, 1) cm, cost ceil(exp(100 (0.05 - 0.0141))) = 37.
  const auto scene = MakeScene({Box(0, 0.50, 0.0, kSize), Box(1, 0.50 + 0.04 + 0.15, 0.0, kSize)});
  PredicateConfig fixed_gap;
  fixed_gap.geometry.push_min_gap_m = fixed_gap.geometry.push_gap_m;
  fixed_gap.geometry.push_across = false;
  const auto st = Compute(scene, fixed_gap);
  for (const auto& p : st.FindObject("o1")->geometry.push)
    if (p.direction_B.dot(kX) > 0.99) {
      CHECK(p.gap_m == fixed_gap.geometry.push_gap_m);
      CHECK(p.clearance_m == Approx(std::hypot(0.01, 0.01)).margin(1e-4));
      CHECK(p.cost == 37);
    }
  const auto problem = ToProblem(st);
  CHECK(problem.push_cost.at({"o1", Dir(st, "o1", kX)}) == 37);
  // By default the pusher may start 1 cm from o1 where that keeps it clearer of o0: 2 cm more
  // clearance along the push, hypot(3, 1) cm, cost ceil(exp(100 (0.05 - 0.0316))) = 7. The path
  // starts 2 cm later and is 2 cm shorter: it ends where it did.
  PredicateConfig along = c;
  along.geometry.push_across = false;
  const auto closer = Compute(scene, along);
  for (int k = 0; k < 4; ++k) {
    const auto& p = closer.FindObject("o1")->geometry.push[k];
    if (p.direction_B.dot(kX) < 0.99) continue;
    const auto& q = st.FindObject("o1")->geometry.push[k];
    CHECK(p.gap_m == Approx(c.geometry.push_min_gap_m));
    CHECK(p.clearance_m == Approx(std::hypot(0.03, 0.01)).margin(1e-4));
    CHECK(p.cost == 7);
    CHECK((p.X_BG_start.translation() - q.X_BG_start.translation() - 0.02 * kX).norm() < 1e-9);
    CHECK((p.X_BG_end.translation() - q.X_BG_end.translation()).norm() < 1e-9);
    CHECK(p.length_reason.find("starts 0.010 m from the object") != std::string::npos);
  }
  // With the fingers across the push (the default may turn them), the pusher's footprint behind o1
  // is 6 cm instead of 13: o0 is 6 cm clear of it at the 3 cm gap, cost 1.
  const auto turned = Compute(scene);
  for (const auto& p : turned.FindObject("o1")->geometry.push) {
    if (p.direction_B.dot(kX) < 0.99) continue;
    CHECK(p.across);
    CHECK(p.gap_m == Approx(c.geometry.push_gap_m));
    CHECK(p.clearance_m == Approx(0.06).margin(1e-4));
    CHECK(p.cost == 1);
  }
}

TEST_CASE("Push directions: orthonormal, deterministic for square and round tops", "[planning][predicates]") {
  sim::SceneObject cyl;
  cyl.id = ObjectId(2);
  cyl.shape = sim::ShapeType::kCylinder;
  cyl.radius_m = 0.03;
  cyl.height_m = 0.08;
  cyl.position_m = {0.65, -0.2, 0.04};
  sim::SceneObject rotated = Box(3, 0.8, 0.2, {0.10, 0.04, 0.05});
  rotated.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const auto scene = MakeScene({Box(1, 0.5, 0.2, {0.05, 0.05, 0.05}), cyl, rotated});
  const auto a = Compute(scene);
  const auto b = Compute(scene);
  for (const auto& o : a.objects) {
    const auto& d = o.geometry.frame.directions_B;
    CHECK(d[0].dot(d[2]) == Approx(0.0).margin(1e-12));
    CHECK(d[0].norm() == Approx(1.0));
    CHECK((d[0] + d[1]).norm() == Approx(0.0).margin(1e-12));
    CHECK((d[2] + d[3]).norm() == Approx(0.0).margin(1e-12));
    CHECK(std::abs(d[0].z()) < 1e-12);
    const auto* ob = b.FindObject(o.name);
    CHECK((ob->geometry.frame.directions_B[0] - d[0]).norm() == 0.0);
  }
  // The long box's dir1 is its long axis.
  const auto& d1 = a.FindObject("o3")->geometry.frame.directions_B[0];
  CHECK(std::abs(d1.dot(Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0))) == Approx(1.0).margin(1e-3));
  CHECK(a.FindObject("o2")->geometry.frame.direction_rule != "");
  CHECK(WriteProblemPddl(ToProblem(a)) == WriteProblemPddl(ToProblem(b)));
}

TEST_CASE("A blocker too wide to be grasped is pushed until its neighbour's grasp is clear", "[planning][predicates]") {
  // o0: 10 x 10 cm, wider than the opening both ways. o1: a 4 x 9 cm box whose only grasp closes
  // across its 4 cm side, towards o0, 2 cm away.
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.10, 0.10, 0.06}), Box(1, 0.60, 0.07, {0.09, 0.04, 0.06})}));
  std::cout << FormatState(st);
  REQUIRE(st.Holds({"block_grasp", {"o0", "o0"}}));
  REQUIRE(st.Holds({"block_grasp", {"o0", "o1"}}));
  // Pushed away from o1 (-y), o0 must travel until its hull clears o1's open fingers and their
  // 2 cm clearance: never a zero-length push.
  const auto& push = st.FindObject("o0")->geometry.push;
  for (const auto& p : push) CHECK(p.length_m > 0);
  const PushGeometry* away = nullptr;
  for (const auto& p : push)
    if (p.direction_B.dot(-kY) > 0.99) away = &p;
  REQUIRE(away != nullptr);
  // The fingers reach 3.5 + 3 cm from o1's centre line (y = 0.07) towards o0 and ask 2 cm more:
  // o0's face (y = 0.05) has to move to y <= 0.07 - 0.085 = -0.015, that is by 6.5 cm or more.
  CHECK(away->length_m >= 0.065 - 1e-9);
  CHECK(away->length_m <= 0.065 + 0.03 + 1e-9);
  CHECK(away->length_reason.find("until clear") != std::string::npos);
}

TEST_CASE("A neighbour that blocks the first grasp turns it: a small box is grasped across its other side", "[planning][predicates]") {
  // o0: 4.0 x 4.5 cm, first choice closing across its 4 cm side (along y); o1 2 cm away along y
  // blocks that; closing across the 4.5 cm side (along x) fits the opening and is clear.
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.045, 0.04, 0.06}), Box(1, 0.60, 0.06, {0.045, 0.04, 0.06})}));
  std::cout << FormatState(st);
  for (const char* o : {"o0", "o1"}) {
    INFO(o);
    const GraspGeometry& g = st.FindObject(o)->geometry.grasp;
    REQUIRE(g.graspable);
    CHECK(std::abs(g.X_BG.linear().col(0).dot(kX)) > 0.99);  // closing along x now
    CHECK(g.reason.find("blocked the first choice") != std::string::npos);
  }
  CHECK_FALSE(st.Holds({"block_grasp", {"o0", "o1"}}));
  CHECK_FALSE(st.Holds({"block_grasp", {"o1", "o0"}}));
}

TEST_CASE("Only boxes the gripper fits both ways get the turned grasp", "[planning][predicates]") {
  // The same pair with 9 cm long sides: no other grasp fits, the block stays.
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.09, 0.04, 0.06}), Box(1, 0.60, 0.06, {0.09, 0.04, 0.06})}));
  CHECK(st.Holds({"block_grasp", {"o0", "o1"}}));
  CHECK(st.Holds({"block_grasp", {"o1", "o0"}}));
  CHECK(std::abs(st.FindObject("o0")->geometry.grasp.X_BG.linear().col(0).dot(kY)) > 0.99);
}

TEST_CASE("A pusher wider than a narrow box stands off the push line to pass a neighbour at its side", "[planning][predicates]") {
  // o0: 4 cm wide (y), pushed along -x; o1 0.5 cm beside its +x end (y), where the pusher starts
  // and passes. Centred, the pusher's 6 cm contact face overhangs o0 by 1 cm on o1's side.
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.09, 0.04, 0.06}), Box(1, 0.66, 0.045, {0.04, 0.04, 0.06})}));
  std::cout << FormatState(st);
  const std::string back = Dir(st, "o0", -kX);
  int k = 0;
  while (DirectionNames()[k] != back) ++k;
  const PushGeometry& p = st.FindObject("o0")->geometry.push[k];
  INFO("push " << back << ": " << p.length_reason);
  // Away from o1 (which is at +y), by at most half the 2 cm overhang.
  CHECK(p.X_BG_start.translation().y() < -0.002);
  CHECK(p.X_BG_start.translation().y() >= -0.01 - 1e-9);
  CHECK(std::abs(p.lateral_offset_m) == Approx(std::abs(p.X_BG_start.translation().y())));
  CHECK_FALSE(st.Holds(BlockDir("o1", "o0", back)));
}

TEST_CASE("Pushes of tall objects: fingertips low, across the push, so the object slides instead of tipping over",
          "[planning][predicates]") {
  const GripperDimensions g = DefaultGripperDimensions();
  const PredicateConfig c;
  // A 6 x 3 x 11 cm box standing alone. Pushed along its 6 cm side by the thesis' pusher, the
  // fingertips would be 11 - 4.5 = 6.5 cm up, above 6 / 2 = 3 cm: it would tip over. With the
  // fingers across the push they go down to 11 - 10 + 1 = 2 cm (the tool plate 1 cm above the top).
  const auto st = Compute(MakeScene({Box(0, 0.60, 0.0, {0.06, 0.03, 0.11})}));
  const auto& o = st.FindObject("o0")->geometry;
  for (const auto& p : o.push) {
    const bool along_x = std::abs(p.direction_B.dot(kX)) > 0.99;
    INFO(p.length_reason);
    const double tcp_h = p.X_BG_start.translation().z();
    CHECK(p.across);
    CHECK(tcp_h == Approx(0.11 - g.tcp_from_mount_m + c.geometry.push_wrist_clearance_m));
    // Along x (6 cm deep) it slides; along y (3 cm deep: fingertips above 1.5 cm) it still tips, and
    // costs tip_over_cost more.
    CHECK(p.tips_over == !along_x);
    CHECK(p.cost == 1 + (along_x ? 0 : c.tip_over_cost));
    CHECK((p.length_reason.find("may tip the object over") != std::string::npos) == !along_x);
  }
  // A box lower than its depth keeps the thesis' pusher.
  const auto low = Compute(MakeScene({Box(0, 0.60, 0.0, {0.06, 0.04, 0.05})}));
  for (const auto& p : low.FindObject("o0")->geometry.push) {
    CHECK_FALSE(p.across);
    CHECK_FALSE(p.tips_over);
    CHECK(p.X_BG_start.translation().z() == Approx(c.geometry.push_min_tcp_height_m));
  }
  // Without the turned pusher, the thesis' one tips the tall box over both ways.
  PredicateConfig thesis;
  thesis.geometry.push_across = false;
  // (The state is kept: a range-for over a member reached through the temporary's FindObject() would
  // read it after its destruction; found by AddressSanitizer.)
  const SymbolicState thesis_state = Compute(MakeScene({Box(0, 0.60, 0.0, {0.06, 0.03, 0.11})}), thesis);
  for (const auto& p : thesis_state.FindObject("o0")->geometry.push) {
    CHECK_FALSE(p.across);
    CHECK(p.tips_over);
    CHECK(p.X_BG_start.translation().z() == Approx(0.11 - c.geometry.push_cover_depth_m));
  }
}

TEST_CASE("A blocker too wide to be grasped is pushed until the push it blocks is free", "[planning][predicates]") {
  // o1: a graspable 4 x 6 cm box. o0: 10 x 10 cm, too wide, 3 cm beyond o1's +y face, where the
  // pusher must stand to push o1 along -y. o0 blocks no grasp, so freeing grasps alone would send
  // it off by one 3 cm step, after which the push of o1 would still be blocked.
  const double y0 = 0.03 + 0.03 + 0.05;
  const auto scene = MakeScene({Box(0, 0.50, y0, {0.10, 0.10, 0.06}), Box(1, 0.50, 0.0, kSize)});
  const auto st = Compute(scene);
  std::cout << FormatState(st);
  REQUIRE(st.Holds({"block_grasp", {"o0", "o0"}}));
  REQUIRE_FALSE(st.Holds({"block_grasp", {"o0", "o1"}}));
  const std::string blocked_dir = Dir(st, "o1", -kY);
  REQUIRE(st.Holds(BlockDir("o0", "o1", blocked_dir)));
  // o0's pushes away from o1 (+y) and along its side (+-x) go on until that push is free: moved by
  // its push, o0 no longer blocks it (the blocked push judged again against the moved scene).
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(kY), Eigen::Vector3d(kX), Eigen::Vector3d(-kX)}) {
    const std::string d = Dir(st, "o0", v);
    const PushGeometry* push = nullptr;
    for (int k = 0; k < 4; ++k)
      if (DirectionNames()[k] == d) push = &st.FindObject("o0")->geometry.push[k];
    REQUIRE(push != nullptr);
    INFO("o0 pushed along " << v.transpose() << ": " << push->length_reason);
    CHECK(push->length_m > 0.03 + 1e-9);
    CHECK(push->length_reason.find("until clear") != std::string::npos);
    sim::Scene moved = scene;
    moved.objects[0].position_m += push->length_m * push->direction_B;
    const auto after = Compute(moved);
    CHECK_FALSE(after.Holds(BlockDir("o0", "o1", Dir(after, "o1", -kY))));
    CHECK(push->length_reason.find("and the pushes it blocked") != std::string::npos);
    // The one 3 cm step that frees the grasps would not have done.
    sim::Scene one_step = scene;
    one_step.objects[0].position_m += 0.03 * push->direction_B;
    const auto stepped = Compute(one_step);
    CHECK(stepped.Holds(BlockDir("o0", "o1", Dir(stepped, "o1", -kY))));
  }
}
