#include "perception/evaluation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "common/error.h"

namespace declutter::perception {

SegmentationEvaluation EvaluateSegmentation(const DepthFrame& frame, const SegmentationResult& result,
                                            const EvaluationConfig& config) {
  ValidateConfig(config, "EvaluationConfig");
  DECLUTTER_THROW_UNLESS(!frame.labels.empty(), "the frame has no ground-truth labels");
  DECLUTTER_THROW_UNLESS(frame.labels.size() == frame.size(), frame.labels.size(), frame.size());
  DECLUTTER_THROW_UNLESS(result.object_pixels.size() == result.scene.objects.size(), result.object_pixels.size(),
                         result.scene.objects.size());
  const auto label_at = [&](int pixel) {
    DECLUTTER_THROW_UNLESS(pixel >= 0 && static_cast<std::size_t>(pixel) < frame.size(), pixel);
    return frame.labels[pixel];
  };

  // Visible points per true object.
  std::map<std::int32_t, int> true_points;
  for (int px : result.input_pixels) {
    const std::int32_t l = label_at(px);
    if (l >= 0) ++true_points[l];
  }
  // Overlaps: segment -> label -> points.
  const std::size_t num_segments = result.object_pixels.size();
  std::vector<std::map<std::int32_t, int>> overlap(num_segments);
  SegmentationEvaluation e;
  e.found_objects = static_cast<int>(num_segments);
  e.segments.resize(num_segments);
  for (std::size_t s = 0; s < num_segments; ++s) {
    for (int px : result.object_pixels[s]) ++overlap[s][label_at(px)];
    SegmentMatch& m = e.segments[s];
    m.num_points = static_cast<int>(result.object_pixels[s].size());
    for (const auto& [label, count] : overlap[s]) {
      if (count > m.majority_share * m.num_points) {  // first maximum in label order
        m.majority_label = label;
        m.majority_share = static_cast<double>(count) / std::max(1, m.num_points);
      }
      if (label >= 0 && count >= config.merge_fraction * true_points[label]) ++m.objects_merged;
    }
    if (m.majority_label < 0) ++e.unmatched_segments;
    if (m.objects_merged > 1) ++e.under_segmented_segments;
  }

  double iou_sum = 0;
  for (const auto& [label, count] : true_points) {
    ObjectMatch o;
    o.true_id = ObjectId(label);
    o.true_points = count;
    o.counted = count >= config.min_true_points;
    for (std::size_t s = 0; s < num_segments; ++s) {
      const auto it = overlap[s].find(label);
      if (it == overlap[s].end()) continue;
      const int inter = it->second;
      const double iou = static_cast<double>(inter) / (count + e.segments[s].num_points - inter);
      if (iou > o.iou) {
        o.iou = iou;
        o.best_segment = static_cast<int>(s);
        o.overlap_points = inter;
      }
      if (e.segments[s].majority_label == label && e.segments[s].majority_share > config.majority_fraction) ++o.segments;
    }
    o.matched = o.iou >= config.match_iou;
    if (o.counted) {
      ++e.true_objects;
      iou_sum += o.iou;
      if (o.matched) ++e.matched_objects;
      if (o.segments > 1) {
        ++e.over_segmented_objects;
        e.extra_segments += o.segments - 1;
      }
    }
    e.objects.push_back(o);
  }
  e.mean_iou = e.true_objects > 0 ? iou_sum / e.true_objects : 0.0;
  return e;
}

nlohmann::json ToJson(const SegmentationEvaluation& e) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectMatch& o : e.objects)
    objects.push_back({{"true_id", o.true_id.value()},
                       {"true_points", o.true_points},
                       {"counted", o.counted},
                       {"best_segment", o.best_segment},
                       {"overlap_points", o.overlap_points},
                       {"iou", o.iou},
                       {"matched", o.matched},
                       {"segments", o.segments}});
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentMatch& s : e.segments)
    segments.push_back({{"num_points", s.num_points},
                        {"majority_label", s.majority_label},
                        {"majority_share", s.majority_share},
                        {"objects_merged", s.objects_merged}});
  return {{"true_objects", e.true_objects},
          {"found_objects", e.found_objects},
          {"matched_objects", e.matched_objects},
          {"over_segmented_objects", e.over_segmented_objects},
          {"extra_segments", e.extra_segments},
          {"under_segmented_segments", e.under_segmented_segments},
          {"unmatched_segments", e.unmatched_segments},
          {"mean_iou", e.mean_iou},
          {"objects", objects},
          {"segments", segments}};
}

std::vector<FootprintError> EvaluateFootprints(const SegmentationEvaluation& evaluation, const TabletopScene& estimated,
                                               const TabletopScene& truth, double min_yaw_aspect) {
  std::map<std::int32_t, const TabletopObject*> true_by_id;
  for (const TabletopObject& o : truth.objects) true_by_id[o.id.value()] = &o;
  std::vector<FootprintError> errors;
  for (const ObjectMatch& m : evaluation.objects) {
    if (!m.counted || !m.matched) continue;
    const auto it = true_by_id.find(m.true_id.value());
    if (it == true_by_id.end()) continue;
    DECLUTTER_THROW_UNLESS(m.best_segment >= 0 && m.best_segment < static_cast<int>(estimated.objects.size()),
                           "EvaluateFootprints: best segment out of range", m.best_segment, estimated.objects.size());
    const OrientedBox& est = estimated.objects[m.best_segment].box;
    const OrientedBox& tru = it->second->box;
    FootprintError f;
    f.true_id = m.true_id;
    f.segment = m.best_segment;
    f.length_error_m = est.extents_m.x() - tru.extents_m.x();
    f.width_error_m = est.extents_m.y() - tru.extents_m.y();
    f.yaw_defined = tru.extents_m.x() >= min_yaw_aspect * tru.extents_m.y();
    if (f.yaw_defined) {
      // Both axes lie in (nearly) the same horizontal plane; an axis is a line, so the angle is mod pi.
      const double c = std::abs(est.axes_B.col(0).dot(tru.axes_B.col(0)));
      f.yaw_error_rad = std::acos(std::min(1.0, c));
    }
    const Eigen::Vector3d d = est.center_B - tru.center_B;
    f.center_error_m = (d - d.dot(tru.axes_B.col(2)) * tru.axes_B.col(2)).norm();
    errors.push_back(f);
  }
  return errors;
}

}  // namespace declutter::perception
