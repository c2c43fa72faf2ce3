#include "sim/sim_ground_truth.h"

#include <cmath>

#include "common/error.h"
#include "sim/scene_geometry.h"

namespace declutter::sim {

SimGroundTruth::SimGroundTruth(const SimWorld* world, GroundTruthConfig config) : world_(world), config_(config) {
  DECLUTTER_THROW_UNLESS(world_ != nullptr);
  const Scene current = world_->CurrentScene();
  const GripperDimensions gripper = DefaultGripperDimensions();
  for (int i = 0; i < world_->num_objects(); ++i) {
    R_start_.push_back(world_->ObjectPose(i).linear());
    removable_.push_back(IsRemovable(current.objects[i], gripper));
  }
}

control::ObjectPlace SimGroundTruth::PlaceOf(const Eigen::Isometry3d& X_BO) const {
  const WorldSpec& w = world_->scene().world;
  const Eigen::Vector3d p = X_BO.translation();
  if (w.bin.Contains(p)) return control::ObjectPlace::kInBin;
  // On the table: above its top (and not far above: not held up in the gripper), inside its outline.
  if (w.table.Contains(p.x(), p.y()) && p.z() > w.table.top_z_m && p.z() < w.table.top_z_m + 0.40)
    return control::ObjectPlace::kOnTable;
  return control::ObjectPlace::kOffTable;
}

std::vector<control::TrueObject> SimGroundTruth::Objects() const {
  std::vector<control::TrueObject> out;
  const Scene& scene = world_->scene();
  for (int i = 0; i < world_->num_objects(); ++i) {
    control::TrueObject t;
    t.id = scene.objects[i].id;
    t.X_BO = world_->ObjectPose(i);
    t.place = PlaceOf(t.X_BO);
    const double cos_tilt = (t.X_BO.linear().col(2)).dot(R_start_[i].col(2));
    t.upright = cos_tilt > std::cos(control::kToppledTiltRad);
    t.removable = removable_[i];
    out.push_back(t);
  }
  return out;
}

perception::TabletopScene SimGroundTruth::Tabletop() const {
  Scene current = world_->CurrentScene();
  std::vector<SceneObject> on_table;
  for (const auto& o : current.objects)
    if (PlaceOf(o.X_BO()) == control::ObjectPlace::kOnTable) on_table.push_back(o);
  current.objects = on_table;
  return GroundTruthTabletopScene(current, config_);
}

double SimGroundTruth::sim_time_s() const { return world_->data()->time; }

}  // namespace declutter::sim
