#include <catch2/catch.hpp>

#include "control/episode_metrics.h"
#include "control/object_tracker.h"

using namespace declutter;
using namespace declutter::control;

TEST_CASE("Levenshtein distance between action sequences", "[control]") {
  CHECK(LevenshteinDistance({}, {}) == 0);
  CHECK(LevenshteinDistance({"(grasp o1)"}, {}) == 1);
  CHECK(LevenshteinDistance({"(grasp o1)", "(grasp o2)"}, {"(grasp o2)", "(grasp o1)"}) == 2);
  CHECK(LevenshteinDistance({"(push o1 dir1)", "(grasp o1)", "(grasp o2)"}, {"(grasp o2)", "(grasp o1)"}) == 2);
  CHECK(LevenshteinDistance({"a", "b", "c"}, {"a", "x", "c"}) == 1);
}

TEST_CASE("Tracker keeps ids across frames and follows pushes", "[control]") {
  ObjectTracker tracker;
  const auto ids0 = tracker.Assign({{0.5, 0.0, 0.02}, {0.6, 0.1, 0.02}, {0.4, -0.2, 0.03}});
  REQUIRE(ids0.size() == 3);
  CHECK(ids0[0] != ids0[1]);
  CHECK(ids0[1] != ids0[2]);
  // Next frame: detections come in another order, one moved by a 10 cm push along +x (announced).
  tracker.NotePush(ids0[1], {0.10, 0.0, 0.0});
  const auto ids1 = tracker.Assign({{0.4, -0.2, 0.03}, {0.70, 0.1, 0.02}, {0.501, 0.0, 0.02}});
  CHECK(ids1[0] == ids0[2]);
  CHECK(ids1[1] == ids0[1]);
  CHECK(ids1[2] == ids0[0]);
  // Removed objects vanish; a new object gets a fresh id.
  tracker.NoteRemoved(ids0[0]);
  const auto ids2 = tracker.Assign({{0.4, -0.2, 0.03}, {0.70, 0.1, 0.02}, {0.9, 0.3, 0.02}});
  CHECK(ids2[0] == ids0[2]);
  CHECK(ids2[1] == ids0[1]);
  CHECK(ids2[2] != ids0[0]);
  CHECK(ids2[2] != ids0[1]);
  CHECK(ids2[2] != ids0[2]);
}

TEST_CASE("Tracker without the push hint treats a far-moved object as new", "[control]") {
  ObjectTracker tracker;
  const auto ids0 = tracker.Assign({{0.5, 0.0, 0.02}});
  const auto ids1 = tracker.Assign({{0.7, 0.0, 0.02}});
  CHECK(ids1[0] != ids0[0]);
}

TEST_CASE("New objects are numbered by position, whatever the detection order", "[control][tracker]") {
  const std::vector<Eigen::Vector3d> a = {{0.50, 0.10, 0.03}, {0.60, -0.10, 0.03}, {0.55, 0.0, 0.03}};
  const std::vector<Eigen::Vector3d> b = {a[2], a[0], a[1]};
  ObjectTracker ta, tb;
  const std::vector<ObjectId> ia = ta.Assign(a), ib = tb.Assign(b);
  CHECK(ia[0] == ib[1]);
  CHECK(ia[1] == ib[2]);
  CHECK(ia[2] == ib[0]);
  // Objects side by side along x or along y get distinct places in the order.
  ObjectTracker tx;
  const std::vector<ObjectId> ix = tx.Assign({{0.60, 0.0, 0.0}, {0.50, 0.0, 0.0}});
  CHECK(ix[1].value() < ix[0].value());
}
