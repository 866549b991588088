#include "zpm/spatial/urdf_robot.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace zpm {

namespace {

Pose3 pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return {Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix(),
          Eigen::Vector3d(p.position.x, p.position.y, p.position.z)};
}

// The inertia of `link`, placed at `frame` in its body's frame.
BodyInertia link_inertia(const urdf::Link& link, const Pose3& frame) {
  BodyInertia out;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  const Pose3 at = compose(frame, pose(in.origin));
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.mass = in.mass;
  out.com = at.translation;
  out.inertia = at.rotation * inertia * at.rotation.transpose();
  return out;
}

namespace fs = std::filesystem;

// The file a URDF mesh name refers to (see load_urdf).
fs::path mesh_file(const std::string& name, const fs::path& urdf, const std::vector<std::string>& package_dirs) {
  const std::string package = "package://", file = "file://";
  if (name.compare(0, file.size(), file) == 0) return name.substr(file.size());
  if (name.compare(0, package.size(), package) != 0) return fs::path(name).is_absolute() ? fs::path(name) : urdf.parent_path() / name;
  const std::string rest = name.substr(package.size());
  const std::size_t slash = rest.find('/');
  const std::string pkg = rest.substr(0, slash), inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
  std::vector<fs::path> roots(package_dirs.begin(), package_dirs.end());
  for (fs::path dir = fs::absolute(urdf).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    roots.push_back(dir);
    if (dir == dir.root_path()) break;
  }
  for (const fs::path& root : roots) {
    if (fs::exists(root / pkg / inside)) return root / pkg / inside;
    if (root.filename() == pkg && fs::exists(root / inside)) return root / inside;
  }
  throw std::invalid_argument("mesh: '" + name + "' not found (package_dirs, or the folders above " + urdf.string() + ")");
}

struct Builder {
  const std::set<std::string>& planned;
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;  // bodies[0] the base
  std::vector<std::string> joint_names, body_names;
  std::vector<std::array<double, 2>> limits;
  std::vector<double> velocity_limits, effort_limits;
  const fs::path* urdf;  // null: no collision geometry
  const std::vector<std::string>& package_dirs;
  std::vector<CollisionShape> collision;

  void add_collision(const urdf::Link& link, int body, const Pose3& frame) {
    for (const urdf::CollisionSharedPtr& element : link.collision_array) {
      if (!element || !element->geometry) continue;
      CollisionShape shape;
      shape.body = body;
      shape.placement = compose(frame, pose(element->origin));
      const urdf::Geometry& g = *element->geometry;
      switch (g.type) {
        case urdf::Geometry::SPHERE:
          shape.kind = CollisionShape::Kind::kSphere;
          shape.size.x() = static_cast<const urdf::Sphere&>(g).radius;
          break;
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(g);
          shape.kind = CollisionShape::Kind::kBox;
          shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cylinder = static_cast<const urdf::Cylinder&>(g);
          shape.kind = CollisionShape::Kind::kCylinder;
          shape.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(g);
          shape.kind = CollisionShape::Kind::kMesh;
          shape.mesh = std::make_shared<TriangleMesh>(load_stl(mesh_file(mesh.filename, *urdf, package_dirs).string(),
                                                               Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z)));
          break;
        }
      }
      check_shape(shape, "collision geometry of link '" + link.name + "'");
      collision.push_back(std::move(shape));
    }
  }

  // Adds `link` (at `frame` in body `body`) and, depth first, every link
  // joined to it but through `from`: its children, and its parent when the
  // tree is re-rooted below the URDF's root.
  void add(const urdf::Link& link, int body, const Pose3& frame, const urdf::Joint* from) {
    bodies[body] = combined(bodies[body], link_inertia(link, frame));
    if (urdf) add_collision(link, body, frame);
    for (std::size_t k = 0; k < link.child_joints.size(); ++k) {
      const urdf::Joint& joint = *link.child_joints[k];
      if (&joint == from) continue;
      // Down: the joint frame sits at its origin in this link; the child's frame is it, turned.
      const Pose3 origin = compose(frame, pose(joint.parent_to_joint_origin_transform));
      cross(joint, *link.child_links[k], body, origin, 1.0, Pose3::identity());  // urdfdom pushes both together
    }
    const urdf::Joint* up = link.parent_joint.get();
    if (up && up != from) {
      // Up: this link's frame is the joint frame turned by q, so the parent
      // turns about the same axis by -q relative to it; its frame is the
      // joint frame's inverse origin.
      cross(*up, *link.getParent(), body, frame, -1.0, inverse(pose(up->parent_to_joint_origin_transform)));
    }
  }

  // Crosses `joint` to `next`: at `at` (the joint frame in body `body`, at
  // q = 0), turning by sign q about its axis; `next` sits at `beyond` in the
  // frame that turns.
  void cross(const urdf::Joint& joint, const urdf::Link& next, int body, const Pose3& at, double sign,
             const Pose3& beyond) {
    if (joint.type == urdf::Joint::FLOATING || joint.type == urdf::Joint::PLANAR)
      throw std::invalid_argument("joint '" + joint.name + "' is floating or planar; only the base floats");
    if (!planned.count(joint.name)) {
      add(next, body, compose(at, beyond), &joint);  // locked at 0
      return;
    }
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (axis.norm() < 1e-12) throw std::invalid_argument("joint '" + joint.name + "' has no axis");
    joints.push_back({body, at, sign * axis.normalized()});
    bodies.emplace_back();
    joint_names.push_back(joint.name);
    body_names.push_back(next.name);
    if (joint.type == urdf::Joint::REVOLUTE && joint.limits)
      limits.push_back({joint.limits->lower, joint.limits->upper});
    else
      limits.push_back({-M_PI, M_PI});
    // urdfdom reads a missing velocity or effort as 0, which no joint means.
    const double none = std::numeric_limits<double>::infinity();
    velocity_limits.push_back(joint.limits && joint.limits->velocity > 0.0 ? joint.limits->velocity : none);
    effort_limits.push_back(joint.limits && joint.limits->effort > 0.0 ? joint.limits->effort : none);
    add(next, static_cast<int>(bodies.size()) - 1, beyond, &joint);
  }
};

}  // namespace

UrdfRobot load_urdf(const std::string& path, const std::string& base_link, const std::vector<std::string>& joints,
                    bool with_collision, const std::vector<std::string>& package_dirs) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw std::invalid_argument("path: urdfdom could not parse '" + path + "'");
  const urdf::LinkConstSharedPtr root = base_link.empty() ? model->getRoot() : model->getLink(base_link);
  if (!root) throw std::invalid_argument("base_link: no link '" + base_link + "' in " + path);
  std::set<std::string> planned;
  for (const auto& [name, joint] : model->joints_) {
    const bool rotates = joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS;
    if (joints.empty() && rotates) planned.insert(name);
  }
  for (const std::string& name : joints) {
    const auto found = model->joints_.find(name);
    if (found == model->joints_.end()) throw std::invalid_argument("joints: no joint '" + name + "' in " + path);
    if (found->second->type != urdf::Joint::REVOLUTE && found->second->type != urdf::Joint::CONTINUOUS)
      throw std::invalid_argument("joints: '" + name + "' is not a revolute or continuous joint");
    if (!planned.insert(name).second) throw std::invalid_argument("joints: '" + name + "' is named twice");
  }
  const fs::path urdf(path);
  Builder builder{planned, {}, {BodyInertia{}}, {}, {root->name}, {}, {}, {},
                  with_collision ? &urdf : nullptr, package_dirs, {}};
  builder.add(*root, 0, Pose3::identity(), nullptr);
  std::vector<BodyInertia> carried(builder.bodies.begin() + 1, builder.bodies.end());
  RowMatrix limits(builder.limits.size(), 2);
  for (std::size_t j = 0; j < builder.limits.size(); ++j) limits.row(j) << builder.limits[j][0], builder.limits[j][1];
  const auto vector = [](const std::vector<double>& values) {
    return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())).eval();
  };
  return {SpatialTree(builder.bodies[0], builder.joints, carried), builder.joint_names, builder.body_names, limits,
          vector(builder.velocity_limits), vector(builder.effort_limits), std::move(builder.collision)};
}

}  // namespace zpm
