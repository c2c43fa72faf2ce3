// `declutter config`: the field tables, the defaults as JSON (which `run --config` accepts back),
// and a file check that names the bad field.

#include <catch2/catch.hpp>

#include "common/config_fields.h"
#include "common/json_reader.h"
#include "control/executor.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using declutter::testing::Declutter;
using declutter::testing::Tmp;

TEST_CASE("declutter config lists the configs and prints each one's fields", "[tools]") {
  auto r = Declutter("config");
  CHECK(r.exit_code == 0);
  for (const char* name : {"executor", "segmentation", "predicates", "geometry", "motion", "ik", "kinect"})
    CHECK(r.output.find(std::string("  ") + name + " ") != std::string::npos);
  r = Declutter("config executor");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("segmentation.voxel_resolution_m") != std::string::npos);
  CHECK(r.output.find("predicates.grasp_clearance_m") != std::string::npos);
  CHECK(r.output.find("motion.ik.max_attempts") != std::string::npos);
  CHECK(r.output.find("relaxations[].contact_tolerance_m") != std::string::npos);
  CHECK(r.output.find("one of \"until-graspable\", \"fixed\", \"off\"") != std::string::npos);
  r = Declutter("config sensor");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("unknown config 'sensor'") != std::string::npos);
}

TEST_CASE("declutter config NAME --defaults writes a file that reads back; --check names the bad field", "[tools]") {
  auto r = Declutter("config executor --defaults");
  REQUIRE(r.exit_code == 0);
  const nlohmann::json defaults = ParseJson(r.output, "config executor --defaults");
  CHECK(defaults == ConfigToJson(control::ExecutorConfig{}));
  const std::string good = Tmp("config_defaults.json");
  WriteTextFile(good, r.output);
  r = Declutter("config executor --check " + good);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("ok") != std::string::npos);
  const std::string bad = Tmp("config_bad.json");
  WriteTextFile(bad, R"({"motion": {"ik": {"max_attempts": "many"}}})");
  r = Declutter("config executor --check " + bad);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find(bad + ": $.motion.ik.max_attempts: expected an integer") != std::string::npos);
}
