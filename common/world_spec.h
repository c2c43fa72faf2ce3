#pragma once
/// @file
/// The laboratory around the robot (models/world.json): table, bin, camera mount, home pose.
/// All poses are in the robot base frame B (origin on the WAM's mounting face on the J1 axis, z up),
/// which is also the MuJoCo world frame.

#include <Eigen/Core>
#include <array>
#include <string>

namespace declutter {

/// The table: a box whose top face is horizontal.
struct TableSpec {
  Eigen::Vector2d center_m{0.65, 0.0};  ///< centre of the top face, x-y in B
  Eigen::Vector2d size_m{0.80, 1.00};   ///< extent along x and y of B
  double top_z_m = 0.0;                 ///< height of the top face in B
  double thickness_m = 0.04;            ///< slab thickness (legs are not modelled)
  double friction = 0.5;                ///< sliding friction of the top

  /// True if the point (x, y) lies on the top face, at least `margin_m` inside its border.
  bool Contains(double x, double y, double margin_m = 0.0) const;
};

/// The bin objects are dropped into: an open box standing on the floor beside the table.
struct BinSpec {
  Eigen::Vector2d center_m{0.02, -0.64};   ///< centre, x-y in B
  double floor_z_m = -0.30;                ///< height of the bin's inner floor in B
  Eigen::Vector2d outer_size_m{0.40, 0.40};///< outer extent along x and y of B
  double wall_height_m = 0.25;             ///< wall height above the bin floor
  double wall_thickness_m = 0.02;          ///< wall thickness
  double drop_height_m = 0.20;             ///< TCP height in B where a grasped object is released

  /// True if the point lies within the bin's walls (x-y), above the floor minus a margin and at most
  /// heap_above_rim_m above the rim: an object resting on the heap of earlier ones is in the bin.
  bool Contains(const Eigen::Vector3d& p_B) const;
  /// Height above the rim up to which Contains counts a heap as in the bin [m].
  static constexpr double heap_above_rim_m = 0.15;
  /// The k-th release point (k >= 0), as an x-y offset from the centre: the centres of the four
  /// quadrants of the inner floor in turn, so that dropped objects spread over the bin instead of
  /// piling up under its centre.
  Eigen::Vector2d DropOffset(int k) const;
};

/// The Kinect's mount: where it is and where it looks.
struct CameraMountSpec {
  Eigen::Vector3d position_m{0.65, 0.0, 1.10};  ///< optical centre in B
  Eigen::Vector3d look_at_m{0.65, 0.0, 0.0};    ///< a point on the optical axis
  Eigen::Vector3d image_up_m{1.0, 0.0, 0.0};    ///< direction in B that appears "up" in the image
};

/// Everything in models/world.json.
struct WorldSpec {
  double floor_z_m = -0.74;  ///< floor height in B
  TableSpec table;
  BinSpec bin;
  CameraMountSpec camera;
  std::array<double, 7> home_q_rad{{0.0, -1.9, 0.0, 2.9, 0.0, 0.0, 0.0}};  ///< arm pose out of the camera's view
};

/// Loads and validates a world file; throws BadInput naming the bad field.
WorldSpec LoadWorldSpec(const std::string& path);
/// The project's world, `models/world.json` under DataRoot().
WorldSpec DefaultWorldSpec();

}  // namespace declutter
