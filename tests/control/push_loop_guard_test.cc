// Push-loop breaking (thesis §3.4): an object pushed back and forth is caught when it returns.

#include <catch2/catch.hpp>

#include "control/push_loop_guard.h"

using namespace declutter;
using namespace declutter::control;

TEST_CASE("An object pushed there and back is caught on its return and the push is forbidden", "[control][loop]") {
  PushLoopGuard guard(0.03);
  const ObjectId a(0), b(1);
  const Eigen::Vector3d p0(0.50, 0.0, 0.03), p1(0.60, 0.0, 0.03), x(1, 0, 0);
  // Pushed +x from p0 to p1: no loop yet, even back at p0 after a single push.
  guard.NotePush(a, p0, x);
  CHECK(guard.Check(a, p1).empty());
  CHECK(guard.Check(a, p0 + Eigen::Vector3d(0.01, 0, 0)).empty());
  // Pushed back -x from p1 to (near) p0: a cycle. The +x push from p0 is forbidden from now on,
  // and nearby directions (within 30 degrees) with it; -x and other objects are not.
  guard.NotePush(a, p1, -x);
  const auto broken = guard.Check(a, p0 + Eigen::Vector3d(0.01, 0.005, 0));
  REQUIRE(broken.size() == 1);
  CHECK(broken[0].isApprox(x));
  CHECK(guard.breaks() == 1);
  CHECK(guard.Forbidden(a, x));
  CHECK(guard.Forbidden(a, Eigen::Vector3d(1, 0.3, 0)));
  CHECK_FALSE(guard.Forbidden(a, Eigen::Vector3d(0, 1, 0)));
  CHECK_FALSE(guard.Forbidden(a, -x));
  CHECK_FALSE(guard.Forbidden(b, x));
  // The same return is counted once.
  CHECK(guard.Check(a, p0).empty());
  CHECK(guard.breaks() == 1);
  // A grasp changes the table: everything is forgotten.
  guard.NoteGrasp();
  CHECK_FALSE(guard.Forbidden(a, x));
  guard.NotePush(a, p0, x);
  CHECK(guard.Check(a, p0).empty());
}

TEST_CASE("Pushes that keep moving an object away are no loop", "[control][loop]") {
  PushLoopGuard guard(0.03);
  const ObjectId a(3);
  Eigen::Vector3d p(0.40, 0.0, 0.03);
  for (int i = 0; i < 5; ++i) {
    guard.NotePush(a, p, Eigen::Vector3d(1, 0, 0));
    p.x() += 0.06;
    CHECK(guard.Check(a, p).empty());
  }
  CHECK(guard.breaks() == 0);
}
