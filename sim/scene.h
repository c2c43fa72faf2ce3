#pragma once
/// @file
/// Scene files: the objects on the table (JSON, scenes/*.json). The table, bin and camera come from
/// models/world.json unless the scene overrides the table or bin pose.
///
/// Format (all lengths in metres, poses in the robot base frame B):
///
///     {
///       "name": "adjacent_pair",
///       "objects": [
///         {"id": 0, "shape": "box", "size_m": [0.05, 0.05, 0.05],
///          "position_m": [0.55, 0.0, 0.025], "orientation_wxyz": [1, 0, 0, 0],
///          "mass_kg": 0.2, "friction": 0.8, "rgba": [0.8, 0.2, 0.2, 1]},
///         {"id": 1, "shape": "cylinder", "radius_m": 0.03, "height_m": 0.10, ...}
///       ],
///       "table": {"center_m": [0.65, 0.0], "top_z_m": 0.0},   (optional override)
///       "bin": {"center_m": [0.02, -0.64]},                    (optional override)
///       "generator": {"seed": 1, "objects": 6}                 (optional, written by the generator)
///     }
///
/// Each object written by SceneToText also carries `"removable": true|false`, derived from its
/// geometry and the gripper (sim::IsRemovable); a file may omit it, and a value that contradicts the
/// geometry is rejected.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common/ids.h"
#include "common/world_spec.h"

namespace declutter::sim {

/// Shape of a scene object. Meshes may be added later.
enum class ShapeType { kBox, kCylinder };

/// One rigid object on the table.
struct SceneObject {
  ObjectId id;                      ///< unique, non-negative; also its label in the object-id image
  ShapeType shape = ShapeType::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.05);  ///< box: full side lengths (x, y, z of the body)
  double radius_m = 0.03;           ///< cylinder radius
  double height_m = 0.10;           ///< cylinder height (along the body z axis)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();       ///< centre of mass (geometric centre) in B
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body orientation in B
  double mass_kg = 0.2;             ///< mass
  double friction = 0.8;            ///< sliding friction coefficient
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};  ///< colour for RGB rendering

  /// Pose of the body in B.
  Eigen::Isometry3d X_BO() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = orientation.toRotationMatrix();
    X.translation() = position_m;
    return X;
  }
};

/// A scene: the objects plus the world they stand in.
struct Scene {
  std::string name;                  ///< free text
  std::vector<SceneObject> objects;
  WorldSpec world;                   ///< models/world.json with the scene's overrides applied
  nlohmann::json generator;          ///< generator parameters (seed, counts) if generated, else null
};

}  // namespace declutter::sim
