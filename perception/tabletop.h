#pragma once
/// @file
/// Tabletop perception (thesis §4.1): one depth frame → the table plane, the table outline and one
/// point cloud per object, by RANSAC + convex hull + polygonal prism (tabletop detection) and VCCS
/// supervoxels + LCCP (Stein et al., CVPR 2014) segmentation. PCL stays inside tabletop.cc; this
/// header is plain data.
///
///     const SegmentationResult r = SegmentTabletop(frame, SegmentationConfig{});
///     if (r.status == PerceptionStatus::kOk) UseObjects(r.scene.objects);

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/error.h"
#include "perception/depth_frame.h"
#include "perception/tabletop_scene.h"

namespace declutter::perception {

/// The fields of SegmentationConfig (common/config_fields.h).
#define DECLUTTER_SEGMENTATION_CONFIG_FIELDS(FIELD)                                                                    \
  /* Input. */                                                                                                         \
  FIELD(double, min_range_m, 0.3, Positive(), "depths below this are dropped as invalid")                              \
  FIELD(double, max_range_m, 4.0, Positive(), "depths beyond this are dropped as invalid")                             \
  FIELD(double, input_voxel_m, 0.0, NonNegative(),                                                                     \
        "optional voxel down-sampling of the input cloud (0 = off; <= voxel_resolution_m)")                            \
  /* Table plane (RANSAC). */                                                                                          \
  FIELD(double, table_distance_m, 0.01, Positive(), "RANSAC inlier distance to the plane (thesis: 0.01)")              \
  FIELD(int, table_ransac_iterations, 200, InRange(1, 100000), "RANSAC iterations")                                    \
  FIELD(int, table_ransac_max_points, 20000, AtLeast(100),                                                             \
        "RANSAC runs on at most this many points (even pixel subsample)")                                              \
  FIELD(Eigen::Vector3d, table_up_B, Eigen::Vector3d::UnitZ(), NonZero(),                                              \
        "expected table normal in B (only its line matters)")                                                          \
  FIELD(double, table_max_tilt_rad, 20.0 * M_PI / 180.0, InRangeAboveLow(0, M_PI / 2),                                 \
        "the table normal lies within this angle of table_up_B (20 deg)")                                              \
  FIELD(double, table_min_fraction, 0.05, InRange(0, 1),                                                               \
        "the table must hold at least this fraction of the valid points")                                              \
  /* Points above the table (prism). */                                                                                \
  FIELD(double, min_object_height_m, 0.007, NonNegative(),                                                             \
        "low cut above the plane: lower points are table (thesis: 0.025, B15)")                                        \
  FIELD(double, max_object_height_m, 0.5, Positive(), "high cut above the plane (arm, camera mount)")                  \
  /* VCCS supervoxels. */                                                                                              \
  FIELD(double, voxel_resolution_m, 0.005, Positive(), "VCCS voxel size (thesis: 0.005)")                              \
  FIELD(double, seed_resolution_m, 0.02, Positive(), "VCCS seed spacing (thesis: 0.02)")                               \
  FIELD(double, color_importance, 0.0, NonNegative(), "VCCS colour weight (thesis: 0)")                                \
  FIELD(double, spatial_importance, 1.0, NonNegative(), "VCCS spatial weight (thesis: 1)")                             \
  FIELD(double, normal_importance, 4.0, NonNegative(), "VCCS normal weight (thesis: 4)")                               \
  /* LCCP. */                                                                                                          \
  FIELD(double, concavity_tolerance_rad, 15.0 * M_PI / 180.0, InRangeBelowHigh(0, M_PI / 2),                           \
        "LCCP concavity tolerance (thesis: 15 deg)")                                                                   \
  FIELD(bool, smoothness_check, true, Any(), "LCCP smoothness check (thesis: on)")                                     \
  FIELD(double, smoothness_threshold, 0.1, NonNegative(), "LCCP smoothness threshold, in voxel units (thesis: 0.1)")   \
  FIELD(bool, sanity_check, true, Any(), "LCCP sanity criterion (thesis: on)")                                         \
  FIELD(int, k_factor, 0, InRange(0, 10), "LCCP extended convexity k (thesis: 0)")                                     \
  FIELD(int, min_segment_size, 5, NonNegative(), "LCCP merges segments of fewer supervoxels (thesis: 5)")              \
  /* Stacked and adjacent objects of different heights. Seen from above, VCCS supervoxels straddle                     \
       the corner where one object's side meets another's top, and LCCP then joins them. A segment that                \
       holds two or more flat tops (groups of adjacent supervoxels facing up at similar heights) is split              \
       among them: each point goes to the lowest top whose footprint (widened by fragment_band_m) covers               \
       it and that is not lower than the point (not in the thesis). */                                                 \
  FIELD(bool, split_multi_top, true, Any(), "split segments holding several tops")                                     \
  FIELD(double, top_max_tilt_rad, 25.0 * M_PI / 180.0, InOpenRange(0, M_PI / 2),                                       \
        "a supervoxel is flat if its normal is this close to the table normal (25 deg)")                               \
  FIELD(double, top_step_m, 0.01, Positive(), "adjacent flat supervoxels join one top if their heights differ less")   \
  FIELD(int, top_min_points, 20, AtLeast(1), "smaller tops are ignored (chosen on bench perception seeds 1-2)")        \
  FIELD(double, top_height_tolerance_m, 0.005, NonNegative(),                                                          \
        "a point may lie this much above the top it is given to (about the sensor's depth step at 1 m; chosen on bench seeds 1, 2, 5)") \
  /* Objects of one height side by side: VCCS joins their tops across a narrow gap and LCCP their                      \
       segments. Two flat supervoxels (or two tops of one segment) of similar height are one surface                   \
       only if the depth image shows no gap between them: walking the image line between their                         \
       centroids (and two parallel lines 2 px to either side: the lateral noise fills a narrow gap in                  \
       places), fewer than top_gap_min_pixels pixels see a point more than top_gap_m below both (the                   \
       table or a side face down in the gap) or have no measurement (the projector's shadow in the                     \
       gap). An object standing on a surface is higher and does not count, nor does its shadow, so a                   \
       top partly hidden by what stands on it stays one (not in the thesis). */                                        \
  FIELD(double, top_gap_m, 0.007, NonNegative(),                                                                       \
        "height below both tops that marks a gap pixel (0 = off; chosen on bench seeds 1, 2, 5)")                      \
  FIELD(int, top_gap_min_pixels, 2, AtLeast(1), "gap pixels that separate two surfaces")                               \
  /* Ledges: the visible rim of a box under a box of nearly its size is too narrow for a flat                          \
       supervoxel (each straddles the rim and the upper box's side), so it is found in the image                       \
       instead: points whose 4 image neighbours lie within ledge_tolerance_m of their height, joined                   \
       4-connected, not already in a top, with top_min_points points, are tops too (not in the thesis). */             \
  FIELD(bool, find_ledges, true, Any(), "look for narrow tops in the image")                                           \
  FIELD(double, ledge_tolerance_m, 0.007, Positive(),                                                                  \
        "height difference of image neighbours on a ledge (chosen on bench seeds 1, 2, 5, checked on 4, 6, 8)")        \
  /* A top split by an object standing on it: LCCP returns the visible pieces around the upper object                  \
       as separate segments. Two segments with tops of their own at one height (95th percentiles within                \
       occluded_top_max_step_m: about one depth step of the sensor, pieces of one surface) are joined if the image line between their tops crosses something higher (at least \
       top_gap_min_pixels pixels more than top_gap_m above both) and shows no gap (as above); side by                  \
       side objects of one height with nothing between them stay apart (not in the thesis). */                         \
  FIELD(bool, merge_occluded_tops, true, Any(), "join the pieces of a top that an object on it splits")                \
  FIELD(double, occluded_top_max_distance_m, 0.25, Positive(),                                                         \
        "pieces' top centroids at most this far apart (horizontally)")                                                 \
  FIELD(double, occluded_top_max_step_m, 0.005, NonNegative(), "pieces' top heights differ at most this much")         \
  /* Side fragments. Seen from above, an object's side faces are sampled sparsely and VCCS often leaves                \
       them unconnected to its top; such a segment lies in a thin band around a larger segment's footprint             \
       and no higher than it, and is merged into it (not in the thesis). */                                            \
  FIELD(bool, merge_side_fragments, true, Any(), "merge side fragments into the segment they flank")                   \
  FIELD(double, fragment_band_m, 0.01, Positive(), "half-width of the band around a footprint's outline")              \
  FIELD(double, fragment_min_share, 0.8, InRangeAboveLow(0, 1),                                                        \
        "share of a fragment's points that must lie in the band")                                                      \
  FIELD(double, fragment_max_rise_m, 0.01, NonNegative(),                                                              \
        "a fragment's top may exceed its parent's top by at most this")                                                \
  /* Edge pixels. The Kinect's lateral noise (docs/facts/kinect.md §3.3: each pixel measures the depth of a            \
       neighbour about 0.8 px away) lets pixels just outside an object take the object's depth: they                   \
       come back as points at the object's height beyond its true outline and widen its hull and box                   \
       by 2-3 px a side. Such a pixel is surrounded mostly by pixels of other segments or the table, a                 \
       true edge pixel mostly by its own segment's: a segment point is kept only if at least                           \
       edge_min_same_share of its voting 8-neighbours in the image belong to its segment (a majority                   \
       filter of the segment's mask; pixels without a measurement vote against). */                                    \
  FIELD(bool, clean_edges, true, Any(), "drop segment points that their image neighbourhood outvotes")                 \
  FIELD(double, edge_min_same_share, 0.5, InRange(0, 1),                                                               \
        "share of voting 8-neighbours that must be in the same segment")                                               \
  /* Side points. Seen from above, an object's side faces are seen at grazing incidence, where the                     \
       Kinect's depth noise is largest (Nguyen's steep-angle term) and a one-pixel lateral shift changes               \
       the depth by centimetres; their points scatter along the viewing rays, several millimetres beyond               \
       the face. Where an object's top (its points within top_band_m of its top) covers nearly all of                  \
       its footprint (at least footprint_min_top_share of the area of all its points' footprint), its                  \
       side points outside the top's footprint are moved horizontally onto the top's outline (height                   \
       kept); an object whose points reach well beyond its top (a tilted box's overhang, a ball) keeps                 \
       them as they are.                                                                                               \
       The top is filtered in the image as the segments are (see clean_edges), with its own share: the                 \
       hull keeps the extremes of what survives, so the share is set a little above one half (5 of 8):                 \
       at 0.5 the footprints came out 1.8 mm too large (median over seeds 1-2 of bench perception), at                 \
       0.6 about right; a top pixel the filter rejects is a side point. */                                             \
  FIELD(bool, snap_side_points, true, Any(), "move noisy side points onto the outline of the object's top")            \
  FIELD(double, top_min_same_share, 0.6, InRange(0, 1),                                                                \
        "share of voting 8-neighbours that must be top pixels of the object")                                          \
  FIELD(double, top_band_m, 0.015, NonNegative(),                                                                      \
        "points this close below an object's top (98th percentile) are its top")                                       \
  FIELD(double, footprint_min_top_share, 0.7, InRange(0, 1),                                                           \
        "the top's footprint area / all points' footprint area needed to snap")                                        \
  /* Objects. */                                                                                                       \
  FIELD(int, min_points_per_object, 200, AtLeast(1),                                                                   \
        "smaller segments are reported, not returned as objects (thesis: 200)")

/// Parameters of the tabletop pipeline. Defaults: the thesis' final configuration
/// (docs/facts/thesis-implementation.md §2.0) where it had one, with its bugs fixed (B7, B15).
struct SegmentationConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_SEGMENTATION_CONFIG_FIELDS)
  /// max_range_m > min_range_m, input_voxel_m <= voxel_resolution_m < seed_resolution_m,
  /// max_object_height_m > min_object_height_m.
  static void CheckRelations(const SegmentationConfig& c, const ConfigPath& where);
};

/// Outcome of SegmentTabletop. Anything but kOk leaves `scene.objects` empty.
enum class PerceptionStatus {
  kOk,            ///< table found; objects (possibly none) segmented
  kEmptyFrame,    ///< the frame has no pixels
  kInvalidFrame,  ///< the frame's arrays do not match its size
  kNoValidDepth,  ///< no pixel has a valid depth (all NaN or out of range)
  kNoTable,       ///< no plane qualifies as the table
};
/// Name of a status, e.g. "no_table".
const char* ToString(PerceptionStatus status);

/// Time of each stage [ms]: CPU time of the calling thread (the pipeline runs on one core), so that
/// the numbers do not depend on what else the machine runs; `wall_ms` is the wall-clock total.
struct StageTimes {
  double points_ms = 0;       ///< depth → points in B (NaN dropped, optional voxel grid)
  double plane_ms = 0;        ///< RANSAC table plane
  double hull_ms = 0;         ///< 2-D convex hull of the table inliers
  double prism_ms = 0;        ///< points above the table inside the outline
  double supervoxels_ms = 0;  ///< VCCS
  double lccp_ms = 0;         ///< LCCP
  double objects_ms = 0;      ///< per-object rich hulls, centroids, boxes
  double total_ms = 0;        ///< everything
  double wall_ms = 0;         ///< everything, wall clock
};

/// Thrown by MakeTabletopObject for points that span no object (too few, on one line seen from above,
/// a flat hull): a property of the frame, not of the caller's input.
class DegenerateSegment : public Error {
 public:
  using Error::Error;
};

/// A segment that LCCP returned but that was too small to be an object (or VCCS' unlabelled points),
/// or whose points span no object (DegenerateSegment).
struct DroppedSegment {
  int segment_key = 0;                    ///< 0: points VCCS left unlabelled (LCCP label 0); else 1 + its first point's index
  int num_points = 0;                     ///< number of points
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();  ///< their centroid
  std::vector<int> pixels;                ///< their pixel indices (v * width + u)
  std::string reason;                     ///< why it was dropped: "too small" or the DegenerateSegment message
};

/// The result of SegmentTabletop: the scene plus what evaluation and reports need.
struct SegmentationResult {
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;                    ///< what went wrong (empty on kOk)
  TabletopScene scene;                    ///< table, outline and objects (ids 0..n-1 in the order of their first pixel)
  /// Per object (parallel to scene.objects): the pixel index of each of its points (parallel to points_B).
  std::vector<std::vector<int>> object_pixels;
  std::vector<DroppedSegment> dropped;    ///< LCCP segments below min_points_per_object, and label 0
  std::vector<int> input_pixels;          ///< pixel index of every point the pipeline started from
  int num_table_inliers = 0;              ///< input points within table_distance_m of the plane
  int num_above_table = 0;                ///< points handed to VCCS
  int num_supervoxels = 0;                ///< supervoxels VCCS made
  int num_lccp_segments = 0;              ///< LCCP segments before the size filter (label 0 excluded)
  int num_merged_fragments = 0;           ///< LCCP segments merged into a neighbour as side fragments
  int num_split_segments = 0;             ///< LCCP segments split among their tops
  int num_ledges = 0;                     ///< narrow tops found in the image (find_ledges)
  int num_joined_top_pieces = 0;          ///< segments joined into another as pieces of one top (merge_occluded_tops)
  int num_edge_points_removed = 0;        ///< segment points dropped by the edge filter (clean_edges)
  int num_side_points_snapped = 0;        ///< side points moved onto their object's top outline (snap_side_points)
  StageTimes times;
};

/// Runs the pipeline on `frame` (depth in the camera frame, X_BC its pose in B). Expected failures
/// (empty frame, all NaN, no table) come back as a status; a bad config throws BadInput.
/// Deterministic: the same frame and config give the same result.
SegmentationResult SegmentTabletop(const DepthFrame& frame, const SegmentationConfig& config);

/// The table plane from plane coefficients (a, b, c, d) of a·x + b·y + c·z + d = 0 in B, of either
/// sign: normalised and oriented so that `viewpoint_B` (the camera) lies on its positive side, i.e.
/// the normal points up, away from the table. Throws BadInput if (a, b, c) is zero or the viewpoint
/// lies on the plane.
TablePlane OrientedTablePlane(const Eigen::Vector4d& coefficients, const Eigen::Vector3d& viewpoint_B);

/// Geometry of one object from its points (thesis §4.2.1): centroid, "rich" convex hull (3-D hull of
/// the points and their projections onto the table; triangles counter-clockwise seen from outside)
/// and the minimum-area bounding box on the table plane (axis 0 the longer side, axis 2 the normal;
/// from the table up to the 98th percentile of the points' heights, robust to outliers).
/// Needs at least 3 points not all on one vertical line with a hull of some volume; throws
/// DegenerateSegment otherwise (SegmentTabletop then drops the segment).
TabletopObject MakeTabletopObject(ObjectId id, std::vector<Eigen::Vector3d> points_B, const TablePlane& table);

}  // namespace declutter::perception
