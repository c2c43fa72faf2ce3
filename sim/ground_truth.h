#pragma once
/// @file
/// Ground truth for tests and tools: the TabletopScene that a perfect perception would return for a
/// sim::Scene, built from the objects' true shapes and poses (no segmentation error).

#include <Eigen/Geometry>

#include <vector>

#include "common/config_fields.h"
#include "perception/tabletop_scene.h"
#include "sim/scene.h"

namespace declutter::sim {

/// The fields of GroundTruthConfig (common/config_fields.h).
#define DECLUTTER_GROUND_TRUTH_CONFIG_FIELDS(FIELD)                                                                    \
  FIELD(double, point_spacing_m, 0.005, InRange(1e-4, 0.1), "grid spacing of the points sampled on the visible faces") \
  FIELD(int, cylinder_sides, 24, InRange(6, 256), "cylinders become prisms with this many sides")

/// Parameters of the ground-truth scene.
struct GroundTruthConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_GROUND_TRUTH_CONFIG_FIELDS)
};

/// The true surface mesh of `object` in B: a box's 8 corners (12 triangles) or a cylinder's
/// polygonal prism, triangles counter-clockwise seen from outside.
perception::TriangleMesh TrueObjectMesh(const SceneObject& object, int cylinder_sides);

/// The tabletop scene of `scene`: the table plane (normal +z at world.table.top_z_m), the table top's
/// outline (its 4 corners, counter-clockwise), and per object that stands over the table (centre
/// inside the table outline, top above the table): id = the scene id, hull = TrueObjectMesh, points
/// sampled on the faces that face the camera (world.camera.position_m) and are not below the table
/// (other objects do not occlude them), centroid = mean of the points, box = the oriented bounding
/// box of the hull on the table plane (axis 0 the longer horizontal extent).
perception::TabletopScene GroundTruthTabletopScene(const Scene& scene, const GroundTruthConfig& config = {});

}  // namespace declutter::sim
