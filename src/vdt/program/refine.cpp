#include "vdt/program/refine.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "vdt/core/error.hpp"

namespace vdt {

namespace {

/// Below this chord rotation [rad] the slerp is taken as a normalised lerp.
constexpr double kSmallAngle = 1e-9;
/// Below this squared chord length [m^2] the projection parameter is the index fraction.
constexpr double kShortChord2 = 1e-24;

/// The tool poses of the waypoints in a form the scan reads fast.
struct PoseTable {
  std::vector<Vector3d> p_WT;     ///< TCP [m]
  std::vector<Quaterniond> q_WT;  ///< R_WT as a unit quaternion
};

PoseTable make_pose_table(const std::vector<Waypoint>& waypoints) {
  PoseTable t;
  t.p_WT.resize(waypoints.size());
  t.q_WT.resize(waypoints.size());
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    t.p_WT[i] = w.pose.p_WT;
    // R_WT = Rz(90 deg - J1) * Ry(-pitch) * Rx(roll), as in tool_rotation().
    t.q_WT[i] = Quaterniond(Eigen::AngleAxisd(arm_azimuth(w.q[0]), Vector3d::UnitZ())) *
                Quaterniond(Eigen::AngleAxisd(-w.pose.pitch, Vector3d::UnitY())) *
                Quaterniond(Eigen::AngleAxisd(w.pose.roll, Vector3d::UnitX()));
  }
  return t;
}

/// Scale factors that turn deviations into scores: a point is out of
/// tolerance exactly when its score exceeds 1.
struct ScoreScale {
  double pos2 = 0;  ///< 1 / tol_m^2 [1/m^2]
  double ang2 = 0;  ///< 1 / sin^2(tol_rad / 2)
};

/// The result of scanning the interior points of one chord.
struct ChordScan {
  int farthest = -1;         ///< interior point with the largest score
  double score = 0;          ///< its max(pos^2 / tol_m^2, sin^2(ang/2) / sin^2(tol_rad/2))
  double max_pos2 = 0;       ///< largest squared position deviation of an interior point [m^2]
  double max_half_sin2 = 0;  ///< largest sin^2(angle / 2) of an interior point
};

/// Measures every point strictly between a and b against the chord a-b.
/// Position: distance from the segment. Orientation: rotation angle from the
/// slerp of the chord's end rotations at the point's projection parameter u,
/// carried as sin^2(angle / 2) = 1 - <q_i, q_u>^2 so that the loop needs one
/// sincos and no inverse trigonometry. The score weighs the two so that each
/// reaches 1 exactly at its tolerance; the farthest point is the one with
/// the largest score.
ChordScan scan_chord(const PoseTable& t, int a, int b, const ScoreScale& scale) {
  ChordScan s;
  const Vector3d& pa = t.p_WT[a];
  const Vector3d d = t.p_WT[b] - pa;
  const double L2 = d.squaredNorm();
  const double inv_L2 = L2 > kShortChord2 ? 1.0 / L2 : 0.0;
  // Chord rotation on the short arc, as q(u) = cos(u theta) qa + sin(u theta) q_perp.
  const Eigen::Vector4d qa = t.q_WT[a].coeffs();
  Eigen::Vector4d qb = t.q_WT[b].coeffs();
  if (qa.dot(qb) < 0)
    qb = -qb;
  const double cos_theta = std::clamp(qa.dot(qb), -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  const bool turns = theta > kSmallAngle;
  const Eigen::Vector4d q_perp =
      turns ? Eigen::Vector4d((qb - cos_theta * qa) / std::sin(theta)) : Eigen::Vector4d::Zero();
  const double inv_span = 1.0 / (b - a);
  for (int i = a + 1; i < b; ++i) {
    // Projection parameter and squared distance from the segment.
    const Vector3d v = t.p_WT[i] - pa;
    const double u =
        L2 > kShortChord2 ? std::clamp(v.dot(d) * inv_L2, 0.0, 1.0) : (i - a) * inv_span;
    const double pos2 = (v - u * d).squaredNorm();
    // Alignment with the slerp at u.
    const Eigen::Vector4d& qi = t.q_WT[i].coeffs();
    double c;
    if (turns) {
      const double ut = u * theta;
      c = std::cos(ut) * qi.dot(qa) + std::sin(ut) * qi.dot(q_perp);
    } else {
      c = qi.dot(qa);
    }
    const double half_sin2 = std::max(0.0, 1.0 - c * c);
    s.max_pos2 = std::max(s.max_pos2, pos2);
    s.max_half_sin2 = std::max(s.max_half_sin2, half_sin2);
    const double score = std::max(pos2 * scale.pos2, half_sin2 * scale.ang2);
    if (s.farthest < 0 || score > s.score) {
      s.farthest = i;
      s.score = score;
    }
  }
  return s;
}

/// The waypoints that must stay whatever the tolerance.
std::vector<char> boundaries(const Program& p) {
  const size_t n = p.waypoints.size();
  std::vector<char> keep(n, 0);
  if (n == 0)
    return keep;
  keep.front() = keep.back() = 1;
  for (const GripperEvent& e : p.events)
    if (e.waypoint >= 0 && e.waypoint < static_cast<int>(n))
      keep[e.waypoint] = 1;
  for (size_t i = 1; i < n; ++i) {
    const Waypoint& w0 = p.waypoints[i - 1];
    const Waypoint& w1 = p.waypoints[i];
    // The opening is not a reason to keep a point: it follows from the gripper
    // events (replay closes and opens at them), and while the fingers close
    // during teaching it changes at every sample.
    if (w0.held != w1.held || w0.motion != w1.motion)
      keep[i - 1] = keep[i] = 1;
  }
  return keep;
}

}  // namespace

RefineResult refine_program(const Program& program, const RefineOptions& options,
                            const ShortcutCheck& check) {
  if (!(options.tolerance_m >= 0))
    throw InputError({"", 0, "tolerance_m"},
                     "tolerance must be >= 0, got " + std::to_string(options.tolerance_m));
  if (!(options.tolerance_rad >= 0))
    throw InputError({"", 0, "tolerance_rad"},
                     "tolerance must be >= 0, got " + std::to_string(options.tolerance_rad));
  // A zero tolerance keeps every point that deviates at all.
  ScoreScale scale;
  const double half_sin_tol = std::sin(0.5 * std::min(options.tolerance_rad, kPi));
  scale.pos2 = options.tolerance_m > 0 ? 1.0 / (options.tolerance_m * options.tolerance_m) : 1e300;
  scale.ang2 = half_sin_tol > 0 ? 1.0 / (half_sin_tol * half_sin_tol) : 1e300;

  RefineResult result;
  const int n = static_cast<int>(program.waypoints.size());
  result.points_before = n;
  std::vector<char> keep = boundaries(program);
  const PoseTable table = make_pose_table(program.waypoints);

  // RDP on each piece between consecutive boundaries, with an explicit stack.
  std::vector<std::pair<int, int>> stack;
  double max_pos2 = 0, max_half_sin2 = 0;
  int piece_start = 0;
  for (int i = 1; i < n; ++i) {
    if (!keep[i])
      continue;
    stack.emplace_back(piece_start, i);
    piece_start = i;
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      if (b - a < 2)
        continue;
      const ChordScan s = scan_chord(table, a, b, scale);
      // Split at the farthest point when it is out of tolerance or the check
      // refuses the shortcut; otherwise the chord replaces the interior points.
      if (s.score > 1 || (check && !check(program, a, b))) {
        keep[s.farthest] = 1;
        stack.emplace_back(s.farthest, b);
        stack.emplace_back(a, s.farthest);
      } else {
        max_pos2 = std::max(max_pos2, s.max_pos2);
        max_half_sin2 = std::max(max_half_sin2, s.max_half_sin2);
      }
    }
  }

  result.max_deviation_m = std::sqrt(max_pos2);
  result.max_deviation_rad = 2 * std::asin(std::min(1.0, std::sqrt(max_half_sin2)));

  // The refined program, with events remapped to the kept waypoints.
  Program& out = result.program;
  copy_program_robot(program, out);
  out.scene = program.scene;
  out.source = program.source;
  std::vector<int> new_index(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!keep[i])
      continue;
    new_index[i] = static_cast<int>(out.waypoints.size());
    out.waypoints.push_back(program.waypoints[i]);
  }
  out.events = program.events;
  for (GripperEvent& e : out.events)
    if (e.waypoint >= 0 && e.waypoint < n)
      e.waypoint = new_index[e.waypoint];
  result.points_after = static_cast<int>(out.waypoints.size());
  return result;
}

ShortcutCheck joint_range_check(const RobotModel& model) {
  const Joints lower = model.lower, upper = model.upper;
  return [lower, upper](const Program& program, int from, int to) {
    // Joint interpolation stays in the box spanned by its ends.
    for (const int k : {from, to}) {
      const Joints& q = program.waypoints[k].q;
      for (size_t j = 0; j < q.size(); ++j)
        if (q[j] < lower[j] || q[j] > upper[j])
          return false;
    }
    return true;
  };
}

}  // namespace vdt
