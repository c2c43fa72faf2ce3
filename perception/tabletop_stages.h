#pragma once
/// @file
/// The stages of the tabletop pipeline (perception/tabletop.h), one function each, in the order
/// SegmentTabletop runs them. Each takes and returns plain data (points in B as floats, in pixel
/// order; indices into those points), so it can be run and tested alone:
///
///   1. FrameToPoints      depth frame -> points in B and their pixels
///   2. FitTablePlane      points -> the table plane (RANSAC), oriented toward the camera
///   3. PointHeights       points -> signed heights above that plane
///   4. TableOutline       table inliers -> the 2-D convex hull of the table top
///   5. PointsAboveTable   points -> those above the table and inside its outline (polygonal prism)
///   6. SegmentAboveTable  those points -> VCCS supervoxels, LCCP segments, tops split and joined
///   7. BuildObjects       segments -> TabletopObjects (edge cleaning, side-point snapping, size filter)
///
/// The config is the pipeline's (SegmentationConfig); none of the stages validates it
/// (SegmentTabletop does, once).

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "perception/tabletop.h"

namespace declutter::perception {

/// Stage 1. The frame's points in B with their pixel indices, in pixel order (NaN and out-of-range
/// depths dropped), optionally thinned to one point per input_voxel_m voxel (the one with the
/// smallest pixel index).
void FrameToPoints(const DepthFrame& frame, const SegmentationConfig& config, std::vector<Eigen::Vector3f>* points_B,
                   std::vector<int>* pixels);

/// Stage 2. The table plane: RANSAC (PCL, deterministic) on an even subsample of at most
/// table_ransac_max_points of `points_B`, for a plane within table_max_tilt_rad of table_up_B, within
/// table_distance_m; oriented so that the camera position `p_BC` lies above it (OrientedTablePlane).
/// nullopt, with the reason in `*why`, when no plane qualifies or the plane passes through the camera.
std::optional<TablePlane> FitTablePlane(const std::vector<Eigen::Vector3f>& points_B, const Eigen::Vector3d& p_BC,
                                        const SegmentationConfig& config, std::string* why);

/// Stage 3. Signed height of every point above `table` [m] (positive on the camera's side).
std::vector<float> PointHeights(const std::vector<Eigen::Vector3f>& points_B, const TablePlane& table);

/// Stage 4. The table top's outline: the 2-D convex hull (PCL) of the points within table_distance_m
/// of the plane, projected onto it. Because the plane maps image rows and columns to lines, the hull
/// is that of each row's and each column's extreme inliers. `pixels` (parallel to `points_B`, in pixel
/// order, as FrameToPoints gives them) and `intrinsics` locate the rows and columns. Returns the hull's
/// vertices in PCL's order (fewer than 3: degenerate).
std::vector<Eigen::Vector3f> TableOutline(const std::vector<Eigen::Vector3f>& points_B, const std::vector<float>& heights,
                                          const std::vector<int>& pixels, const CameraIntrinsics& intrinsics,
                                          const TablePlane& table, const SegmentationConfig& config);

/// `outline` in double precision, counter-clockwise seen from above `table` (TabletopScene::table_hull_B).
std::vector<Eigen::Vector3d> CounterClockwiseOutline(const std::vector<Eigen::Vector3f>& outline, const TablePlane& table);

/// Stage 5. Indices (ascending) of the points at heights in [min_object_height_m, max_object_height_m]
/// that lie inside the polygonal prism over `outline` (PCL ExtractPolygonalPrismData, view point the
/// camera `p_BC`, so that "above" is the camera's side).
std::vector<int> PointsAboveTable(const std::vector<Eigen::Vector3f>& points_B, const std::vector<float>& heights,
                                  const std::vector<Eigen::Vector3f>& outline, const Eigen::Vector3d& p_BC,
                                  const SegmentationConfig& config);

/// Stage 6's result: segments of the points above the table.
struct AboveTableSegments {
  /// Segment key -> indices into `above` (ascending). Key 0 holds LCCP's unlabelled points; the others
  /// are the segment's first point + 1 (LCCP's own labels depend on memory addresses).
  std::map<std::uint32_t, std::vector<int>> segments;
  std::vector<char> flat_point;   ///< per point of `above`: its supervoxel faces up (or it is on a ledge)
  int num_supervoxels = 0;        ///< supervoxels VCCS made
  int num_lccp_segments = 0;      ///< LCCP segments (key 0 excluded), before any split or merge
  int num_ledges = 0;             ///< narrow tops found in the image (find_ledges)
  int num_split_segments = 0;     ///< segments split among their tops (split_multi_top)
  int num_joined_top_pieces = 0;  ///< segments joined as pieces of one top (merge_occluded_tops)
  int num_merged_fragments = 0;   ///< segments merged into a neighbour as side fragments (merge_side_fragments)
  double supervoxels_ms = 0;      ///< CPU time of VCCS
  double lccp_ms = 0;             ///< CPU time of LCCP, the splits and the merges
};

/// Stage 6. VCCS supervoxels (colour from the frame's RGB where present) and LCCP segments of the
/// points `above` (indices into `points_B`); then, as configured, segments with several tops split
/// among them (split_multi_top, find_ledges), pieces of one top joined (merge_occluded_tops) and side
/// fragments merged into their object (merge_side_fragments). `pixels` is parallel to `points_B`.
AboveTableSegments SegmentAboveTable(const DepthFrame& frame, const std::vector<Eigen::Vector3f>& points_B,
                                     const std::vector<float>& heights, const std::vector<int>& pixels,
                                     const std::vector<int>& above, const TablePlane& table,
                                     const SegmentationConfig& config);

/// Stage 6's last step (merge_side_fragments): merges side fragments into the object they flank.
/// Segments of `*segments` (key 0 left out) are visited by decreasing footprint area (their points
/// `points_B[above[j]]` projected on `table`); one without a top of its own (fewer than top_min_points
/// `flat_point`s, or fewer than half) whose points lie mostly (fragment_min_share) within
/// fragment_band_m of an earlier root's footprint outline, and whose top is not higher than that
/// root's plus fragment_max_rise_m, joins the root; one along the sides of several roots is split
/// among them, each point to the nearest outline it may flank (a point may flank only a root no
/// lower than itself less fragment_max_rise_m). A fragment that came before the tops it flanks is
/// split among them only if it reaches above the lowest by top_min_points points. Merged segments'
/// members stay sorted. Returns the number of segments merged or split.
int MergeSideFragments(const std::vector<Eigen::Vector3f>& points_B, const std::vector<float>& heights,
                       const std::vector<int>& above, const std::vector<char>& flat_point, const TablePlane& table,
                       const SegmentationConfig& config, std::map<std::uint32_t, std::vector<int>>* segments);

/// Stage 7. The objects of `segments`: edge points removed (clean_edges), side points snapped onto
/// their object's top outline (snap_side_points), segments below min_points_per_object and key 0
/// recorded in `r->dropped`; the others become r->scene.objects (ids 0..n-1 in key order) with their
/// pixels in r->object_pixels. Updates r's counters num_edge_points_removed and num_side_points_snapped.
void BuildObjects(const DepthFrame& frame, const std::vector<Eigen::Vector3f>& points_B, const std::vector<int>& pixels,
                  const std::vector<int>& above, std::map<std::uint32_t, std::vector<int>> segments,
                  const TablePlane& table, const SegmentationConfig& config, SegmentationResult* r);

}  // namespace declutter::perception
