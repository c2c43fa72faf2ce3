// The regression suite (issue 8): scenes/regression/*.expect.json name a scene and its expected
// outcome; each is run end to end with the built `declutter run` (synthetic Kinect with noise,
// perception, predicates, planner, IK, MuJoCo physics) and checked, and its executed action sequence
// is compared with the stored golden one (<name>.golden.json). To (re)write the goldens after an
// intended change: DECLUTTER_UPDATE_GOLDEN=1 ctest --test-dir build -L regression

#include <catch2/catch.hpp>

#include <dirent.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/json_reader.h"
#include "common/paths.h"

using namespace declutter;

namespace {

std::vector<std::string> ExpectationFiles(const std::string& folder) {
  std::vector<std::string> out;
  const std::string dir = DataPath(folder);
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      const std::string suffix = ".expect.json";
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        out.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Explain(const std::vector<std::string>& golden, const std::vector<std::string>& got) {
  std::ostringstream os;
  const std::size_t n = std::max(golden.size(), got.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string a = i < golden.size() ? golden[i] : "(none)";
    const std::string b = i < got.size() ? got[i] : "(none)";
    os << "  action " << i << ": golden " << a << ", now " << b << (a == b ? "" : "   <-- differs") << "\n";
  }
  return os.str();
}

// `declutter run` on `scene` with sensor-noise seed 0 and `options`, recorded in `out` (its output
// in out.log); returns the record.
nlohmann::json RunScene(const std::string& scene, const std::string& out, const std::string& options) {
  const std::string cmd = std::string(DECLUTTER_BINARY_DIR) + "/declutter run --scene '" + scene + "' --seed 0" + options +
                          " --out '" + out + "' > '" + out + ".log' 2>&1";
  std::system(("mkdir -p '" + out + "'").c_str());
  INFO(cmd);
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  return LoadJsonFile(out + "/episode.json");
}

void CheckScenario(const std::string& expect_path) {
  const nlohmann::json expect = LoadJsonFile(expect_path);
  const std::string base = expect_path.substr(0, expect_path.size() - std::string(".expect.json").size());
  const std::string name = base.substr(base.rfind('/') + 1);
  const std::string folder = base.substr(0, base.rfind('/'));
  const std::string scene = folder + "/" + expect.at("scene").get<std::string>();
  const std::string out = std::string(DECLUTTER_BINARY_DIR) + "/regression_episodes/" + name;
  INFO("scenario " << name);
  const nlohmann::json record = RunScene(scene, out, "");
  const nlohmann::json& m = record.at("metrics");
  std::vector<std::string> executed = record.at("executed");
  INFO("outcome " << record.at("outcome") << ", executed " << nlohmann::json(executed).dump() << ", metrics " << m.dump());

  CHECK(record.at("outcome") == expect.at("outcome"));
  if (expect.contains("max_actions")) CHECK(m.at("actions").get<int>() <= expect.at("max_actions").get<int>());
  if (expect.contains("max_pushes")) CHECK(m.at("pushes").get<int>() <= expect.at("max_pushes").get<int>());
  if (expect.contains("min_pushes")) CHECK(m.at("pushes").get<int>() >= expect.at("min_pushes").get<int>());
  if (expect.contains("min_removed")) CHECK(m.at("removed").get<int>() >= expect.at("min_removed").get<int>());
  if (expect.value("all_removable_removed", false)) CHECK(m.at("removed_removable") == m.at("removable_start"));
  if (expect.contains("min_relaxed_actions"))
    CHECK(m.at("relaxed_actions").get<int>() >= expect.at("min_relaxed_actions").get<int>());
  if (expect.contains("strict_outcome")) {
    // The same scene without the fallback ladder: what the predicates as configured allow.
    const std::string config = out + "_strict.json";
    WriteTextFile(config, R"({"relaxations": []})");
    INFO("without relaxations");
    CHECK(RunScene(scene, out + "_strict", " --config '" + config + "'").at("outcome") == expect.at("strict_outcome"));
  }
  if (expect.value("unreachable_reported", false)) {
    const nlohmann::json& last = record.at("steps").back();
    REQUIRE(last.contains("no_plan"));
    bool reported = false;
    for (const auto& o : last["no_plan"]["objects"]) reported |= o.contains("unreachable");
    CHECK(reported);
  }
  if (expect.contains("grasped_before")) {
    // Scene ids of the grasped objects, in order, from the ground truth recorded with each step.
    std::vector<int> grasped;
    for (const auto& s : record.at("steps"))
      if (s.contains("grasp_succeeded") && s["grasp_succeeded"].is_boolean() && s["grasp_succeeded"].get<bool>())
        grasped.push_back(s.at("true_target").get<int>());  // pushes record null
    for (const auto& pair : expect["grasped_before"]) {
      const auto first = std::find(grasped.begin(), grasped.end(), pair[0].get<int>());
      const auto second = std::find(grasped.begin(), grasped.end(), pair[1].get<int>());
      INFO("grasp order (scene ids): " << nlohmann::json(grasped).dump());
      CHECK(first != grasped.end());
      CHECK(first < second);
    }
  }

  const std::string golden_path = base + ".golden.json";
  const char* update = std::getenv("DECLUTTER_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    WriteTextFile(golden_path, nlohmann::json({{"executed", executed}, {"outcome", record.at("outcome")}}).dump(2) + "\n");
    WARN("wrote " << golden_path);
    return;
  }
  std::ifstream golden_file(golden_path);
  if (!golden_file) FAIL("no golden file " << golden_path << " (write it with DECLUTTER_UPDATE_GOLDEN=1)");
  const nlohmann::json golden = LoadJsonFile(golden_path);
  const std::vector<std::string> golden_actions = golden.at("executed");
  INFO("action sequence against the golden one (" << golden_path << "):\n" << Explain(golden_actions, executed)
                                                 << "If the change is intended, rewrite the goldens with "
                                                    "DECLUTTER_UPDATE_GOLDEN=1 ctest --test-dir build -L regression");
  CHECK(executed == golden_actions);
}

}  // namespace

// One test case per scenario, so that CTest runs them in parallel.
const char* const kScenarios[] = {"separated", "stack", "unreachable", "blocked_pair", "corner_cluster", "borderline_box",
                                   "row_of_three", "cube_and_boxes", "box_on_box", "cylinder_among_boxes",
                                   "one_on_its_side", "thesis_fig1_5"};

TEST_CASE("Every regression expectation file has a test case", "[regression]") {
  std::vector<std::string> files = ExpectationFiles("scenes/regression");
  for (const auto& f : ExpectationFiles("scenes/thesis")) files.push_back(f);
  CHECK(files.size() == std::size(kScenarios));
  for (const auto& f : files) {
    const std::string name = f.substr(f.rfind('/') + 1, f.size() - f.rfind('/') - 1 - std::string(".expect.json").size());
    INFO(f);
    CHECK(std::find(std::begin(kScenarios), std::end(kScenarios), name) != std::end(kScenarios));
  }
}

TEST_CASE("Regression: separated objects are grasped without pushes", "[regression]") {
  CheckScenario(DataPath("scenes/regression/separated.expect.json"));
}
TEST_CASE("Regression: the stacked object is grasped before the one below it", "[regression]") {
  CheckScenario(DataPath("scenes/regression/stack.expect.json"));
}
TEST_CASE("Regression: the unreachable object is reported", "[regression]") {
  CheckScenario(DataPath("scenes/regression/unreachable.expect.json"));
}
TEST_CASE("Regression: mutually blocked grasps are freed by a push", "[regression]") {
  CheckScenario(DataPath("scenes/regression/blocked_pair.expect.json"));
}
TEST_CASE("Regression: a touching cluster with no careful action is cleared down the fallback ladder", "[regression]") {
  CheckScenario(DataPath("scenes/regression/corner_cluster.expect.json"));
}

TEST_CASE("Regression: a box 2 mm narrower than the opening is grasped and held", "[regression]") {
  CheckScenario(DataPath("scenes/regression/borderline_box.expect.json"));
}

// The thesis' test worlds (scenes/thesis/, issue 15): its lab objects in its kinds of clusters.
TEST_CASE("Thesis scene: a row of three 6 cm boxes 1-2 cm apart is cleared", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/row_of_three.expect.json"));
}
TEST_CASE("Thesis scene: two 6 cm boxes beside an 8 cm cube are removed, the cube stays", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/cube_and_boxes.expect.json"));
}
TEST_CASE("Thesis scene: a box on a box is cleared top first", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/box_on_box.expect.json"));
}
TEST_CASE("Thesis scene: a cylinder among boxes is cleared", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/cylinder_among_boxes.expect.json"));
}
TEST_CASE("Thesis scene: four objects, one on its side, are cleared", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/one_on_its_side.expect.json"));
}
TEST_CASE("Thesis scene: the cluttered scene of the thesis' Figure 1.5 is cleared", "[regression][thesis]") {
  CheckScenario(DataPath("scenes/thesis/thesis_fig1_5.expect.json"));
}
