// The executor's configuration: defaults, JSON reading on top of them, errors naming the field.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "control/executor.h"

using namespace declutter;
using namespace declutter::control;

TEST_CASE("The executor keeps its own grasp clearance unless the JSON sets one", "[control][config]") {
  CHECK(ExecutorConfig().predicates.grasp_clearance_m == Approx(0.01));
  CHECK(planning::PredicateConfig().grasp_clearance_m == Approx(0.02));  // the thesis' value stays the library's
  // A "predicates" object that sets something else keeps the executor's clearance ...
  const ExecutorConfig a = ConfigFromJson<ExecutorConfig>(nlohmann::json::parse(R"({"predicates": {"cost_gain_per_m": 50}})"), "a.json");
  CHECK(a.predicates.grasp_clearance_m == Approx(0.01));
  CHECK(a.predicates.cost_gain_per_m == Approx(50));
  // ... and one that sets it wins.
  const ExecutorConfig b = ConfigFromJson<ExecutorConfig>(nlohmann::json::parse(R"({"predicates": {"grasp_clearance_m": 0.02}})"), "b.json");
  CHECK(b.predicates.grasp_clearance_m == Approx(0.02));
  try {
    ConfigFromJson<ExecutorConfig>(nlohmann::json::parse(R"({"predicates": {"grasp_clearance_m": -1}})"), "c.json");
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("grasp_clearance_m") != std::string::npos);
    CHECK(std::string(e.what()).find("c.json") != std::string::npos);
  }
}

TEST_CASE("The fallback ladder reads, validates and round-trips", "[control][config]") {
  // Default: two rungs, each more permissive than the predicates as configured.
  const ExecutorConfig d;
  REQUIRE(d.relaxations.size() == 2);
  CHECK(d.relaxations[0].contact_tolerance_m > d.predicates.contact_tolerance_m);
  CHECK(d.relaxations[0].grasp_clearance_m < d.predicates.grasp_clearance_m);
  CHECK(d.relaxations[1].contact_tolerance_m > d.relaxations[0].contact_tolerance_m);
  // [] turns it off; a list replaces the default; ToJson writes what FromJson reads.
  CHECK(ConfigFromJson<ExecutorConfig>(nlohmann::json::parse(R"({"relaxations": []})"), "a.json").relaxations.empty());
  const ExecutorConfig one = ConfigFromJson<ExecutorConfig>(
      nlohmann::json::parse(R"({"relaxations": [{"contact_tolerance_m": 0.02, "grasp_clearance_m": 0.005}]})"), "b.json");
  REQUIRE(one.relaxations.size() == 1);
  CHECK(one.relaxations[0].contact_tolerance_m == Approx(0.02));
  CHECK(one.relaxations[0].grasp_clearance_m == Approx(0.005));
  const ExecutorConfig back = ConfigFromJson<ExecutorConfig>(ConfigToJson(one), "round trip");
  REQUIRE(back.relaxations.size() == 1);
  CHECK(back.relaxations[0].contact_tolerance_m == Approx(0.02));
  // A rung stricter than the one before, a missing field and an unknown one are named.
  auto error = [](const char* text) {
    try {
      ConfigFromJson<ExecutorConfig>(nlohmann::json::parse(text), "c.json");
    } catch (const BadInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(error(R"({"relaxations": [{"contact_tolerance_m": 0.001, "grasp_clearance_m": 0.0}]})").find("relaxations[0].contact_tolerance_m") !=
        std::string::npos);
  CHECK(error(R"({"relaxations": [{"contact_tolerance_m": 0.02, "grasp_clearance_m": 0.0},
                                  {"contact_tolerance_m": 0.03, "grasp_clearance_m": 0.005}]})")
            .find("relaxations[1].grasp_clearance_m") != std::string::npos);
  CHECK(error(R"({"relaxations": [{"contact_tolerance_m": 0.02}]})").find("grasp_clearance_m") != std::string::npos);
  CHECK(error(R"({"relaxations": [{"contact_tolerance_m": 0.02, "grasp_clearance_m": 0.0, "depth": 1}]})").find("depth") !=
        std::string::npos);
}
