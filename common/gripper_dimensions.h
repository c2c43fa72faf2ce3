#pragma once
/// @file
/// The gripper's dimensions: one source (models/gripper.json) for the MuJoCo model and the planner.

#include <string>

namespace declutter {

/// Dimensions and physical parameters of the IRI two-finger gripper (docs/facts/thesis-implementation.md
/// §3.1). Frame G: origin at the centre of the fingertip plane (the TCP), z the approach direction
/// (from the palm to the fingertips), x the closing axis, y the finger depth.
struct GripperDimensions {
  double opening_width_m = 0.07;     ///< gap between the fingers' inner faces when open
  double closed_width_m = 0.03;      ///< gap between the fingers' inner faces when closed (nothing held)
  double finger_thickness_m = 0.03;  ///< each finger's extent along the closing axis x
  double finger_depth_m = 0.06;      ///< each finger's (and the palm's) extent along y
  double finger_length_m = 0.045;    ///< finger extent along z (the "closing region")
  double tcp_from_mount_m = 0.10;    ///< fingertip plane below the top of the palm (the WAM tool plate)
  double palm_mass_kg = 0.40;        ///< palm (and servo) mass
  double finger_mass_kg = 0.05;      ///< mass of each finger
  double finger_friction = 1.0;      ///< sliding friction coefficient of the finger pads
  double finger_torsional_friction_m = 0.02;  ///< torsional friction of the pads (MuJoCo condim 4): holds a cylinder's single contact against swinging
  double finger_kp_n_per_m = 2000.0; ///< finger position-servo stiffness
  double finger_force_limit_n = 20.0;///< finger servo force limit (grip force per finger)
  /// The arm's wrist above the tool plate, as collision checks see it (not part of the simulated
  /// gripper: the simulator builds the wrist from models/wam.urdf): a box this wide along x and y,
  /// centred on the tool axis, reaching this far above the tool plate.
  double wrist_envelope_width_m = 0.15;
  double wrist_envelope_height_m = 0.11;  ///< see wrist_envelope_width_m
  /// Clearance the open fingers physically need around an object: an object whose narrow side is
  /// at most opening_width_m minus this is held by a grasp at its perceived pose (measured with
  /// `declutter bench grasp-width`). Defines which objects are removable (sim::IsRemovable).
  double grasp_fit_clearance_m = 0.002;

  /// Palm height along z: from the top of the fingers to the tool plate.
  double palm_height_m() const { return tcp_from_mount_m - finger_length_m; }
  /// Overall width along x when open: opening plus two fingers.
  double open_outer_width_m() const { return opening_width_m + 2 * finger_thickness_m; }
  /// Overall width along x when closed.
  double closed_outer_width_m() const { return closed_width_m + 2 * finger_thickness_m; }
};

/// Loads and validates a gripper file; throws BadInput naming the bad field.
GripperDimensions LoadGripperDimensions(const std::string& path);
/// The project's gripper, `models/gripper.json` under DataRoot().
GripperDimensions DefaultGripperDimensions();

}  // namespace declutter
