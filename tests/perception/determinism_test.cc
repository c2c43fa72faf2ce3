// Segmentation is a function of the frame alone (issue 16): the same frame segmented twice in one
// process, with different heap histories in between, gives identical results; and the canonical
// LCCP (perception/lccp.h) forms exactly PCL's segments where PCL's order cannot matter.

#include <catch2/catch.hpp>

#include <pcl/segmentation/lccp_segmentation.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "common/rng.h"
#include "common/world_spec.h"
#include "perception/cloud.h"
#include "perception/lccp.h"
#include "perception/tabletop.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::perception;

namespace {

DepthFrame RenderGenerated(int objects, std::uint64_t seed) {
  sim::GeneratorConfig gen;
  gen.num_objects = objects;
  const sim::GeneratorResult g = sim::GenerateScene(gen, seed, DefaultWorldSpec());
  sim::SimWorld world(g.scene);
  world.Forward();
  sim::SyntheticKinect sensor(world.model(), sim::KinectConfig{}, seed);
  return sensor.Capture(world.data());
}

/// Allocates and frees blocks of `rounds` pseudo-random sizes in a pseudo-random order, keeping
/// every third one alive in `keep`, so that later allocations land at other addresses.
void ChurnHeap(std::uint64_t seed, int rounds, std::vector<std::unique_ptr<char[]>>* keep) {
  Rng rng(seed);
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < rounds; ++i) {
    const std::size_t size = 8 + static_cast<std::size_t>(rng.Uniform(0.0, 1.0) * (i % 7 == 0 ? 200000 : 600));
    blocks.emplace_back(new char[size]);
    blocks.back()[0] = static_cast<char>(i);
    if (rng.Uniform(0.0, 1.0) < 0.4 && !blocks.empty()) blocks.erase(blocks.begin() + static_cast<long>(rng.Uniform(0.0, 1.0) * (blocks.size() - 1)));
  }
  for (std::size_t i = 0; i < blocks.size(); i += 3) keep->push_back(std::move(blocks[i]));
}

void RequireSame(const SegmentationResult& a, const SegmentationResult& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.num_supervoxels == b.num_supervoxels);
  CHECK(a.num_lccp_segments == b.num_lccp_segments);
  CHECK(a.num_merged_fragments == b.num_merged_fragments);
  CHECK(a.num_split_segments == b.num_split_segments);
  REQUIRE(a.object_pixels.size() == b.object_pixels.size());
  for (std::size_t i = 0; i < a.object_pixels.size(); ++i) CHECK(a.object_pixels[i] == b.object_pixels[i]);
  REQUIRE(a.scene.objects.size() == b.scene.objects.size());
  for (std::size_t i = 0; i < a.scene.objects.size(); ++i) {
    CHECK(a.scene.objects[i].points_B.size() == b.scene.objects[i].points_B.size());
    CHECK(a.scene.objects[i].centroid_B == b.scene.objects[i].centroid_B);  // bit-identical
  }
  REQUIRE(a.dropped.size() == b.dropped.size());
  for (std::size_t i = 0; i < a.dropped.size(); ++i) CHECK(a.dropped[i].pixels == b.dropped[i].pixels);
}

}  // namespace

TEST_CASE("the same frame segments identically after different heap histories", "[perception][determinism]") {
  for (std::uint64_t seed : {3, 11}) {
    INFO("scene seed " << seed);
    const DepthFrame frame = RenderGenerated(8, seed);
    const SegmentationResult first = SegmentTabletop(frame, SegmentationConfig{});
    REQUIRE(first.status == PerceptionStatus::kOk);
    REQUIRE(first.scene.objects.size() >= 3);
    std::vector<std::unique_ptr<char[]>> keep;
    for (std::uint64_t churn : {1, 2, 3}) {
      ChurnHeap(seed * 100 + churn, 2000 * static_cast<int>(churn), &keep);
      RequireSame(first, SegmentTabletop(frame, SegmentationConfig{}));
    }
  }
}

TEST_CASE("canonical LCCP forms PCL's segments where PCL's order cannot matter", "[perception][determinism]") {
  // Without the small-segment merge PCL's LCCP segments are the connected components of the valid
  // (convex) edges, whatever order its graph keeps: ours must be the same partition.
  const DepthFrame frame = RenderGenerated(6, 5);
  pcl::PointCloud<pcl::PointXYZRGBA>::Ptr all(new pcl::PointCloud<pcl::PointXYZRGBA>), above(new pcl::PointCloud<pcl::PointXYZRGBA>);
  CloudOptions options;
  options.organized = false;
  ToPointCloud(frame, options, all.get());
  for (const auto& p : all->points)
    if (p.z > 0.004 && p.z < 0.5) above->push_back(p);  // the table top is z = 0 in B
  REQUIRE(above->size() > 1000);
  const SegmentationConfig c;
  pcl::SupervoxelClustering<pcl::PointXYZRGBA> vccs(static_cast<float>(c.voxel_resolution_m), static_cast<float>(c.seed_resolution_m));
  vccs.setUseSingleCameraTransform(false);
  vccs.setColorImportance(static_cast<float>(c.color_importance));
  vccs.setSpatialImportance(static_cast<float>(c.spatial_importance));
  vccs.setNormalImportance(static_cast<float>(c.normal_importance));
  vccs.setInputCloud(above);
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> supervoxels;
  vccs.extract(supervoxels);
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  vccs.getSupervoxelAdjacency(adjacency);
  REQUIRE(supervoxels.size() > 20);

  for (unsigned k : {0u, 1u}) {
    INFO("k = " << k);
    LccpParams ours = LccpParamsFrom(c);
    ours.k_factor = k;
    ours.min_segment_size = 0;
    const std::map<std::uint32_t, std::uint32_t> mine = LccpSegment(supervoxels, adjacency, ours);

    pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
    lccp.setConcavityToleranceThreshold(ours.concavity_tolerance_deg);
    lccp.setSanityCheck(ours.sanity_check);
    lccp.setSmoothnessCheck(ours.smoothness_check, ours.voxel_resolution_m, ours.seed_resolution_m, ours.smoothness_threshold);
    lccp.setKFactor(k);
    lccp.setMinSegmentSize(0);
    lccp.setInputSupervoxels(supervoxels, adjacency);
    lccp.segment();
    std::map<std::uint32_t, std::uint32_t> theirs;
    lccp.getSupervoxelToSegmentMap(theirs);

    auto partition = [](const std::map<std::uint32_t, std::uint32_t>& seg_of) {
      std::map<std::uint32_t, std::set<std::uint32_t>> groups;
      for (const auto& [sv, seg] : seg_of) groups[seg].insert(sv);
      std::set<std::set<std::uint32_t>> p;
      for (auto& [seg, members] : groups) p.insert(members);
      return p;
    };
    REQUIRE(mine.size() == supervoxels.size());
    const auto a = partition(mine), b = partition(theirs);
    CHECK(a.size() == b.size());
    CHECK(a == b);
    CHECK(a.size() > 3);
    // Segments are numbered 1, 2, ... by their lowest supervoxel label.
    std::uint32_t expected = 1;
    std::set<std::uint32_t> seen;
    for (const auto& [sv, seg] : mine)
      if (seen.insert(seg).second) CHECK(seg == expected++);
  }
}

