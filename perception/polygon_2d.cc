#include "perception/polygon_2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace declutter::perception {
namespace {
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}
}  // namespace

std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

Eigen::Vector2d ClosestBoundaryPoint(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  DECLUTTER_THROW_UNLESS(!poly.empty(), "ClosestBoundaryPoint: empty polygon");
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d closest = poly.front();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * ab;
    const double d = (q - p).norm();
    if (d < best) best = d, closest = q;
  }
  return closest;
}

double DistanceToBoundary(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  if (poly.empty()) return std::numeric_limits<double>::infinity();
  return (ClosestBoundaryPoint(poly, p) - p).norm();
}

bool InsideConvexPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  if (poly.size() < 3) return false;
  for (std::size_t i = 0; i < poly.size(); ++i)
    if (Cross(poly[i], poly[(i + 1) % poly.size()], p) < 0) return false;
  return true;
}

Rectangle2d MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& polygon) {
  double best_area = std::numeric_limits<double>::infinity();
  Rectangle2d best;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - polygon[i];
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d a = edge.normalized(), b(-a.y(), a.x());
    Eigen::Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const auto& q : polygon) {
      const Eigen::Vector2d s(a.dot(q), b.dot(q));
      lo = lo.cwiseMin(s);
      hi = hi.cwiseMax(s);
    }
    const double area = (hi - lo).prod();
    if (area < best_area - 1e-15) {
      best_area = area;
      best.direction = a;
      best.lo = lo;
      best.hi = hi;
    }
  }
  return best;
}

}  // namespace declutter::perception
