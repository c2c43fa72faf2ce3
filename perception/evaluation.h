#pragma once
/// @file
/// Segmentation measured against ground truth: the simulator's object-id image (DepthFrame::labels).
/// Segments are matched to true objects by point overlap over the points the pipeline started from
/// (SegmentationResult::input_pixels), so an object's points lost by any stage count as misses.

#include <nlohmann/json.hpp>

#include <vector>

#include "common/ids.h"
#include "perception/depth_frame.h"
#include "perception/tabletop.h"

namespace declutter::perception {

/// Thresholds of the evaluation.
#define DECLUTTER_EVALUATION_CONFIG_FIELDS(FIELD)                                                                      \
  FIELD(double, match_iou, 0.7, InRange(0, 1), "an object is matched if its best segment's IoU reaches this")          \
  FIELD(double, majority_fraction, 0.5, InRange(0, 1),                                                                 \
        "a segment belongs to the object holding more than this share of its points")                                  \
  FIELD(double, merge_fraction, 0.2, InRange(0, 1),                                                                    \
        "a segment merges objects if it holds at least this share of each of two or more")                             \
  FIELD(int, min_true_points, 1, NonNegative(), "objects with fewer visible points are listed but not counted")
struct EvaluationConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_EVALUATION_CONFIG_FIELDS)
};

/// How one true object was segmented.
struct ObjectMatch {
  ObjectId true_id;           ///< scene id (its label in the object-id image)
  int true_points = 0;        ///< input points that carry its label
  bool counted = true;        ///< true_points >= min_true_points
  int best_segment = -1;      ///< index into scene.objects of the segment with the highest IoU (-1: none)
  int overlap_points = 0;     ///< points shared with that segment
  double iou = 0.0;           ///< IoU of the object's points and that segment's points
  bool matched = false;       ///< iou >= match_iou
  int segments = 0;           ///< segments that belong to this object (majority): > 1 is over-segmentation
};

/// How one segment relates to the truth.
struct SegmentMatch {
  int num_points = 0;                    ///< points in the segment
  std::int32_t majority_label = kLabelNothing;  ///< label holding the most of its points
  double majority_share = 0.0;           ///< that label's share of the segment's points
  int objects_merged = 0;                ///< objects of which it holds >= merge_fraction: > 1 is under-segmentation
};

/// The evaluation of one frame's segmentation.
struct SegmentationEvaluation {
  int true_objects = 0;               ///< counted true objects (visible with >= min_true_points)
  int found_objects = 0;              ///< segments returned as objects
  int matched_objects = 0;            ///< counted objects with IoU >= match_iou
  int over_segmented_objects = 0;     ///< counted objects that own more than one segment
  int extra_segments = 0;             ///< sum over objects of (segments - 1) where positive
  int under_segmented_segments = 0;   ///< segments merging two or more objects
  int unmatched_segments = 0;         ///< segments whose majority is not an object (table, background, robot)
  double mean_iou = 0.0;              ///< mean best IoU over counted objects
  std::vector<ObjectMatch> objects;   ///< by ascending true id
  std::vector<SegmentMatch> segments; ///< parallel to scene.objects
};

/// Evaluates `result` (from SegmentTabletop on `frame`) against `frame.labels`. Throws BadInput if the
/// frame has no labels or they do not match its size.
SegmentationEvaluation EvaluateSegmentation(const DepthFrame& frame, const SegmentationResult& result,
                                            const EvaluationConfig& config = {});

/// The evaluation as JSON (for report.json).
nlohmann::json ToJson(const SegmentationEvaluation& evaluation);

/// How well one matched object's footprint (its OrientedBox on the table: the size and yaw handed to
/// the predicates and to grasp planning) reproduces the true one.
struct FootprintError {
  ObjectId true_id;                ///< scene id of the object
  int segment = -1;                ///< index into the estimated scene's objects
  double length_error_m = 0.0;     ///< estimated minus true extent along axis 0 (the longer side)
  double width_error_m = 0.0;      ///< estimated minus true extent along axis 1 (the shorter side)
  bool yaw_defined = false;        ///< the true footprint is elongated enough for its yaw to mean something
  double yaw_error_rad = 0.0;      ///< angle between the estimated and the true axis 0, in [0, pi/2] (0 if undefined)
  double center_error_m = 0.0;     ///< horizontal distance between the box centres
};

/// Compares the footprint of every matched object of `evaluation` (segment `best_segment` of
/// `estimated`) with the object of the same id in `truth` (e.g. sim::GroundTruthTabletopScene); objects
/// not in `truth` are skipped. The yaw counts only where the true footprint's length is at least
/// `min_yaw_aspect` times its width (a square's or a cylinder's yaw is arbitrary). Throws BadInput if a
/// best segment is not an object of `estimated`.
std::vector<FootprintError> EvaluateFootprints(const SegmentationEvaluation& evaluation, const TabletopScene& estimated,
                                               const TabletopScene& truth, double min_yaw_aspect = 1.15);

}  // namespace declutter::perception
