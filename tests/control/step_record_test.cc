// The decision's part of a step record (control/step_record.h), on a hand-made symbolic state.

#include <catch2/catch.hpp>

#include <cmath>

#include "control/step_record.h"

using namespace declutter;
using namespace declutter::control;

namespace {

planning::SymbolicObject MakeObject(int id, bool graspable, const std::string& reason) {
  planning::SymbolicObject o;
  o.id = ObjectId(id);
  o.name = planning::ObjectName(o.id);
  o.geometry.id = o.id;
  o.geometry.grasp.graspable = graspable;
  o.geometry.grasp.reason = reason;
  return o;
}

// o0 too wide and under o1; o1 blocks o0's first push and was dropped by backtracking.
planning::SymbolicState TwoObjects() {
  planning::SymbolicState state;
  state.objects = {MakeObject(0, false, "closing extent 0.120 m > 0.080 m"), MakeObject(1, true, "top grasp")};
  state.facts = {{{"block_dir", {"o1", "o0", "dir1"}}, "sweep hits o1"},
                 {{"block_grasp", {"o0", "o0"}}, "not graspable"},
                 {{"on", {"o1", "o0"}}, "o1 rests on o0's top"}};
  return state;
}

}  // namespace

TEST_CASE("step record: a fact's text is its PDDL atom", "[control][step_record]") {
  CHECK(FactText({{"block_dir", {"o1", "o0", "dir1"}}, ""}) == "(block_dir o1 o0 dir1)");
  CHECK(FactText({{"clear", {}}, ""}) == "(clear)");
  const nlohmann::json facts = FactsJson(TwoObjects());
  REQUIRE(facts.size() == 3);
  CHECK(facts[2]["fact"] == "(on o1 o0)");
  CHECK(facts[2]["reason"] == "o1 rests on o0's top");
}

TEST_CASE("step record: no-plan reasons name what blocks each object and what was dropped", "[control][step_record]") {
  planning::BacktrackingResult plan;
  plan.dropped_objects = {"o1"};
  const nlohmann::json reasons = NoPlanReasons(TwoObjects(), plan);
  REQUIRE(reasons.size() == 2);
  const nlohmann::json& o0 = reasons[0];
  CHECK(o0["object"] == "o0");
  CHECK(o0["grasp"] == "not graspable: closing extent 0.120 m > 0.080 m");
  CHECK_FALSE(o0.contains("unreachable"));
  // The object's own block_grasp is its grasp reason, not a blocker.
  CHECK(o0["blocked_by"] == nlohmann::json({"(block_dir o1 o0 dir1)", "(on o1 o0)"}));
  const nlohmann::json& o1 = reasons[1];
  CHECK(o1["object"] == "o1");
  CHECK(o1["unreachable"] == "every action infeasible");
  CHECK_FALSE(o1.contains("grasp"));
  CHECK_FALSE(o1.contains("blocked_by"));
}

TEST_CASE("step record: an object's geometry gives its grasp position and closing yaw in B", "[control][step_record]") {
  planning::SymbolicState state = TwoObjects();
  auto& g = state.objects[1].geometry;
  g.frame.extents_m = Eigen::Vector2d(0.06, 0.04);
  g.frame.top_height_m = 0.1;
  g.grasp.X_BG = Eigen::Translation3d(0.5, -0.1, 0.08) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  g.push[2].length_m = 0.07;
  g.push[2].cost = 3;
  g.push[2].off_table = true;
  const nlohmann::json geometry = GeometryJson(state);
  REQUIRE(geometry.size() == 2);
  const nlohmann::json& o1 = geometry[1];
  CHECK(o1["object"] == "o1");
  CHECK(o1["graspable"] == true);
  CHECK(o1["extents_m"] == nlohmann::json({0.06, 0.04}));
  CHECK(o1["top_m"] == 0.1);
  CHECK(o1["grasp_position_m"] == nlohmann::json({0.5, -0.1, 0.08}));
  CHECK(o1["grasp_closing_yaw_rad"].get<double>() == Approx(0.3));
  REQUIRE(o1["pushes"].size() == 4);
  CHECK(o1["pushes"][2] == nlohmann::json({{"length_m", 0.07}, {"cost", 3}, {"off_table", true}}));
  CHECK(o1["pushes"][0]["off_table"] == false);
}
