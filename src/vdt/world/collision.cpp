#include "vdt/world/collision.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include <cstdio>
#include <map>
#include <mutex>

#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/world/collision_depth.hpp"
#include "vdt/world/mesh.hpp"

namespace vdt {

namespace {

/// Sides of the polygon that stands in for a round hole.
constexpr int kHoleSides = 32;

CollisionShape make_box(const Vector3d& size, const Isometry3d& X_BG) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::Box;
  s.geometry = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  s.X_BG = X_BG;
  s.half_G = 0.5 * size;
  return s;
}

CollisionShape make_cylinder(double radius, double length, const Isometry3d& X_BG) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::Cylinder;
  s.geometry = std::make_shared<fcl::Cylinderd>(radius, length);
  s.X_BG = X_BG;
  s.half_G = Vector3d(radius, radius, 0.5 * length);
  return s;
}

CollisionShape make_sphere(double radius, const Isometry3d& X_BG) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::Sphere;
  s.geometry = std::make_shared<fcl::Sphered>(radius);
  s.X_BG = X_BG;
  s.half_G = Vector3d::Constant(radius);
  return s;
}

// The hierarchy of each mesh still in use, so that the collision models built
// for one scene (one per verification, teaching session, ...) build it once:
// kept while the mesh lives, dropped after.
struct BvhCacheEntry {
  std::weak_ptr<const TriangleMesh> mesh;
  std::shared_ptr<fcl::CollisionGeometry<double>> bvh;
  bool convex = false;
};
std::mutex bvh_cache_mutex;
std::vector<BvhCacheEntry> bvh_cache;

const BvhCacheEntry* cached_bvh(const std::shared_ptr<const TriangleMesh>& mesh,
                                BvhCacheEntry* found) {
  const std::lock_guard<std::mutex> lock(bvh_cache_mutex);
  bvh_cache.erase(std::remove_if(bvh_cache.begin(), bvh_cache.end(),
                                 [](const BvhCacheEntry& e) { return e.mesh.expired(); }),
                  bvh_cache.end());
  for (const BvhCacheEntry& e : bvh_cache)
    if (e.mesh.lock() == mesh) {
      *found = e;
      return found;
    }
  return nullptr;
}

void remember_bvh(const std::shared_ptr<const TriangleMesh>& mesh,
                  std::shared_ptr<fcl::CollisionGeometry<double>> bvh, bool convex) {
  const std::lock_guard<std::mutex> lock(bvh_cache_mutex);
  bvh_cache.push_back({mesh, std::move(bvh), convex});
}

// Distance [m] a vertex may lie outside a face's plane of a convex mesh
// (rounding of the coordinates read from the file).
constexpr double kConvexSlack = 1e-9;

// Whether a closed mesh bounds a convex solid: every vertex on the inner
// side of every triangle's plane.
bool is_convex(const TriangleMesh& mesh) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d& a = mesh.vertices_O[t[0]];
    const Vector3d n =
        (mesh.vertices_O[t[1]] - a).cross(mesh.vertices_O[t[2]] - a).normalized();
    for (const Vector3d& v : mesh.vertices_O)
      if (n.dot(v - a) > kConvexSlack)
        return false;
  }
  return true;
}

// The mesh's exact triangles in a bounding-volume hierarchy (OBB + RSS).
CollisionShape make_mesh(const std::shared_ptr<const TriangleMesh>& mesh_ptr) {
  const TriangleMesh& mesh = *mesh_ptr;
  CollisionShape s;
  s.kind = CollisionShape::Kind::Mesh;
  s.mesh = mesh_ptr;
  Eigen::AlignedBox3d box;
  for (const Vector3d& v : mesh.vertices_O)
    box.extend(v);
  s.center_G = box.center();
  s.half_G = 0.5 * box.sizes();
  BvhCacheEntry cached;
  if (cached_bvh(mesh_ptr, &cached)) {
    s.geometry = cached.bvh;
    s.convex_mesh = cached.convex;
    return s;
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices_O.size()));
  model->addSubModel(mesh.vertices_O, triangles);
  model->endModel();
  model->computeLocalAABB();
  s.geometry = model;
  s.convex_mesh = is_convex(mesh);
  remember_bvh(mesh_ptr, model, s.convex_mesh);
  return s;
}

// A box, cylinder or sphere whose frame F (bottom centre) is at X_BF.
CollisionShape make_primitive(ObjectShape shape, const Vector3d& size, double radius, double length,
                              const Isometry3d& X_BF) {
  switch (shape) {
    case ObjectShape::Cylinder:
      return make_cylinder(radius, length, X_BF * make_pose(Vector3d(0, 0, 0.5 * length)));
    case ObjectShape::Sphere:
      return make_sphere(radius, X_BF * make_pose(Vector3d(0, 0, radius)));
    default:
      return make_box(size, X_BF * make_pose(Vector3d(0, 0, 0.5 * size.z())));
  }
}

// A prism over the convex polygon `xy` (counter-clockwise) from z0 to z1.
CollisionShape make_prism(const std::vector<Eigen::Vector2d>& xy, double z0, double z1) {
  const int m = static_cast<int>(xy.size());
  auto vertices = std::make_shared<std::vector<Vector3d>>();
  for (const auto& p : xy)
    vertices->emplace_back(p.x(), p.y(), z1);
  for (const auto& p : xy)
    vertices->emplace_back(p.x(), p.y(), z0);
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(m);  // top, counter-clockwise seen from above
  for (int i = 0; i < m; ++i)
    faces->push_back(i);
  faces->push_back(m);  // bottom, reversed
  for (int i = m - 1; i >= 0; --i)
    faces->push_back(m + i);
  for (int i = 0; i < m; ++i) {  // sides
    const int j = (i + 1) % m;
    faces->insert(faces->end(), {4, i, m + i, m + j, j});
  }
  CollisionShape s;
  s.kind = CollisionShape::Kind::Convex;
  s.geometry = std::make_shared<fcl::Convexd>(vertices, m + 2, faces);
  Eigen::AlignedBox3d box;
  for (const auto& v : *vertices)
    box.extend(v);
  s.center_G = box.center();
  s.half_G = 0.5 * box.sizes();
  s.vertices_G = *vertices;
  return s;
}

// Where the ray from the origin at angle `theta` leaves the rectangle
// lo.x <= x <= hi.x, lo.y <= y <= hi.y around it.
Eigen::Vector2d ray_to_rectangle(double theta, const Eigen::Vector2d& lo,
                                 const Eigen::Vector2d& hi) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double tx = c > 1e-15 ? hi.x() / c : c < -1e-15 ? lo.x() / c : 1e300;
  const double ty = s > 1e-15 ? hi.y() / s : s < -1e-15 ? lo.y() / s : 1e300;
  const double t = std::min(tx, ty);
  return {t * c, t * s};
}

std::vector<CollisionShape> block_with_hole_shapes(const SceneObject& o) {
  std::vector<CollisionShape> shapes;
  const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y(), h = o.size.z();
  const double z0 = h - o.hole_depth;
  // The floor under the hole.
  shapes.push_back(
      make_box(Vector3d(o.size.x(), o.size.y(), z0), make_pose(Vector3d(0, 0, 0.5 * z0))));
  // Wedges around a polygon whose edges touch the hole's circle from outside,
  // so the modelled hole is nowhere narrower than the round one; built about
  // the hole's axis (the block's sides at lo and hi from it), then moved there.
  const Eigen::Vector2d& c = o.hole_offset;
  const Eigen::Vector2d lo(-hx - c.x(), -hy - c.y()), hi(hx - c.x(), hy - c.y());
  const double r_vertex = o.hole_radius / std::cos(kPi / kHoleSides);
  const auto wrap = [](double a) { return a < 0 ? a + 2 * kPi : a; };
  const Eigen::Vector2d corners[4] = {
      {hi.x(), hi.y()}, {lo.x(), hi.y()}, {lo.x(), lo.y()}, {hi.x(), lo.y()}};
  for (int k = 0; k < kHoleSides; ++k) {
    const double t0 = 2 * kPi * k / kHoleSides, t1 = 2 * kPi * (k + 1) / kHoleSides;
    std::vector<Eigen::Vector2d> poly;
    poly.emplace_back(r_vertex * std::cos(t0), r_vertex * std::sin(t0));
    poly.push_back(ray_to_rectangle(t0, lo, hi));
    for (const Eigen::Vector2d& corner : corners) {
      const double a = wrap(std::atan2(corner.y(), corner.x()));
      if (a > t0 + 1e-12 && a < t1 - 1e-12)
        poly.push_back(corner);
    }
    poly.push_back(ray_to_rectangle(t1, lo, hi));
    poly.emplace_back(r_vertex * std::cos(t1), r_vertex * std::sin(t1));
    for (Eigen::Vector2d& v : poly)
      v += c;
    shapes.push_back(make_prism(poly, z0, h));
  }
  return shapes;
}

// A shape pair whose oriented boxes are farther apart than this [m] is
// apart for FCL's narrow phase too (its GJK tolerance is 1e-6 m).
constexpr double kBoxCullSlack = 1e-5;

// Whether the oriented bounding boxes of two shapes posed at X_WGa and
// X_WGb (their local boxes, centre_G and half_G) come within kBoxCullSlack
// of each other: the separating-axis test over the 15 axes of two boxes
// (Gottschalk, Lin and Manocha 1996). Tighter than the world-axis-aligned
// boxes for a shaft in a hole's ring of wedges, and far cheaper than GJK.
bool oriented_boxes_near(const CollisionShape& sa, const Isometry3d& X_WGa,
                         const CollisionShape& sb, const Isometry3d& X_WGb) {
  const Matrix3d R = X_WGa.linear().transpose() * X_WGb.linear();  // b's axes in a's box
  const Vector3d t = X_WGa.linear().transpose() *
                     (X_WGb * sb.center_G - X_WGa * sa.center_G);  // b's centre in a's box
  const Matrix3d abs_r = R.cwiseAbs().array() + 1e-12;
  const Vector3d& ha = sa.half_G;
  const Vector3d& hb = sb.half_G;
  const double slack = kBoxCullSlack;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + hb.dot(abs_r.row(i)) + slack)
      return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > ha.dot(abs_r.col(j)) + hb[j] + slack)
      return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * abs_r(i2, j) + ha[i2] * abs_r(i1, j);
      const double rb = hb[j1] * abs_r(i, j2) + hb[j2] * abs_r(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb + slack)
        return false;
    }
  }
  return true;
}

// World box of a shape posed at X_WG.
AlignedBox3d world_box(const CollisionShape& s, const Isometry3d& X_WG) {
  const Vector3d c = X_WG * s.center_G;
  const Vector3d e = X_WG.linear().cwiseAbs() * s.half_G;
  return AlignedBox3d(c - e, c + e);
}

// Lowest world z of a shape posed at X_WG.
double lowest_z(const CollisionShape& s, const Isometry3d& X_WG) {
  const Matrix3d& R = X_WG.linear();
  const double cz = X_WG.translation().z();
  switch (s.kind) {
    case CollisionShape::Kind::Box:
      return cz - (std::abs(R(2, 0)) * s.half_G.x() + std::abs(R(2, 1)) * s.half_G.y() +
                   std::abs(R(2, 2)) * s.half_G.z());
    case CollisionShape::Kind::Cylinder: {
      const double az = std::abs(R(2, 2));
      return cz - (az * s.half_G.z() + s.half_G.x() * std::sqrt(std::max(0.0, 1 - az * az)));
    }
    case CollisionShape::Kind::Sphere:
      return cz - s.half_G.x();
    case CollisionShape::Kind::Convex:
    case CollisionShape::Kind::Mesh: {
      // Lowest vertex: only the world z row of the pose is needed.
      const std::vector<Vector3d>& vertices = s.mesh ? s.mesh->vertices_O : s.vertices_G;
      const Eigen::RowVector3d row = R.row(2);
      double z = 1e300;
      for (const auto& v : vertices)
        z = std::min(z, row.dot(v));
      return z + cz;
    }
  }
  return cz;
}

}  // namespace

std::vector<CollisionShape> object_shapes(const SceneObject& o) {
  switch (o.shape) {
    case ObjectShape::Box:
    case ObjectShape::Cylinder:
    case ObjectShape::Sphere:
      return {make_primitive(o.shape, o.size, o.radius, o.length, Isometry3d::Identity())};
    case ObjectShape::BlockWithHole:
      return block_with_hole_shapes(o);
    case ObjectShape::Compound: {
      std::vector<CollisionShape> shapes;
      for (const ObjectPart& p : o.parts)
        shapes.push_back(make_primitive(p.shape, p.size, p.radius, p.length, p.X_OP));
      return shapes;
    }
    case ObjectShape::Mesh:
      if (o.mesh)
        return {make_mesh(o.mesh)};
      return {};
  }
  return {};
}

std::shared_ptr<const TriangleMesh> component_mesh(const Component& c, const Geometry& g) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, double>, std::shared_ptr<const TriangleMesh>> cache;
  // A URDF's mesh is in metres; load_triangle_mesh reads millimetres.
  const double scale = kMmPerM * g.mesh_scale.x();
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[{g.mesh_path, scale}];
  if (!entry)
    entry = std::make_shared<const TriangleMesh>(load_triangle_mesh(
        g.mesh_path, scale, InputLocation(g.mesh_path, 0, "link " + c.name), c.name));
  return entry;
}

std::vector<CollisionShape> component_shapes(const Component& c) {
  std::vector<CollisionShape> shapes;
  for (const Geometry& g : c.geometry) {
    switch (g.shape) {
      case Geometry::Shape::Box:
        shapes.push_back(make_box(g.size, g.X_LG));
        break;
      case Geometry::Shape::Cylinder:
        shapes.push_back(make_cylinder(g.radius, g.length, g.X_LG));
        break;
      case Geometry::Shape::Sphere:
        shapes.push_back(make_sphere(g.radius, g.X_LG));
        break;
      case Geometry::Shape::Mesh:
        shapes.push_back(make_mesh(component_mesh(c, g)));
        shapes.back().X_BG = g.X_LG;
        break;
    }
  }
  return shapes;
}

namespace internal {

namespace {

// A broad-phase entry whose world box is set directly (FCL computes it from
// the geometry; here it is the body's own box, the union of its shapes'),
// carrying the object's index. The geometry is a placeholder FCL requires.
class BoxEntry : public fcl::CollisionObjectd {
 public:
  explicit BoxEntry(const std::shared_ptr<fcl::CollisionGeometryd>& placeholder, int object = -1)
      : fcl::CollisionObjectd(placeholder), object_(object) {}
  void set_box(const AlignedBox3d& box, double margin) {
    aabb.min_ = box.min() - Vector3d::Constant(margin);
    aabb.max_ = box.max() + Vector3d::Constant(margin);
  }
  int object() const { return object_; }

 private:
  int object_;
};

// Widening of every query box [m] beyond its margin, so that FCL's overlap
// test (min - margin against max) keeps every pair the exact test (min
// against max + margin) keeps, whatever the rounding.
constexpr double kQuerySlack = 1e-9;
// Loose objects (moved since they were put in the tree) tolerated before
// they are put back.
constexpr size_t kMaxLoose = 8;

// What a query collects: the objects the tree finds, except loose ones.
struct QueryHits {
  const std::vector<char>* loose;
  std::vector<int>* out;
};

bool collect_hit(fcl::CollisionObjectd* entry, fcl::CollisionObjectd*, void* data) {
  auto* hits = static_cast<QueryHits*>(data);
  const int o = static_cast<BoxEntry*>(entry)->object();
  if (!(*hits->loose)[o])
    hits->out->push_back(o);
  return false;  // go on
}

}  // namespace

struct ObjectIndex::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> placeholder = std::make_shared<fcl::Boxd>(1, 1, 1);
  fcl::DynamicAABBTreeCollisionManagerd tree;
  std::vector<std::unique_ptr<BoxEntry>> entries;  // per object, its entry in the tree
  std::vector<AlignedBox3d> boxes;                 // per object, its present world box
  std::vector<char> loose;                         // per object: moved since put in the tree
  std::vector<char> in_tree;                       // per object: its entry is in the tree
  std::vector<int> loose_list;                     // the loose objects (room for all)
  std::vector<fcl::CollisionObjectd*> refiled;     // scratch of refile() (room for all)
};

ObjectIndex::ObjectIndex() = default;
ObjectIndex::~ObjectIndex() = default;
ObjectIndex::ObjectIndex(ObjectIndex&&) noexcept = default;
ObjectIndex& ObjectIndex::operator=(ObjectIndex&&) noexcept = default;

ObjectIndex::ObjectIndex(const ObjectIndex& other) {
  if (other.impl_)
    build(other.impl_->boxes);
}

ObjectIndex& ObjectIndex::operator=(const ObjectIndex& other) {
  if (this != &other) {
    impl_.reset();
    if (other.impl_)
      build(other.impl_->boxes);
  }
  return *this;
}

void ObjectIndex::build(const std::vector<AlignedBox3d>& boxes) {
  impl_ = std::make_unique<Impl>();
  Impl& m = *impl_;
  const size_t n = boxes.size();
  m.boxes = boxes;
  m.loose.assign(n, 0);
  m.in_tree.assign(n, 0);
  m.loose_list.reserve(n);
  m.refiled.reserve(n);
  std::vector<fcl::CollisionObjectd*> filed;
  for (size_t o = 0; o < n; ++o) {
    m.entries.push_back(std::make_unique<BoxEntry>(m.placeholder, static_cast<int>(o)));
    // An empty box (a body without shapes) stays loose: the caller's exact test drops it.
    if (boxes[o].isEmpty()) {
      m.loose[o] = 1;
      m.loose_list.push_back(static_cast<int>(o));
      continue;
    }
    m.entries[o]->set_box(boxes[o], 0.0);
    m.in_tree[o] = 1;
    filed.push_back(m.entries[o].get());
  }
  m.tree.registerObjects(filed);
  m.tree.setup();
}

void ObjectIndex::moved(int object, const AlignedBox3d& box, bool refile_now) {
  if (!impl_)
    return;
  Impl& m = *impl_;
  m.boxes[object] = box;
  if (!m.loose[object]) {
    m.loose[object] = 1;
    m.loose_list.push_back(object);
  }
  if (refile_now && m.loose_list.size() > kMaxLoose)
    refile();
}

void ObjectIndex::refile() {
  Impl& m = *impl_;
  m.refiled.clear();
  size_t kept = 0;
  for (const int o : m.loose_list) {
    if (m.boxes[o].isEmpty()) {
      m.loose_list[kept++] = o;
      continue;
    }
    m.entries[o]->set_box(m.boxes[o], 0.0);
    m.loose[o] = 0;
    // An entry not yet in the tree (its box was empty when it was built) goes in now.
    if (m.in_tree[o])
      m.refiled.push_back(m.entries[o].get());
    else
      m.tree.registerObject(m.entries[o].get());
    m.in_tree[o] = 1;
  }
  m.loose_list.resize(kept);
  m.tree.update(m.refiled);
}

void ObjectIndex::query(const AlignedBox3d& box, double margin, std::vector<int>& out) const {
  if (!impl_)
    return;
  const Impl& m = *impl_;
  out.insert(out.end(), m.loose_list.begin(), m.loose_list.end());
  if (m.tree.empty() || box.isEmpty())
    return;
  // One probe per thread, so that concurrent queries of one world do not share it.
  thread_local BoxEntry probe(std::make_shared<fcl::Boxd>(1, 1, 1));
  probe.set_box(box, margin + kQuerySlack);
  QueryHits hits{&m.loose, &out};
  m.tree.collide(&probe, &hits, collect_hit);
}

}  // namespace internal

CollisionModel::CollisionModel(const RobotModel& robot, const std::vector<SceneObject>& objects) {
  for (const Component& c : robot.components)
    bodies.push_back({c.name, component_shapes(c)});
  num_robot = static_cast<int>(bodies.size());
  // Objects sharing one mesh share its bounding-volume hierarchy (built once).
  std::vector<std::pair<const TriangleMesh*, std::vector<CollisionShape>>> built;
  for (const SceneObject& o : objects) {
    const auto same = std::find_if(built.begin(), built.end(), [&](const auto& b) {
      return o.mesh && b.first == o.mesh.get();
    });
    if (same != built.end()) {
      bodies.push_back({o.name, same->second});
      continue;
    }
    bodies.push_back({o.name, object_shapes(o)});
    if (o.shape == ObjectShape::Mesh && o.mesh)
      built.emplace_back(o.mesh.get(), bodies.back().shapes);
  }
}

CollisionWorld::CollisionWorld(const RobotModel& robot, const std::vector<SceneObject>& objects)
    : CollisionWorld(std::make_shared<const CollisionModel>(robot, objects), objects) {}

CollisionWorld::CollisionWorld(std::shared_ptr<const CollisionModel> model,
                               const std::vector<SceneObject>& objects)
    : model_(std::move(model)), num_robot_(model_->num_robot) {
  assert(static_cast<int>(model_->bodies.size()) == num_robot_ + static_cast<int>(objects.size()));
  bodies_.resize(model_->bodies.size());
  for (size_t i = 0; i < bodies_.size(); ++i)
    bodies_[i].shape_aabbs.resize(model_->bodies[i].shapes.size());
  for (int i = 0; i < num_bodies(); ++i)
    set_pose(i, Isometry3d::Identity());
  for (size_t i = 0; i < objects.size(); ++i)
    set_pose(object_body(static_cast<int>(i)), objects[i].X_WO);
  std::vector<AlignedBox3d> boxes;
  for (size_t i = 0; i < objects.size(); ++i)
    boxes.push_back(bodies_[object_body(static_cast<int>(i))].aabb);
  object_index_.build(boxes);
}

void CollisionWorld::copy_poses_from(const CollisionWorld& other) {
  assert(other.model_ == model_);
  for (size_t i = 0; i < bodies_.size(); ++i) {
    // An object whose box changes is loose in the broad phase until it is refiled.
    const int body = static_cast<int>(i);
    const AlignedBox3d& now = other.bodies_[i].aabb;
    if (body >= num_robot_ &&
        (bodies_[i].aabb.min() != now.min() || bodies_[i].aabb.max() != now.max()))
      object_index_.moved(body - num_robot_, now, false);
    bodies_[i].X_WB = other.bodies_[i].X_WB;
    bodies_[i].aabb = other.bodies_[i].aabb;
    std::copy(other.bodies_[i].shape_aabbs.begin(), other.bodies_[i].shape_aabbs.end(),
              bodies_[i].shape_aabbs.begin());
  }
}

CollisionWorld::~CollisionWorld() = default;

const std::string& CollisionWorld::name(int body) const {
  return body == kTable ? table_name_ : model_->bodies[body].name;
}

void CollisionWorld::set_pose(int body, const Isometry3d& X_WB) {
  Body& b = bodies_[body];
  const std::vector<CollisionShape>& body_shapes = shapes(body);
  b.X_WB = X_WB;
  const AlignedBox3d before = b.aabb;
  b.aabb.setEmpty();
  for (size_t k = 0; k < body_shapes.size(); ++k) {
    b.shape_aabbs[k] = world_box(body_shapes[k], X_WB * body_shapes[k].X_BG);
    b.aabb.extend(b.shape_aabbs[k]);
  }
  // An object whose box changed is loose in the broad phase until it is refiled.
  if (body >= num_robot_ && (b.aabb.min() != before.min() || b.aabb.max() != before.max()))
    object_index_.moved(body - num_robot_, b.aabb);
}

void CollisionWorld::objects_near(const AlignedBox3d& box, double margin,
                                  std::vector<int>& out) const {
  const size_t first = out.size();
  object_index_.query(box, margin, out);
  for (size_t k = first; k < out.size(); ++k)
    out[k] = object_body(out[k]);
}

void CollisionWorld::set_robot(const RobotFrames& frames) {
  for (int i = 0; i < num_robot_; ++i)
    set_pose(i, frames.X_WL[i]);
}

double CollisionWorld::table_clearance(int body) const {
  const Body& b = bodies_[body];
  if (shapes(body).empty())
    return 1e300;
  double z = 1e300;
  for (const CollisionShape& s : shapes(body))
    z = std::min(z, lowest_z(s, b.X_WB * s.X_BG));
  return z;
}

template <class Visit>
bool CollisionWorld::any_near_shape_pair(int a, int b, const Visit& visit) const {
  const Body& A = bodies_[a];
  const Body& B = bodies_[b];
  if (!A.aabb.intersects(B.aabb))
    return false;
  for (size_t i = 0; i < shapes(a).size(); ++i) {
    if (!A.shape_aabbs[i].intersects(B.aabb))
      continue;
    const Isometry3d X_WGa = A.X_WB * shapes(a)[i].X_BG;
    for (size_t j = 0; j < shapes(b).size(); ++j) {
      if (!A.shape_aabbs[i].intersects(B.shape_aabbs[j]))
        continue;
      const Isometry3d X_WGb = B.X_WB * shapes(b)[j].X_BG;
      if (oriented_boxes_near(shapes(a)[i], X_WGa, shapes(b)[j], X_WGb) &&
          visit(i, X_WGa, j, X_WGb))
        return true;
    }
  }
  return false;
}

namespace {

// Whether two posed shapes overlap: convex ones by GJK (collision_depth.hpp);
// with a mesh, FCL's test of its triangles, and a shape wholly inside the
// other: a convex shape's centre inside the mesh, or a mesh's vertex inside
// the other shape.
bool shapes_collide(const CollisionShape& sa, const Isometry3d& X_WGa, const CollisionShape& sb,
                    const Isometry3d& X_WGb) {
  const bool mesh_a = sa.kind == CollisionShape::Kind::Mesh;
  const bool mesh_b = sb.kind == CollisionShape::Kind::Mesh;
  if (!mesh_a && !mesh_b)
    return internal::convex_shapes_overlap(sa, X_WGa, sb, X_WGb);
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd result;
  fcl::collide(sa.geometry.get(), X_WGa, sb.geometry.get(), X_WGb, request, result);
  if (result.isCollision())
    return true;
  const auto contains = [](const CollisionShape& outer, const Isometry3d& X_WO,
                           const CollisionShape& inner, const Isometry3d& X_WI) {
    // Wholly inside only if inside its box (which spares the ray test).
    if (!world_box(outer, X_WO).contains(world_box(inner, X_WI)))
      return false;
    if (inner.kind == CollisionShape::Kind::Mesh)
      return !inner.mesh->vertices_O.empty() &&
             (outer.kind == CollisionShape::Kind::Mesh
                  ? internal::point_in_mesh(X_WI * inner.mesh->vertices_O[0], outer, X_WO)
                  : internal::point_in_convex_shape(X_WI * inner.mesh->vertices_O[0], outer, X_WO));
    return outer.kind == CollisionShape::Kind::Mesh &&
           internal::point_in_mesh(X_WI * inner.center_G, outer, X_WO);
  };
  return contains(sa, X_WGa, sb, X_WGb) || contains(sb, X_WGb, sa, X_WGa);
}

}  // namespace

bool CollisionWorld::collide(int a, int b) const {
  if (a == kTable)
    std::swap(a, b);
  if (b == kTable)
    return bodies_[a].aabb.min().z() < 0 && table_clearance(a) < 0;
  return any_near_shape_pair(
      a, b, [&](size_t i, const Isometry3d& X_WGa, size_t j, const Isometry3d& X_WGb) {
        return shapes_collide(shapes(a)[i], X_WGa, shapes(b)[j], X_WGb);
      });
}

double CollisionWorld::penetration(int a, int b) const {
  if (a == kTable)
    std::swap(a, b);
  Vector3d push;
  double depth = 0;
  return deepest_contact(a, b, &push, &depth) ? depth : 0.0;
}

bool CollisionWorld::deepest_contact(int a, int b, Vector3d* push_a, double* depth) const {
  if (b == kTable) {
    const double c = table_clearance(a);
    if (c >= 0)
      return false;
    *push_a = Vector3d::UnitZ();
    *depth = -c;
    return true;
  }
  // Every overlapping shape pair measured exactly (collision_depth.hpp),
  // whether or not FCL gives it a contact point: the deepest counts.
  bool hit = false;
  *depth = 0;
  any_near_shape_pair(
      a, b, [&](size_t i, const Isometry3d& X_WGa, size_t j, const Isometry3d& X_WGb) {
        const CollisionShape& sa = shapes(a)[i];
        const CollisionShape& sb = shapes(b)[j];
        internal::ShapeOverlap overlap;
        if (shapes_collide(sa, X_WGa, sb, X_WGb) &&
            internal::shape_overlap(sa, X_WGa, sb, X_WGb, &overlap) && overlap.depth > *depth) {
          hit = true;
          *depth = overlap.depth;
          *push_a = overlap.push_a;
        }
        return false;
      });
  return hit;
}

double CollisionWorld::distance(int a, int b, Vector3d* p_a, Vector3d* p_b) const {
  if (a == kTable)
    std::swap(a, b), std::swap(p_a, p_b);
  if (b == kTable) {
    // Lowest point of a, and its foot on the table.
    const Body& A = bodies_[a];
    double best = 1e300;
    Vector3d lowest = Vector3d::Zero();
    for (const CollisionShape& s : shapes(a)) {
      const Isometry3d X_WG = A.X_WB * s.X_BG;
      const double z = lowest_z(s, X_WG);
      if (z < best) {
        best = z;
        lowest = X_WG.translation();
        lowest.z() = z;
      }
    }
    if (p_a)
      *p_a = lowest;
    if (p_b)
      *p_b = Vector3d(lowest.x(), lowest.y(), 0);
    return std::max(0.0, best);
  }
  const Body& A = bodies_[a];
  const Body& B = bodies_[b];
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-9;
  double best = 1e300;
  for (size_t i = 0; i < shapes(a).size(); ++i) {
    const Isometry3d X_WGa = A.X_WB * shapes(a)[i].X_BG;
    for (size_t j = 0; j < shapes(b).size(); ++j) {
      // Boxes farther apart than the best distance so far cannot be nearer.
      const AlignedBox3d& ba = A.shape_aabbs[i];
      const AlignedBox3d& bb = B.shape_aabbs[j];
      const Vector3d gap = (ba.min() - bb.max()).cwiseMax(bb.min() - ba.max()).cwiseMax(0.0);
      if (gap.norm() >= best)
        continue;
      fcl::DistanceResultd result;
      fcl::distance(shapes(a)[i].geometry.get(), X_WGa, shapes(b)[j].geometry.get(),
                    B.X_WB * shapes(b)[j].X_BG, request, result);
      const double d = std::max(0.0, result.min_distance);
      if (d < best) {
        best = d;
        if (p_a)
          *p_a = result.nearest_points[0];
        if (p_b)
          *p_b = result.nearest_points[1];
      }
      if (best == 0)
        return 0;
    }
  }
  return best;
}

RobotCollisionRules::RobotCollisionRules(const RobotModel& robot, const CollisionWorld& world)
    : against_table_(world.num_robot_bodies(), false),
      held_against_(world.num_robot_bodies(), false),
      self_pairs_(self_collision_pairs(robot, world)) {
  // Components carried by J2 or later can reach the table; those below stand on it.
  const int n = world.num_robot_bodies();
  for (int i = 0; i < n; ++i) {
    bool moves = false;
    for (int k = i; k >= 0; k = robot.components[k].parent)
      if (robot.components[k].joint == JointType::Revolute && robot.components[k].joint_index >= 1)
        moves = true;
    against_table_[i] = moves;
    held_against_[i] =
        i != robot.hand_index && i != robot.finger_index[0] && i != robot.finger_index[1];
  }
}

namespace {

// Whether two boxes come within `margin` [m] of each other (on the hot path
// of every query: inlined, without temporaries).
[[gnu::always_inline]] inline bool boxes_within(const AlignedBox3d& a, const AlignedBox3d& b,
                                                double margin) {
  const double* a0 = a.min().data();
  const double* a1 = a.max().data();
  const double* b0 = b.min().data();
  const double* b1 = b.max().data();
  return a0[0] <= b1[0] + margin && b0[0] <= a1[0] + margin && a0[1] <= b1[1] + margin &&
         b0[1] <= a1[1] + margin && a0[2] <= b1[2] + margin && b0[2] <= a1[2] + margin;
}

}  // namespace

namespace {

// Keeps the object bodies of `candidates` that pass `keep`, each once, in
// body order (so that the pairs are visited in the same order as a sweep
// over all objects would).
template <typename Keep>
void keep_sorted(std::vector<int>& candidates, Keep&& keep) {
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  candidates.erase(
      std::remove_if(candidates.begin(), candidates.end(), [&](int body) { return !keep(body); }),
      candidates.end());
}

}  // namespace

template <typename Visit>
void RobotCollisionRules::for_each_pair(const CollisionWorld& world, int held, double margin,
                                        Visit&& visit) const {
  const int n_robot = world.num_robot_bodies();
  const int held_body = held >= 0 ? world.object_body(held) : -2;
  // Broad phase: FCL's tree of the objects' boxes asked for those near two
  // boxes of the robot, the union of the components that reach the table
  // (carried by J2 or later) and that of the rest (near the base), so that
  // each component is then paired only with the objects near it. Pairs
  // whose boxes are farther apart than `margin` can neither touch nor be
  // within it, so no answer changes, and the order of the pairs stays
  // component-major, objects in scene order.
  AlignedBox3d arm_box, base_box;
  for (int i = 0; i < n_robot; ++i)
    (against_table_[i] ? arm_box : base_box).extend(world.aabb(i));
  thread_local std::vector<int> near;  // grows to twice the object count once per thread
  near.clear();
  if (held_body >= 0)
    near.push_back(held_body);
  world.objects_near(arm_box, margin, near);
  world.objects_near(base_box, margin, near);
  keep_sorted(near, [&](int ob) {
    const AlignedBox3d& box = world.aabb(ob);
    return ob == held_body || (!arm_box.isEmpty() && boxes_within(arm_box, box, margin)) ||
           (!base_box.isEmpty() && boxes_within(base_box, box, margin));
  });
  for (int i = 0; i < n_robot; ++i) {
    if (against_table_[i] && !visit(i, kTable))
      return;
    const AlignedBox3d& bi = world.aabb(i);
    for (const int ob : near) {
      if (ob == held_body) {
        if (held_against_[i] && !visit(ob, i))
          return;
        continue;
      }
      if (boxes_within(bi, world.aabb(ob), margin) && !visit(i, ob))
        return;
    }
  }
  // The arm against itself, the distal component as the moving one.
  for (const SelfCollisionPair& p : self_pairs_)
    if (boxes_within(world.aabb(p.distal), world.aabb(p.proximal), margin) &&
        !visit(p.distal, p.proximal))
      return;
  if (held_body >= 0) {
    if (!visit(held_body, kTable))
      return;
    // The objects near the held part, from the same tree.
    const AlignedBox3d& bh = world.aabb(held_body);
    near.clear();
    world.objects_near(bh, margin, near);
    keep_sorted(
        near, [&](int ob) { return ob != held_body && boxes_within(bh, world.aabb(ob), margin); });
    for (const int ob : near)
      if (!visit(held_body, ob))
        return;
  }
}

std::optional<ContactPair> RobotCollisionRules::first_collision(const CollisionWorld& world,
                                                                int held) const {
  std::optional<ContactPair> hit;
  for_each_pair(world, held, 0.0, [&](int a, int b) {
    if (world.collide(a, b)) {
      hit = ContactPair{a, b};
      return false;
    }
    return true;
  });
  return hit;
}

std::vector<std::pair<ContactPair, double>> RobotCollisionRules::all_collisions(
    const CollisionWorld& world, int held) const {
  std::vector<std::pair<ContactPair, double>> out;
  for_each_pair(world, held, 0.0, [&](int a, int b) {
    if (!world.collide(a, b))
      return true;
    // Touching (resting on a face) is not a collision.
    if (const double depth = world.penetration(a, b); depth > kTouchingDepth)
      out.push_back({ContactPair{a, b}, depth});
    return true;
  });
  return out;
}

bool RobotCollisionRules::deepest_penetration(const CollisionWorld& world, int held,
                                              ContactPair* pair, Vector3d* push,
                                              double* depth) const {
  bool hit = false;
  *depth = 0;
  for_each_pair(world, held, 0.0, [&](int a, int b) {
    Vector3d n;
    double d = 0;
    // For a held object checked against a robot link, the link is the obstacle.
    if (world.deepest_contact(a, b, &n, &d) && d > *depth) {
      hit = true;
      *depth = d;
      *push = n;
      *pair = {a, b};
    }
    return true;
  });
  return hit;
}

double RobotCollisionRules::min_distance(const CollisionWorld& world, int held, double horizon,
                                         ContactPair* pair, Vector3d* p_moving,
                                         Vector3d* p_other) const {
  double best = 1e300;
  for_each_pair(world, held, horizon, [&](int a, int b) {
    if (b == kTable) {
      if (world.aabb(a).min().z() > std::min(horizon, best))
        return true;
    } else {
      const AlignedBox3d& ba = world.aabb(a);
      const AlignedBox3d& bb = world.aabb(b);
      const Vector3d gap = (ba.min() - bb.max()).cwiseMax(bb.min() - ba.max()).cwiseMax(0.0);
      if (gap.norm() > std::min(horizon, best))
        return true;
    }
    Vector3d pa, pb;
    const double d = world.distance(a, b, &pa, &pb);
    if (d < best) {
      best = d;
      if (pair)
        *pair = {a, b};
      if (p_moving)
        *p_moving = pa;
      if (p_other)
        *p_other = pb;
    }
    return best > 0;
  });
  return best;
}

namespace {

// The scene's start joints within every joint's range, for any arm: each is
// reported at robot.joints[k] with the joint's name and range.
void check_start_joint_ranges(const RobotModel& robot, const Scene& scene) {
  for (int k = 0; k < robot.dof(); ++k) {
    const double q = scene.initial_joints[k];
    if (q >= robot.lower[k] && q <= robot.upper[k])
      continue;
    const bool mm = robot.joint_prismatic[k];
    const auto show = [mm](double v) { return mm ? m_to_mm(v) : rad_to_deg(v); };
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s = %g %s outside the robot's range [%g, %g] %s",
                  robot.joint_names[k].c_str(), show(q), mm ? "mm" : "deg", show(robot.lower[k]),
                  show(robot.upper[k]), mm ? "mm" : "deg");
    throw InputError({scene.source, 0, "robot.joints[" + std::to_string(k) + "]"}, buf);
  }
}

// The arm clear of itself at the start joints (fingers open), by the rule
// teaching and verification use (self_collision_pairs: none for the RV-M1).
void check_start_self_collision(const RobotModel& robot, const Scene& scene,
                                const CollisionWorld& world) {
  for (const SelfCollisionPair& p : self_collision_pairs(robot, world)) {
    if (!world.collide(p.distal, p.proximal))
      continue;
    const double depth = world.penetration(p.distal, p.proximal);
    if (depth <= kTouchingDepth)
      continue;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "the arm collides with itself at its start joints: %s penetrates %s by up to "
                  "%.3f mm",
                  robot.components[p.distal].name.c_str(),
                  robot.components[p.proximal].name.c_str(), m_to_mm(depth));
    throw InputError({scene.source, 0, "robot.joints"}, buf);
  }
}

}  // namespace

void check_scene_start(const RobotModel& robot, const Scene& scene) {
  check_start_joint_ranges(robot, scene);
  CollisionWorld world(robot, scene.objects);
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, scene.initial_joints, robot.max_opening, frames);
  world.set_robot(frames);
  check_start_self_collision(robot, scene, world);
  const auto fail = [&](size_t i, const std::string& what) {
    throw InputError(element_location(InputLocation(scene.source), "objects", i),
                     "\"" + scene.objects[i].name + "\" " + what);
  };
  char buf[160];
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const int bi = world.object_body(static_cast<int>(i));
    const double clearance = world.table_clearance(bi);
    if (clearance < -kTouchingDepth) {
      std::snprintf(buf, sizeof buf, "reaches %.3f mm below the table (z = 0)",
                    -m_to_mm(clearance));
      fail(i, buf);
    }
    for (size_t j = 0; j < i; ++j) {
      const int bj = world.object_body(static_cast<int>(j));
      if (world.collide(bi, bj)) {
        const double depth = world.penetration(bi, bj);
        if (depth <= kTouchingDepth)
          continue;
        std::snprintf(buf, sizeof buf, "overlaps \"%s\" by %.3f mm at the start",
                      scene.objects[j].name.c_str(), m_to_mm(depth));
        fail(i, buf);
      }
    }
    for (int k = 0; k < world.num_robot_bodies(); ++k) {
      if (world.collide(bi, k) && world.penetration(bi, k) > kTouchingDepth) {
        std::snprintf(buf, sizeof buf, "overlaps the robot's %s at its initial joints",
                      robot.components[k].name.c_str());
        fail(i, buf);
      }
    }
  }
}

}  // namespace vdt
