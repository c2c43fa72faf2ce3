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
  const ExecutorConfig a = ExecutorConfig::FromJson(nlohmann::json::parse(R"({"predicates": {"cost_gain_per_m": 50}})"), "a.json");
  CHECK(a.predicates.grasp_clearance_m == Approx(0.01));
  CHECK(a.predicates.cost_gain_per_m == Approx(50));
  // ... and one that sets it wins.
  const ExecutorConfig b = ExecutorConfig::FromJson(nlohmann::json::parse(R"({"predicates": {"grasp_clearance_m": 0.02}})"), "b.json");
  CHECK(b.predicates.grasp_clearance_m == Approx(0.02));
  try {
    ExecutorConfig::FromJson(nlohmann::json::parse(R"({"predicates": {"grasp_clearance_m": -1}})"), "c.json");
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("grasp_clearance_m") != std::string::npos);
    CHECK(std::string(e.what()).find("c.json") != std::string::npos);
  }
}
