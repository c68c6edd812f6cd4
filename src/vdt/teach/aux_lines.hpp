#pragma once
/// Auxiliary lines (paper section 3.5): segments on the axes of shafts and
/// holes. While a shaft is held, its lines are checked against every hole's
/// line; when they cross, the held part is snapped onto the hole's axis over a
/// few samples, then its motion is constrained to slide along the axis until
/// the operator pulls away across it.

#include <string>
#include <vector>

#include "vdt/world/scene.hpp"

namespace vdt {

/// Settings of the auxiliary-line constraint.
struct AuxLineOptions {
  bool enabled = true;                         ///< off: no object gets lines
  double length = 0.040;                       ///< auto lines reach this far beyond a face [m]
  double capture_distance = 0.003;             ///< segments this close may cross [m]
  double capture_angle = 0.17453292519943295;  ///< and directions within this angle [rad] (10 deg)
  double release_distance = 0.015;  ///< pulling this far across the axis ends the constraint [m]
  double max_axis_tilt =
      0.087266462599716474;  ///< holes tilted more from vertical get none [rad] (5 deg)
};

/// Lines of one object, in its frame O [m].
struct ObjectAuxLines {
  std::vector<Segment> segments;
  bool is_hole = false;  ///< a hole's line (else a shaft's)
};

/// The auxiliary lines of an object as the scene asks ("auto": a cylinder's
/// axis beyond its top and bottom faces, a hole's axis from its bottom to
/// `length` above its mouth; "none"; or the explicit segments).
ObjectAuxLines object_aux_lines(const SceneObject& object, const AuxLineOptions& options);

/// Messages about holes that get no constraint (axis too far from vertical).
std::vector<std::string> aux_line_warnings(const Scene& scene, const AuxLineOptions& options);

/// Closest approach of two segments: distance [m] and the parameters in [0, 1].
double segment_distance(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0,
                        const Vector3d& b1, double* s = nullptr, double* t = nullptr);

/// State of the constraint, shown by viewers.
struct AuxState {
  enum class Mode { Free, Captured, Constrained } mode = Mode::Free;
  int hole_object = -1;  ///< object index of the hole, -1 when free
  std::string hole_name;
  double axis_offset = 0;  ///< held part's axis from the hole's axis [m]
};

const char* to_string(AuxState::Mode mode);

/// The constraint's logic, independent of the arm: it turns the operator's
/// goal for the held object into the constrained goal.
class AuxLineConstraint {
 public:
  AuxLineConstraint() = default;
  AuxLineConstraint(const Scene& scene, const AuxLineOptions& options);

  /// For held object `held` (index, -1 none) at its current pose X_WO_now and
  /// the operator's goal pose X_WO_goal for it, returns the object goal to
  /// follow, updating the mode. `captured` is set when a capture happened.
  Isometry3d constrain(int held, const Isometry3d& X_WO_now, const Isometry3d& X_WO_goal,
                       const std::vector<Isometry3d>& X_WO_all, bool* captured);
  /// Back to free (the part was released or the hand unbound).
  void reset();
  const AuxState& state() const { return state_; }
  /// Lines of object i in its frame.
  const ObjectAuxLines& lines(int i) const { return lines_[i]; }

 private:
  // Axis of the hole's line in W: a point and a unit direction (upwards).
  void hole_axis(int hole, const Isometry3d& X_WH, Vector3d* point, Vector3d* dir) const;
  // The object's pose with its axis on the hole's axis, keeping its height.
  Isometry3d on_axis(int held, const Isometry3d& X_WO, const Vector3d& point,
                     const Vector3d& dir) const;

  AuxLineOptions options_;
  std::vector<ObjectAuxLines> lines_;
  std::vector<bool> usable_hole_;
  AuxState state_;
};

}  // namespace vdt
