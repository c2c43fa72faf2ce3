#include "perception/lccp.h"

#include "perception/tabletop.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <pcl/common/common.h>

#include "common/error.h"

namespace declutter::perception {

LccpParams LccpParamsFrom(const SegmentationConfig& config) {
  LccpParams p;
  p.concavity_tolerance_deg = static_cast<float>(config.concavity_tolerance_rad * 180.0 / M_PI);  // PCL's LCCP works in degrees
  p.sanity_check = config.sanity_check;
  p.smoothness_check = config.smoothness_check;
  p.voxel_resolution_m = static_cast<float>(config.voxel_resolution_m);
  p.seed_resolution_m = static_cast<float>(config.seed_resolution_m);
  p.smoothness_threshold = static_cast<float>(config.smoothness_threshold);
  p.k_factor = static_cast<unsigned>(config.k_factor);
  p.min_segment_size = static_cast<unsigned>(config.min_segment_size);
  return p;
}

bool LccpConnectionIsConvex(const pcl::Supervoxel<pcl::PointXYZRGBA>& source, const pcl::Supervoxel<pcl::PointXYZRGBA>& target,
                            const LccpParams& params) {
  if (params.concavity_tolerance_deg < 0) return false;  // a negative tolerance merges nothing
  const Eigen::Vector3f c_s = source.centroid_.getVector3fMap();
  const Eigen::Vector3f c_t = target.centroid_.getVector3fMap();
  const Eigen::Vector3f n_s = source.normal_.getNormalVector3fMap().normalized();
  const Eigen::Vector3f n_t = target.normal_.getNormalVector3fMap().normalized();
  const float normal_angle_deg = static_cast<float>(pcl::getAngle3D(n_s, n_t, true));
  const Eigen::Vector3f t_to_s = c_s - c_t;
  const Eigen::Vector3f cross = n_s.cross(n_t);

  // Smoothness: the patches' offset along their normals may not exceed what their angle explains
  // over one seed (plus a slack of smoothness_threshold voxels for nearly parallel patches).
  if (params.smoothness_check) {
    const float expected = cross.norm() * params.seed_resolution_m;
    const float d_s = std::fabs(t_to_s.dot(n_s)), d_t = std::fabs((-t_to_s).dot(n_t));
    const float offset = d_s < d_t ? d_s : d_t;  // written out: with a NaN normal, the target's
    if (offset > expected + params.smoothness_threshold * params.voxel_resolution_m) return false;
  }
  bool convex = true;
  // Sanity: convexity is only defined where the line between the centroids crosses the patches'
  // intersection line steeply enough; the required angle grows with the normal angle (a sigmoid).
  if (params.sanity_check) {
    const float intersection_deg = static_cast<float>(pcl::getAngle3D(cross, t_to_s, true));
    const float min_intersection_deg = intersection_deg < 90.f ? intersection_deg : 180.f - intersection_deg;
    const float threshold_deg = static_cast<float>(60.0 / (1.0 + std::exp(-0.25 * (normal_angle_deg - 25.0))));
    if (min_intersection_deg < threshold_deg) convex = false;
  }
  // Convexity: the source's normal points away from the target at least as much as the target's
  // normal does from the source; a concave connection passes only with nearly parallel normals.
  // (A supervoxel too small for a normal has a NaN one: every comparison with it is false, so its
  // connections count as smooth, sane and concave, and so are not valid, as in the paper's code.)
  if (!(pcl::getAngle3D(t_to_s, n_s) - pcl::getAngle3D(t_to_s, n_t) <= 0))
    convex = convex && normal_angle_deg < params.concavity_tolerance_deg;
  return convex;
}

std::map<std::uint32_t, std::uint32_t> LccpSegment(
    const std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr>& supervoxels,
    const std::multimap<std::uint32_t, std::uint32_t>& adjacency, const LccpParams& params) {
  // The graph: neighbours of each supervoxel in ascending label order, without loops.
  std::map<std::uint32_t, std::vector<std::uint32_t>> neighbours;
  for (const auto& [label, sv] : supervoxels) neighbours[label];
  for (const auto& [a, b] : adjacency) {
    if (a == b || !supervoxels.count(a) || !supervoxels.count(b)) continue;
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  for (auto& [label, n] : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  // Edge classification, keyed by (lower label, higher label).
  std::map<std::pair<std::uint32_t, std::uint32_t>, bool> convex, valid;
  for (const auto& [a, ns] : neighbours)
    for (std::uint32_t b : ns)
      if (a < b) valid[{a, b}] = convex[{a, b}] = LccpConnectionIsConvex(*supervoxels.at(a), *supervoxels.at(b), params);
  auto key = [](std::uint32_t a, std::uint32_t b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); };
  if (params.k_factor > 0) {
    for (auto& [edge, ok] : valid) {
      if (!convex.at(edge)) continue;
      unsigned count = 0;
      const auto& ns = neighbours.at(edge.first);
      const auto& nt = neighbours.at(edge.second);
      for (std::uint32_t n : ns) {
        if (!std::binary_search(nt.begin(), nt.end(), n)) continue;
        if (convex.at(key(edge.first, n)) && convex.at(key(edge.second, n))) ++count;
        if (count >= params.k_factor) break;
      }
      if (count < params.k_factor) ok = false;
    }
  }
  // Grouping: connected components over valid edges, numbered by their lowest label.
  std::map<std::uint32_t, std::uint32_t> segment_of;
  std::map<std::uint32_t, std::set<std::uint32_t>> members;
  std::uint32_t next = 1;
  for (const auto& [label, ns] : neighbours) {
    if (segment_of.count(label)) continue;
    const std::uint32_t seg = next++;
    std::vector<std::uint32_t> stack = {label};
    segment_of[label] = seg;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      members[seg].insert(v);
      for (std::uint32_t n : neighbours.at(v))
        if (!segment_of.count(n) && valid.at(key(v, n))) {
          segment_of[n] = seg;
          stack.push_back(n);
        }
    }
  }
  if (params.min_segment_size == 0) return segment_of;

  // Small segments join their largest neighbour (ties: the highest segment number, as PCL's `>=`
  // over an ordered set gives), one pass over the supervoxels at a time until none is left to merge.
  auto segment_neighbours = [&]() {
    std::map<std::uint32_t, std::set<std::uint32_t>> adj;
    for (const auto& [v, ns] : neighbours)
      for (std::uint32_t n : ns)
        if (segment_of.at(v) != segment_of.at(n)) adj[segment_of.at(v)].insert(segment_of.at(n));
    return adj;
  };
  std::map<std::uint32_t, std::set<std::uint32_t>> seg_adj = segment_neighbours();
  std::set<std::uint32_t> filtered;
  // Each pass that merges removes at least one segment; the bound only guards against a pass that
  // keeps finding a small segment whose largest neighbour was merged away already.
  const std::size_t max_passes = supervoxels.size() + 2;
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    bool again = false;
    for (const auto& [v, ns] : neighbours) {
      const std::uint32_t current = segment_of.at(v);
      const auto adj_it = seg_adj.find(current);
      if (adj_it == seg_adj.end() || adj_it->second.empty()) continue;
      std::size_t largest_size = members[current].size();
      if (largest_size > params.min_segment_size) continue;
      again = true;
      std::uint32_t largest = current;
      for (std::uint32_t n : adj_it->second)
        if (members[n].size() >= largest_size) largest = n, largest_size = members[n].size();
      if (largest == current || filtered.count(largest)) continue;
      segment_of[v] = largest;
      filtered.insert(current);
      const std::set<std::uint32_t> moved = members[current];
      members[largest].insert(moved.begin(), moved.end());
    }
    for (std::uint32_t f : filtered) members.erase(f);
    seg_adj = segment_neighbours();
    if (!again) break;
  }
  return segment_of;
}

}  // namespace declutter::perception
