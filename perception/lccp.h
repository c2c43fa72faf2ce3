#pragma once
/// @file
/// LCCP (Stein et al., "Object Partitioning using Local Convexity", CVPR 2014) over VCCS supervoxels,
/// with every order canonical: the result is a function of the supervoxels alone.
///
/// Why not pcl::LCCPSegmentation: it keeps its supervoxel graph in a boost::adjacency_list with
/// setS vertex and edge storage, i.e. std::set<void*> ordered by the heap addresses of the vertex
/// objects. Its grouping numbers the segments in that order, and its small-segment merge visits the
/// supervoxels in that order and breaks ties between equally large neighbours by those numbers, so
/// the same supervoxels could merge differently from one run to the next (pcl 1.13,
/// segmentation/impl/lccp_segmentation.hpp: doGrouping, mergeSmallSegments). PCL's VCCS itself is
/// deterministic (its leaves are ordered by voxel index, the adjacency octree by key) and is kept.
///
/// This implementation follows the same steps with the same criteria: an edge is convex by the
/// convexity criterion (or concave with normals within the concavity tolerance), passes the
/// optional smoothness check (no step between the patches larger than the one their normals
/// explain plus smoothness_threshold voxels) and the optional sanity criterion (the angle between
/// the patches' intersection line and the line between their centroids above a sigmoid of the
/// normal angle); with k > 0 a convex edge needs k common neighbours convexly connected to both;
/// segments are the connected components of valid edges; segments of at most min_segment_size
/// supervoxels join their largest neighbour. Supervoxels are visited in ascending label order,
/// neighbours in ascending label order, and segments are numbered 1, 2, ... in the order of their
/// lowest supervoxel label: what PCL computes for a graph whose storage kept labels in order.

#include <cstdint>
#include <map>

#include <pcl/point_types.h>
#include <pcl/segmentation/supervoxel_clustering.h>

namespace declutter::perception {

struct SegmentationConfig;

/// LCCP's parameters (the fields of pcl::LCCPSegmentation's setters).
struct LccpParams {
  float concavity_tolerance_deg = 10;  ///< concave edges with normals closer than this are kept
  bool smoothness_check = true;
  float voxel_resolution_m = 0.005f;
  float seed_resolution_m = 0.02f;
  float smoothness_threshold = 0.1f;   ///< in voxels
  bool sanity_check = true;
  unsigned k_factor = 0;
  unsigned min_segment_size = 0;       ///< 0: no merging of small segments
};

/// The LCCP fields of a segmentation config.
LccpParams LccpParamsFrom(const SegmentationConfig& config);

/// Supervoxel label -> segment label (1, 2, ...) for every supervoxel of `supervoxels`.
/// `adjacency` is VCCS's getSupervoxelAdjacency (each edge in both directions).
std::map<std::uint32_t, std::uint32_t> LccpSegment(
    const std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr>& supervoxels,
    const std::multimap<std::uint32_t, std::uint32_t>& adjacency, const LccpParams& params);

/// The convexity test of one pair of supervoxels (exposed for tests): true if the connection is
/// convex (or concave within the tolerance) and passes the enabled checks.
bool LccpConnectionIsConvex(const pcl::Supervoxel<pcl::PointXYZRGBA>& source, const pcl::Supervoxel<pcl::PointXYZRGBA>& target,
                            const LccpParams& params);

}  // namespace declutter::perception
