// EvaluateSegmentation on hand-made label images and segments.

#include <catch2/catch.hpp>

#include "common/error.h"
#include "perception/evaluation.h"

using namespace declutter;
using namespace declutter::perception;

namespace {

/// A 20 x 1 frame with the given labels; every pixel is an input point.
DepthFrame LabelFrame(const std::vector<std::int32_t>& labels) {
  DepthFrame f;
  f.intrinsics.width = static_cast<int>(labels.size());
  f.intrinsics.height = 1;
  f.depth_m.assign(labels.size(), 1.0f);
  f.labels = labels;
  return f;
}

SegmentationResult Segments(std::size_t num_pixels, const std::vector<std::vector<int>>& segments) {
  SegmentationResult r;
  for (std::size_t i = 0; i < num_pixels; ++i) r.input_pixels.push_back(static_cast<int>(i));
  r.object_pixels = segments;
  r.scene.objects.resize(segments.size());
  return r;
}

}  // namespace

TEST_CASE("Evaluation: IoU, over- and under-segmentation, unmatched segments", "[perception]") {
  // Object 0: pixels 0-9; object 1: pixels 10-13; object 2: 14-15; table: 16-19.
  std::vector<std::int32_t> labels(20, kLabelTable);
  for (int i = 0; i < 10; ++i) labels[i] = 0;
  for (int i = 10; i < 14; ++i) labels[i] = 1;
  labels[14] = labels[15] = 2;
  const DepthFrame f = LabelFrame(labels);

  SECTION("perfect segmentation") {
    const auto e = EvaluateSegmentation(f, Segments(20, {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {10, 11, 12, 13}, {14, 15}}));
    CHECK(e.true_objects == 3);
    CHECK(e.found_objects == 3);
    CHECK(e.matched_objects == 3);
    CHECK(e.mean_iou == Approx(1.0));
    CHECK(e.over_segmented_objects == 0);
    CHECK(e.under_segmented_segments == 0);
    CHECK(e.unmatched_segments == 0);
  }
  SECTION("object 0 split in two, objects 1 and 2 merged, a table segment") {
    const auto e =
        EvaluateSegmentation(f, Segments(20, {{0, 1, 2, 3, 4, 5}, {6, 7, 8, 9}, {10, 11, 12, 13, 14, 15}, {16, 17, 18}}));
    REQUIRE(e.objects.size() == 3);
    CHECK(e.objects[0].iou == Approx(0.6));
    CHECK(e.objects[0].best_segment == 0);
    CHECK(e.objects[0].segments == 2);
    CHECK_FALSE(e.objects[0].matched);
    CHECK(e.objects[1].iou == Approx(4.0 / 6.0));
    CHECK(e.objects[2].iou == Approx(2.0 / 6.0));
    CHECK(e.matched_objects == 0);
    CHECK(e.over_segmented_objects == 1);
    CHECK(e.extra_segments == 1);
    CHECK(e.under_segmented_segments == 1);
    CHECK(e.segments[2].objects_merged == 2);
    CHECK(e.unmatched_segments == 1);
    CHECK(e.segments[3].majority_label == kLabelTable);
  }
  SECTION("a missed object counts as unmatched truth") {
    const auto e = EvaluateSegmentation(f, Segments(20, {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16}}));
    CHECK(e.true_objects == 3);
    CHECK(e.matched_objects == 1);
    CHECK(e.objects[0].iou == Approx(10.0 / 11.0));
    CHECK(e.objects[1].best_segment == -1);
    CHECK(e.objects[1].iou == 0.0);
  }
  SECTION("a frame without labels is bad input") {
    DepthFrame g = f;
    g.labels.clear();
    CHECK_THROWS_AS(EvaluateSegmentation(g, Segments(20, {})), BadInput);
  }
}
