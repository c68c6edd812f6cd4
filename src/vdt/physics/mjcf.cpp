#include "vdt/physics/mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "vdt/core/units.hpp"
#include "vdt/world/collision.hpp"

namespace vdt::physics::internal {

namespace {

// Contact groups: parts (and the table) collide with parts and the table;
// robot geoms collide with parts only (not with the table or each other,
// as in world's rules: the joint ranges keep the links apart).
constexpr int kPartType = 1, kPartAffinity = 3, kTableAffinity = 1;
// A cylinder's rim spheres (see kRimSpheres) collide as parts do, but not with
// the wedges around a hole (their own bit): the wedges' bounding spheres are
// large, so in a hole every sphere would be tested against every wedge each
// step, several times the cost of the rest of the cell; the hole's floor (a
// box), the jaws and the table keep them.
constexpr int kRimType = 8, kWedgeType = 4;
constexpr int kRobotType = 2, kRobotAffinity = 0;
// The jaws' pads (see kJawPads) have their own bit, which only the shapes
// MuJoCo collides with a flat jaw at one point accept: cylinders and meshes
// (by their convex hull). A box already gets the face-to-face patch, and a
// ball touches at a point.
constexpr int kPadType = 16;
// Contacts of the arm and the jaws resist twisting too (torsional friction,
// MuJoCo's condim 4): a convex primitive touches a jaw at one point, about
// which a held cylinder or sphere would otherwise swing freely.
constexpr int kRobotContactDim = 4;
// A sphere's contacts resist rolling too (condim 6, MuJoCo's default rolling
// friction 0.1 mm), or a ball nudged by the opening jaws would roll forever.
constexpr const char* kRollingContactDim = "condim=\"6\" ";
// Contact softness: a time constant of 6 ms (critically damped) and a hard
// impedance, so a 20 g part squeezed with 10 N sinks by a fraction of a
// millimetre (MuJoCo's default 20 ms lets the jaws pass through it). 6 ms
// is three steps at the default 2 ms: at MuJoCo's floor of two steps
// (4 ms) a part held against a fixture rattles and experiment 2's pole lands
// 0.64 mm off its goal, while from three steps on (and at 1 ms steps with
// 4 ms) the results agree within 0.03 mm (docs/physics.md, "Checked cases").
constexpr const char* kContactSolref = "0.006 1";
// The jaws' coupling (an equality): MuJoCo's floor of two steps at 2 ms, as
// stiff as the step allows, for the rigid linkage of the real hand.
constexpr const char* kJawCouplingSolref = "0.004 1";
// The arm's and jaws' own contacts keep that floor too, and outweigh the
// part's in MuJoCo's mixing (solmix), so a part gripped by the jaws is held
// as stiffly as before: with 6 ms there, a 350 g cube (within GP's 480 g
// hold) slips 1.4 mm in the jaws at SP 5 (measured), where it holds at 4 ms.
constexpr const char* kRobotContactSolref = "0.004 1";
constexpr const char* kRobotContactSolmix = "1000";
constexpr const char* kContactSolimp = "0.99 0.999 0.0005";
// MuJoCo's default torsional and rolling friction, kept with the Coulomb value.
constexpr const char* kSpinRollFriction = " 0.005 0.0001";
// Friction's impedance over the normal's: MuJoCo's recipe for grasping
// (elliptic cones, impratio 10), so a held part does not creep in the jaws.
constexpr double kImpedanceRatio = 10.0;
// Iterations of MuJoCo's no-slip pass, which removes the creep that soft
// friction leaves under a sustained load (a part held for seconds).
constexpr int kNoSlipIterations = 10;
// A cylinder's contact patch. MuJoCo 2.2's collider gives a cylinder
// touching a box, a mesh or another cylinder one contact point (its convex
// collision, libccd; only the table's plane gets several), so a cylinder
// standing on a block's floor rocks on that one point and spins freely, and
// one held by flat jaws pivots about the point. Each rim therefore carries a
// ring of small massless spheres inscribed in the cylinder (tangent to its
// face and its side), which give a face or a side resting on something flat
// several contacts across it, as the real part has, without changing its
// shape: every sphere lies inside the cylinder.
constexpr int kRimSpheres = 6;
// Their radius [m]: 1 mm, or a quarter of the cylinder's radius or half
// length if that is smaller.
constexpr double kRimSphereRadius = 0.001;
// A mesh's contact patch, for the same reason: MuJoCo 2.2 collides a mesh
// (its convex hull, libccd) with anything but the table at one point, so a
// mesh part set down on a fixed part lands on one point, rocks and digs a
// corner in (0.55 mm, seen in the differential test), and so does a box
// part set down on a mesh. Each mesh, and each movable box, therefore
// carries a small massless sphere inside each of its eight corners (a
// mesh's: the vertices farthest along the diagonals, +-x +-y +-z, each
// sphere moved inwards until it is tangent to the faces at that vertex).
constexpr int kCornerSpheres = 8;
// Their radius [m]: 1 mm, or a quarter of the mesh's smallest half extent.
constexpr double kCornerSphereRadius = 0.001;
// Half size of the table plane [m]: 2 m square, beyond the arm's reach.
constexpr double kTableHalfSize = 2.0;
// Gravity [m/s^2].
constexpr double kGravity = 9.80665;
// Contact and constraint buffers, sized to the scene: MuJoCo 2.2 allocates
// them once and zeroes its dense constraint matrix (rows^2 doubles) per run,
// which for a few parts cost more than their simulation. Contacts per
// movable part (a box on a box takes 8, a cylinder on a floor 7, held in
// the jaws a few more) and for the hand, its jaws and the table.
constexpr int kContactsPerPart = 40, kRobotContacts = 80;
// Rows per contact: its dimension (3, 4 for the jaws', 6 for a ball's).
constexpr int kRowsPerContact = 4;
// At most 500 contacts and 1500 rows (18 MB); more raise MuJoCo's
// "too many contacts" warning, which simulate() turns into an error.
constexpr int kMaxContacts = 500, kMaxConstraintRows = 1500;

// The contact buffer for `scene`.
int contact_buffer(const Scene& scene) {
  const auto movable = std::count_if(scene.objects.begin(), scene.objects.end(),
                                     [](const SceneObject& o) { return o.movable; });
  return std::min(kMaxContacts, kRobotContacts + kContactsPerPart * static_cast<int>(movable));
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string vec(const Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// pos="..." quat="w x y z" of a pose.
std::string pose_attributes(const Isometry3d& X) {
  const Quaterniond q(X.linear());
  return "pos=\"" + vec(X.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " +
         num(q.y()) + " " + num(q.z()) + "\"";
}

std::string friction_attribute(double mu) {
  return "friction=\"" + num(mu) + kSpinRollFriction + "\"";
}

std::string robot_solver_attributes() {
  return std::string(" solref=\"") + kRobotContactSolref + "\" solmix=\"" + kRobotContactSolmix +
         "\"";
}

// One geom of a robot component, in the component frame.
void write_component_geom(std::ostringstream& out, const Geometry& g, const std::string& name,
                          double friction) {
  out << "      <geom name=\"" << escape_xml(name) << "\" " << pose_attributes(g.X_LG);
  switch (g.shape) {
    case Geometry::Shape::Cylinder:
      out << " type=\"cylinder\" size=\"" << num(g.radius) << " " << num(0.5 * g.length) << "\"";
      break;
    case Geometry::Shape::Sphere:
      out << " type=\"sphere\" size=\"" << num(g.radius) << "\"";
      break;
    case Geometry::Shape::Mesh:
      // Its asset, named as the geom (write_robot_mesh_assets).
      out << " type=\"mesh\" mesh=\"" << escape_xml(name) << "\"";
      break;
    case Geometry::Shape::Box:
      out << " type=\"box\" size=\"" << vec(0.5 * g.size) << "\"";
      break;
  }
  out << " contype=\"" << kRobotType << "\" conaffinity=\"" << kRobotAffinity << "\" condim=\""
      << kRobotContactDim << "\" " << friction_attribute(friction) << robot_solver_attributes()
      << "/>\n";
}

void write_component_geoms(std::ostringstream& out, const Component& c, double friction) {
  for (size_t k = 0; k < c.geometry.size(); ++k)
    write_component_geom(out, c.geometry[k], robot_body_name(c.name) + "/" + std::to_string(k),
                         friction);
}

// A robot link's meshes (any arm's URDF) as assets named as their geoms
// (MuJoCo collides with each one's convex hull).
void write_robot_mesh_assets(std::ostringstream& out, const RobotModel& robot) {
  for (const Component& c : robot.components)
    for (size_t k = 0; k < c.geometry.size(); ++k) {
      const Geometry& g = c.geometry[k];
      if (g.shape != Geometry::Shape::Mesh)
        continue;
      const std::shared_ptr<const TriangleMesh> mesh = component_mesh(c, g);
      out << "    <mesh name=\""
          << escape_xml(robot_body_name(c.name) + "/" + std::to_string(k)) << "\" vertex=\"";
      for (const Vector3d& v : mesh->vertices_O)
        out << vec(v) << " ";
      out << "\" face=\"";
      for (const Eigen::Vector3i& t : mesh->triangles)
        out << t[0] << " " << t[1] << " " << t[2] << " ";
      out << "\"/>\n";
    }
}

// Whether shape `s` of object `o` goes to MuJoCo as a mesh of its corners
// rather than as a box: a movable box. MuJoCo 2.2's box-box collider reports
// phantom contacts a box deep for a box resting face to face on another
// (google-deepmind/mujoco#3476, "dist = -box_width"), which throw the part
// off (differential seed 254: a 22 mm box set on a fixed box, thrown 32 mm
// up as the jaws opened, sank 1.1 mm into it on landing). Its twin, a
// massless mesh of its corners, meets parts, fixtures and the table by the
// convex collider instead, with the corner spheres for its patch; the box
// itself meets only the jaws and the hand (whose flat faces hold it by
// the box collider's face-to-face patch, as before).
bool box_as_mesh(const SceneObject& o, const CollisionShape& s) {
  return o.movable && s.kind == CollisionShape::Kind::Box;
}

// A box shape's mesh asset: its eight corners in G.
void write_box_mesh(std::ostringstream& out, const std::string& name, const CollisionShape& s) {
  out << "    <mesh name=\"" << escape_xml(name) << "\" vertex=\"";
  for (int k = 0; k < 8; ++k)
    out << vec(Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1).cwiseProduct(s.half_G))
        << " ";
  out << "\"/>\n";
}

// The mesh assets: the objects' convex pieces (a block's wedges) by their
// vertices, a mesh object by its triangles (MuJoCo collides with its convex
// hull and takes its volume and inertia from the triangles).
void write_assets(std::ostringstream& out, const Scene& scene, const RobotModel& robot) {
  out << "  <asset>\n";
  write_robot_mesh_assets(out, robot);
  for (const SceneObject& o : scene.objects) {
    const std::vector<CollisionShape> shapes = object_shapes(o);
    for (size_t k = 0; k < shapes.size(); ++k) {
      const CollisionShape& s = shapes[k];
      if (box_as_mesh(o, s)) {
        write_box_mesh(out, object_body_name(o.name) + "/" + std::to_string(k), s);
        continue;
      }
      if (s.kind != CollisionShape::Kind::Convex && s.kind != CollisionShape::Kind::Mesh)
        continue;
      out << "    <mesh name=\"" << escape_xml(object_body_name(o.name) + "/" + std::to_string(k))
          << "\" vertex=\"";
      // A mesh's vertices are its triangles' (make_mesh keeps them there,
      // not in vertices_G, which holds a convex piece's).
      const std::vector<Vector3d>& vertices = s.mesh ? s.mesh->vertices_O : s.vertices_G;
      for (const Vector3d& v : vertices)
        out << vec(v) << " ";
      out << "\"";
      if (s.kind == CollisionShape::Kind::Mesh && o.mesh) {
        out << " face=\"";
        for (const Eigen::Vector3i& t : o.mesh->triangles)
          out << t[0] << " " << t[1] << " " << t[2] << " ";
        out << "\"";
      }
      out << "/>\n";
    }
  }
  out << "  </asset>\n";
}

// An object's density for MuJoCo [kg/m^3]: its mass (given, or density times
// volume) over its volume, so the body weighs what the scene says.
double object_density(const SceneObject& o) {
  const double volume = o.volume();
  return volume > 0 && o.mass > 0 ? o.mass / volume : o.density;
}

// One of an object's massless contact spheres (rim or corner) at p_O.
void write_contact_sphere(std::ostringstream& out, const SceneObject& o, const std::string& name,
                          const Vector3d& p_O, double r) {
  out << "      <geom name=\"" << name << "\" pos=\"" << vec(p_O) << "\" type=\"sphere\" size=\""
      << num(r) << "\" density=\"0\" contype=\"" << kRimType << "\" conaffinity=\""
      << kPartAffinity << "\" " << friction_attribute(o.friction) << " rgba=\"" << vec(o.color)
      << " 1\"/>\n";
}

// The rings of rim spheres of a cylinder geom (see kRimSpheres), in O.
void write_rim_spheres(std::ostringstream& out, const SceneObject& o, const CollisionShape& s,
                       const std::string& name) {
  const double radius = s.half_G.x(), half_length = s.half_G.z();
  const double r = std::min({kRimSphereRadius, 0.25 * radius, 0.25 * half_length});
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < kRimSpheres; ++k) {
      const double a = 2 * kPi * k / kRimSpheres;
      const Vector3d p_G((radius - r) * std::cos(a), (radius - r) * std::sin(a),
                         (end ? 1 : -1) * (half_length - r));
      write_contact_sphere(out, o, name + "/rim" + std::to_string(end * kRimSpheres + k),
                           s.X_BG * p_G, r);
    }
}

// Where the corner sphere of radius r at vertex v of `mesh` goes (in O):
// from v towards the centroid c until it lies inside every face at v
// (a face with normal n, through v, holds the centre at v + t u when
// t (-n.u) >= r), at most halfway to c.
Vector3d corner_sphere_centre(const TriangleMesh& mesh, int v, const Vector3d& c, double r) {
  const Vector3d& p = mesh.vertices_O[v];
  const Vector3d u = (c - p).normalized();
  double t = r;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    if (f[0] != v && f[1] != v && f[2] != v)
      continue;
    const Vector3d& a = mesh.vertices_O[f[0]];
    const Vector3d n = (mesh.vertices_O[f[1]] - a).cross(mesh.vertices_O[f[2]] - a).normalized();
    const double inward = -n.dot(u);
    if (inward > 1e-9)
      t = std::max(t, r / inward);
  }
  return p + std::min(t, 0.5 * (c - p).norm()) * u;
}

// The corner spheres of a mesh object (see kCornerSpheres), in O.
void write_corner_spheres(std::ostringstream& out, const SceneObject& o, const std::string& name) {
  const TriangleMesh& mesh = *o.mesh;
  Vector3d lo = mesh.vertices_O.front(), hi = lo, c = Vector3d::Zero();
  for (const Vector3d& p : mesh.vertices_O) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    c += p;
  }
  c /= static_cast<double>(mesh.vertices_O.size());
  const double r = std::min(kCornerSphereRadius, 0.25 * 0.5 * (hi - lo).minCoeff());
  for (int k = 0; k < kCornerSpheres; ++k) {
    // The vertex farthest along this corner's diagonal.
    const Vector3d d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    int best = 0;
    for (size_t v = 1; v < mesh.vertices_O.size(); ++v)
      if (mesh.vertices_O[v].dot(d) > mesh.vertices_O[best].dot(d))
        best = static_cast<int>(v);
    write_contact_sphere(out, o, name + "/corner" + std::to_string(k),
                         corner_sphere_centre(mesh, best, c, r), r);
  }
}

// The corner spheres of a box geom (see kCornerSpheres), in O: in each
// corner, tangent to its three faces.
void write_box_corner_spheres(std::ostringstream& out, const SceneObject& o,
                              const CollisionShape& s, const std::string& name) {
  const double r = std::min(kCornerSphereRadius, 0.25 * s.half_G.minCoeff());
  for (int k = 0; k < kCornerSpheres; ++k) {
    const Vector3d d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    const Vector3d p_G = d.cwiseProduct(s.half_G - Vector3d::Constant(r));
    write_contact_sphere(out, o, name + "/corner" + std::to_string(k), s.X_BG * p_G, r);
  }
}

// An object's geoms: its convex shapes in O, with its density and friction.
void write_object_geoms(std::ostringstream& out, const SceneObject& o) {
  const std::vector<CollisionShape> shapes = object_shapes(o);
  for (size_t k = 0; k < shapes.size(); ++k) {
    const CollisionShape& s = shapes[k];
    const std::string name = escape_xml(object_body_name(o.name) + "/" + std::to_string(k));
    out << "      <geom name=\"" << name << "\" " << pose_attributes(s.X_BG);
    if (s.kind == CollisionShape::Kind::Box)
      out << " type=\"box\" size=\"" << vec(s.half_G) << "\"";
    else if (s.kind == CollisionShape::Kind::Cylinder)
      out << " type=\"cylinder\" size=\"" << num(s.half_G.x()) << " " << num(s.half_G.z()) << "\"";
    else if (s.kind == CollisionShape::Kind::Sphere)
      out << " type=\"sphere\" size=\"" << num(s.half_G.x()) << "\"";
    else
      out << " type=\"mesh\" mesh=\"" << name << "\"";
    const bool wedge = s.kind == CollisionShape::Kind::Convex;
    const bool padded =
        s.kind == CollisionShape::Kind::Cylinder || s.kind == CollisionShape::Kind::Mesh;
    // A movable box touches the jaws as a box and everything else as its
    // mesh twin (box_as_mesh), which weighs nothing.
    const bool twin = box_as_mesh(o, s);
    out << " density=\"" << num(object_density(o)) << "\" contype=\""
        << (twin ? 0 : wedge ? kWedgeType : kPartType) << "\" conaffinity=\""
        << (twin ? kRobotType : padded ? kPartAffinity | kPadType : kPartAffinity) << "\" "
        << (s.kind == CollisionShape::Kind::Sphere ? kRollingContactDim : "")
        << friction_attribute(o.friction) << " rgba=\"" << vec(o.color) << " 1\"/>\n";
    if (twin)
      out << "      <geom name=\"" << name << "/twin\" " << pose_attributes(s.X_BG)
          << " type=\"mesh\" mesh=\"" << name << "\" density=\"0\" contype=\"" << kPartType
          << "\" conaffinity=\"" << kTableAffinity << "\" " << friction_attribute(o.friction)
          << " rgba=\"" << vec(o.color) << " 1\"/>\n";
    if (s.kind == CollisionShape::Kind::Cylinder)
      write_rim_spheres(out, o, s, name);
    if (s.kind == CollisionShape::Kind::Mesh && o.mesh && !o.mesh->vertices_O.empty())
      write_corner_spheres(out, o, name);
    if (twin)
      write_box_corner_spheres(out, o, s, name);
  }
}

void write_objects(std::ostringstream& out, const Scene& scene) {
  for (const SceneObject& o : scene.objects) {
    out << "    <body name=\"" << escape_xml(object_body_name(o.name)) << "\" "
        << pose_attributes(o.X_WO) << ">\n";
    if (o.movable)
      out << "      <freejoint name=\"" << escape_xml(object_body_name(o.name)) << "\"/>\n";
    write_object_geoms(out, o);
    out << "    </body>\n";
  }
}

// A jaw's gripping face as a row of capsules (pads): MuJoCo 2.2 gives a
// flat jaw touching a cylinder's side one contact point, so a cylinder held
// by two jaws hung on two points and could swing about the line through
// them, creeping in the jaws during a fast move. Capsules lying in the face
// across the finger's width, inside the finger box and tangent to its face,
// give that line contact one point per pad it spans; a flat part's
// contacts are unchanged, the face is where it was.
constexpr int kJawPads = 9;
// Their radius [m]: 2 mm, or half the finger's thickness if smaller.
constexpr double kJawPadRadius = 0.002;

void write_jaw_pads(std::ostringstream& out, const Component& c, double friction) {
  for (size_t k = 0; k < c.geometry.size(); ++k) {
    const Geometry& g = c.geometry[k];
    if (g.shape != Geometry::Shape::Box)
      continue;
    // In the box frame G: the closing direction a (the face looks along -a),
    // the face's long axis (pads spread along it) and its short one (each
    // pad's axis).
    const Vector3d a = g.X_LG.linear().transpose() * c.axis.normalized();
    int normal = 0;
    a.cwiseAbs().maxCoeff(&normal);
    const Vector3d half = 0.5 * g.size;
    const int i1 = (normal + 1) % 3, i2 = (normal + 2) % 3;
    const int along = half[i1] >= half[i2] ? i1 : i2, across = along == i1 ? i2 : i1;
    const double r = std::min(kJawPadRadius, half[normal]);
    for (int p = 0; p < kJawPads; ++p) {
      Vector3d centre = Vector3d::Zero();
      centre[normal] = (a[normal] > 0 ? -1 : 1) * (half[normal] - r);
      centre[along] = -half[along] + r + (2 * half[along] - 2 * r) * p / (kJawPads - 1);
      Vector3d end = Vector3d::Zero();
      end[across] = half[across] - r;
      out << "        <geom name=\"" << escape_xml(robot_body_name(c.name)) << "/pad" << k << "_"
          << p << "\" type=\"capsule\" fromto=\"" << vec(g.X_LG * (centre - end)) << " "
          << vec(g.X_LG * (centre + end)) << "\" size=\"" << num(r) << "\" contype=\"" << kPadType
          << "\" conaffinity=\"" << kRobotAffinity << "\" condim=\"" << kRobotContactDim << "\" "
          << friction_attribute(friction) << robot_solver_attributes() << " density=\"0\"/>\n";
    }
  }
}

// A jaw: a body on a slide joint along the finger's axis, open at the start.
void write_jaw(std::ostringstream& out, const RobotModel& robot, const RobotFrames& frames,
               int side, double friction) {
  const int fi = robot.finger_index[side];
  const Component& c = robot.components[fi];
  const Isometry3d X_HJ = frames.X_WL[robot.hand_index].inverse() * frames.X_WL[fi];
  out << "      <body name=\"" << escape_xml(robot_body_name(c.name)) << "\" "
      << pose_attributes(X_HJ) << ">\n"
      << "        <joint name=\"" << kJawJoint[side] << "\" type=\"slide\" axis=\"" << vec(c.axis)
      << "\" limited=\"true\" range=\"" << num(-0.5 * robot.max_opening) << " 0\" damping=\""
      << num(kJawDamping) << "\" armature=\"" << num(kJawArmature) << "\"/>\n";
  write_component_geoms(out, c, friction);
  write_jaw_pads(out, c, friction);
  out << "      </body>\n";
}

// The arm: every component a mocap body at the scene's initial joints, but
// the hand, a free body (driven along the path) carrying the jaws.
void write_robot(std::ostringstream& out, const Scene& scene, const RobotModel& robot) {
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, scene.initial_joints, robot.max_opening, frames);
  for (size_t i = 0; i < robot.components.size(); ++i) {
    const Component& c = robot.components[i];
    const int index = static_cast<int>(i);
    if (index == robot.finger_index[0] || index == robot.finger_index[1])
      continue;
    out << "    <body name=\"" << escape_xml(robot_body_name(c.name)) << "\" "
        << pose_attributes(frames.X_WL[i]);
    if (index != robot.hand_index) {
      out << " mocap=\"true\">\n";
      write_component_geoms(out, c, kRobotFriction);
      out << "    </body>\n";
      continue;
    }
    out << ">\n      <freejoint name=\"" << kHandJoint << "\"/>\n"
        << "      <inertial pos=\"0 0 0\" mass=\"" << num(kHandMass) << "\" diaginertia=\""
        << vec(Vector3d::Constant(kHandInertia)) << "\"/>\n";
    write_component_geoms(out, c, kRobotFriction);
    write_jaw(out, robot, frames, 0, kRobotFriction);
    write_jaw(out, robot, frames, 1, kRobotFriction);
    out << "    </body>\n";
  }
}

// The coupling of the jaws and their force-limited position actuators.
// Their force limit is the power-on GP's starting force until the first GC
// sets its own (simulate.cpp).
void write_jaw_drive(const RobotModel& robot, std::ostringstream& out) {
  const double force = grip_force_at(robot, GripForce{}.start_level);
  out << "  <equality>\n    <joint name=\"robot:coupled_jaws\" joint1=\"" << kJawJoint[1]
      << "\" joint2=\"" << kJawJoint[0] << "\" polycoef=\"0 1 0 0 0\" solref=\""
      << kJawCouplingSolref << "\"/>\n  </equality>\n  <actuator>\n";
  for (int side = 0; side < 2; ++side)
    out << "    <position name=\"" << kJawActuator[side] << "\" joint=\"" << kJawJoint[side]
        << "\" kp=\"" << num(kJawGain) << "\" forcelimited=\"true\" forcerange=\"" << num(-force)
        << " " << num(force) << "\"/>\n";
  out << "  </actuator>\n";
}

}  // namespace

std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string object_body_name(const std::string& name) {
  return "object:" + name;
}

std::string robot_body_name(const std::string& name) {
  return "robot:" + name;
}

std::string write_mjcf(const Scene& scene, const RobotModel& robot, const PhysicsOptions& options) {
  std::ostringstream out;
  out << "<mujoco model=\"vdt cell: " << escape_xml(scene.source) << "\">\n"
      << "  <compiler angle=\"radian\"/>\n"
      << "  <option timestep=\"" << num(options.timestep) << "\" gravity=\"0 0 " << num(-kGravity)
      << "\" cone=\"elliptic\" impratio=\"" << num(kImpedanceRatio) << "\" noslip_iterations=\""
      << kNoSlipIterations << "\"/>\n"
      << "  <size nconmax=\"" << contact_buffer(scene) << "\" njmax=\""
      << std::min(kMaxConstraintRows, kRowsPerContact * contact_buffer(scene)) << "\"/>\n"
      << "  <default>\n    <geom solref=\"" << kContactSolref << "\" solimp=\"" << kContactSolimp
      << "\"/>\n  </default>\n";
  write_assets(out, scene, robot);
  out << "  <worldbody>\n    <geom name=\"table\" type=\"plane\" size=\"" << num(kTableHalfSize)
      << " " << num(kTableHalfSize) << " 0.01\" contype=\"" << kPartType << "\" conaffinity=\""
      << kTableAffinity << "\" " << friction_attribute(scene.table_friction) << "/>\n";
  write_robot(out, scene, robot);
  write_objects(out, scene);
  out << "  </worldbody>\n";
  write_jaw_drive(robot, out);
  out << "</mujoco>\n";
  return out.str();
}

}  // namespace vdt::physics::internal
