#pragma once
/// Turns the state of the virtual space -- table, robot, scene objects, the
/// operator's hand, auxiliary lines, grasp zone, contacts -- into a
/// render::DrawList. Pure functions: they append to (or refill) the caller's
/// list and allocate nothing beyond the list's own growth, so a viewer can
/// refill one list every frame. Lengths in metres, poses in W (docs/notation.md);
/// colours are sRGB in [0, 1]. docs/viz.md lists what is drawn and how.

#include <array>
#include <span>

#include "vdt/hand/hand_model.hpp"
#include "vdt/render/draw_list.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/world/collision.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::viz {

/// The robot's state as a viewer shows it.
enum class RobotStatus {
  Free,      ///< not bound to the operator's hand: no outline
  Bound,     ///< following the operator's palm: outlined in the Bound colour
  Rejected,  ///< the last goal was rejected (out of reach, joint limit, contact)
};

/// A state a viewer marks on a thing, whatever the thing's own colour.
enum class StateMark {
  Bound,     ///< the robot follows the operator's palm
  Rejected,  ///< the robot refused the last goal
  Held,      ///< an object held by the gripper
  Contact,   ///< parts touching (teaching) or penetrating (replay)
};

/// A state's colour: the outline's colour band (outside a near-black edge
/// band, render::RenderOptions::outline_edge) and the overlay text's colour.
struct StateColor {
  StateMark mark;
  const char* name;
  render::Rgba color;
};

/// The state colours, the one table the outlines and the window's overlays
/// read. Bright hues none of the bundled object colours has (cyan, magenta,
/// white, amber): each differs from every bundled object colour by CIE76
/// Delta E >= 20 and from the others by >= 40, and the edge band contrasts
/// with every bundled object colour by WCAG >= 3:1 (tests/viz).
inline constexpr StateColor kStateColors[] = {
    {StateMark::Bound, "bound", {0.20f, 0.90f, 1.00f, 1.0f}},
    {StateMark::Rejected, "rejected", {1.00f, 0.15f, 0.75f, 1.0f}},
    {StateMark::Held, "held", {1.00f, 1.00f, 1.00f, 1.0f}},
    {StateMark::Contact, "contact", {1.00f, 0.75f, 0.10f, 1.0f}},
};

/// The colour of `mark` (kStateColors).
render::Rgba state_color(StateMark mark);

/// What to draw and in which colours.
struct VizOptions {
  bool show_table = true;       ///< the table plane z = 0
  bool show_hand = true;        ///< the operator's 19-part hand
  bool show_aux_lines = true;   ///< shaft and hole axes
  bool show_grasp_zone = true;  ///< translucent box between the fingers
  bool show_contacts = true;    ///< outline parts in contact (StateMark::Contact)
  bool outline_state = true;    ///< outline the robot by RobotStatus and the held object
  bool tint_robot = false;      ///< also blend the moving links' colours by RobotStatus

  /// Bound / rejected tints; `a` is the blend weight in [0, 1] towards r, g, b
  /// (the drawn colour stays opaque).
  render::Rgba bound_tint{0.20f, 0.80f, 0.35f, 0.30f};
  render::Rgba rejected_tint{0.95f, 0.12f, 0.10f, 0.55f};
  render::Rgba skin{0.93f, 0.73f, 0.60f, 1.0f};           ///< operator's hand
  render::Rgba grasp_zone{0.30f, 0.95f, 0.45f, 0.28f};    ///< translucent
  render::Rgba shaft_line{1.00f, 0.85f, 0.10f, 1.0f};     ///< a shaft's axis (yellow)
  render::Rgba hole_line{0.10f, 0.85f, 0.95f, 1.0f};      ///< a hole's axis (cyan)
  render::Rgba captured_line{1.00f, 0.30f, 0.85f, 1.0f};  ///< lines of a captured pair (magenta)
  float line_width_px = 3.0f;                             ///< auxiliary lines [pixels]
  float captured_line_width_px = 5.0f;                    ///< captured auxiliary lines [pixels]
  /// Darkening of a hole's bottom disc relative to the block's colour, in [0, 1].
  float hole_bottom_shade = 0.45f;
  /// Strips across the hole that approximate its circle (each side of the hole
  /// a box per strip); >= 1.
  int hole_strips = 16;
  /// Pairs whose distance is below this are "in contact" [m] (the same rule
  /// as TeachSession::touching_pairs).
  double contact_margin = 5e-5;
  /// The table covers at least this rectangle of W [m] (the arm's reach), and
  /// every object with `table_margin` around it.
  Eigen::AlignedBox2d table_xy{Eigen::Vector2d(-1.0, -0.7), Eigen::Vector2d(1.0, 1.1)};
  double table_margin = 0.10;  ///< [m]
  /// Which auxiliary lines the static state draws (a session uses its own).
  AuxLineOptions aux;
};

/// Half-open range [begin, end) of indices into DrawList::solids.
struct SolidRange {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
};

/// Where build_draw_list put each group of solids (in this order).
struct DrawLayout {
  SolidRange robot;          ///< each component's geometry, in component order
  SolidRange objects;        ///< each object's solids, in scene order
  SolidRange operator_hand;  ///< the 19 hand parts in hand::HandPose order (or none)
  SolidRange grasp_zone;     ///< one translucent box (or none)
};

/// A state not taken from a session: a program at some time, a scene's start.
struct StaticState {
  Joints q{};                                       ///< joints [rad]
  std::array<double, 2> finger_travel{0.03, 0.03};  ///< each finger from the centre [m]
  /// One pose per scene object [m]; empty: the scene's initial poses.
  std::span<const Isometry3d> X_WO;
  const hand::HandPose* hand = nullptr;  ///< the operator's hand; none when null
  RobotStatus status = RobotStatus::Free;
  int held = -1;           ///< object index held (for aux-line capture), -1 none
  int captured_hole = -1;  ///< object whose hole captured `held`, -1 none
  /// Pairs in contact, as CollisionWorld body indices (robot components, then
  /// objects; b may be kTable, which is not outlined).
  std::span<const ContactPair> contacts;
};

/// Number of solids add_object draws for `object` (box, cylinder and sphere
/// 1; a compound one per part; a mesh none, it goes to the list's meshes
/// (DrawList::meshes, in its own frame at its pose) and is not outlined; a block with a hole 4 + 2 * hole_strips,
/// or 3 + 2 * hole_strips when the hole goes through).
int object_solid_count(const SceneObject& object, const VizOptions& options);

/// The table plane: z = 0 covering options.table_xy and every object at
/// X_WO (one pose per object) with options.table_margin around it.
render::TablePlane table_plane(const std::vector<SceneObject>& objects,
                               std::span<const Isometry3d> X_WO, const VizOptions& options);

/// Appends every component's geometry with its colour, posed by `frames`
/// (from forward_kinematics). Moving links are outlined in the status's
/// colour (Bound, Rejected) when options.outline_state, and blended towards
/// the status tint when options.tint_robot; the base fixed to the world keeps
/// its colour and has no outline.
void add_robot(const RobotModel& robot, const RobotFrames& frames, RobotStatus status,
               const VizOptions& options, render::DrawList& list);

/// Appends object `object` at pose X_WO (bottom-face centre, see scene.hpp):
/// a sphere, a compound's parts, a mesh (DrawList::meshes, sharing the
/// object's triangles).
/// A block with a hole is its floor, two full-width slabs and per strip a box
/// each side of the hole, so that the hole is open from above, plus a darker
/// disc at the hole's bottom.
void add_object(const SceneObject& object, const Isometry3d& X_WO, const VizOptions& options,
                render::DrawList& list);

/// Appends the operator's hand: 19 boxes in skin colour.
void add_hand(const hand::HandPose& hand, const VizOptions& options, render::DrawList& list);

/// Appends the auxiliary lines of `object` at X_WO as `aux` chooses them (the
/// segments of object_aux_lines(object, aux)): yellow for a shaft, cyan for a
/// hole, or the captured colour and width when `captured`.
void add_aux_lines(const SceneObject& object, const Isometry3d& X_WO, const AuxLineOptions& aux,
                   bool captured, const VizOptions& options, render::DrawList& list);

/// Appends the grasp zone (paper section 3.3): the box between the fingers,
/// from the fingertips back along the finger length, across the two finger
/// travels [m], the fingers' height thick; posed with T from `frames`.
void add_grasp_zone(const RobotModel& robot, const RobotFrames& frames,
                    const std::array<double, 2>& finger_travel, const VizOptions& options,
                    render::DrawList& list);

/// Refills `list` with a teaching session's present state: table, robot
/// (tinted Bound when bound, Rejected when the last sample's goal was
/// rejected), objects at their current poses, the hand (once a sample came), the session's
/// auxiliary lines (captured pair highlighted), the grasp zone and the parts
/// in contact outlined.
DrawLayout build_draw_list(const TeachSession& session, const VizOptions& options,
                           render::DrawList& list);

/// Refills `list` with a static state of `robot` in `scene`. `frames` is a
/// workspace, sized here on first use, then filled by forward_kinematics.
DrawLayout build_draw_list(const RobotModel& robot, const Scene& scene, const StaticState& state,
                           const VizOptions& options, RobotFrames& frames, render::DrawList& list);

}  // namespace vdt::viz
