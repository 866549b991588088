#include "zpm/urdf_robot.hpp"

#include <Eigen/Geometry>
#include <algorithm>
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

// Two rigidly joined bodies as one: masses add, the centre of mass is the
// weighted mean, each inertia moved to it by the parallel-axis theorem.
BodyInertia merge(const BodyInertia& a, const BodyInertia& b) {
  BodyInertia out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  auto shifted = [&](const BodyInertia& body) {
    const Eigen::Vector3d d = body.com - out.com;
    return Eigen::Matrix3d(body.inertia + body.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.inertia = shifted(a) + shifted(b);
  return out;
}

struct Builder {
  const std::set<std::string>& planned;
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;  // bodies[0] the base
  std::vector<std::string> joint_names, body_names;

  // Adds `link` (at `frame` in body `body`) and, depth first, what hangs from it.
  void add(const urdf::Link& link, int body, const Pose3& frame) {
    bodies[body] = merge(bodies[body], link_inertia(link, frame));
    for (std::size_t k = 0; k < link.child_joints.size(); ++k) {
      const urdf::JointSharedPtr& joint = link.child_joints[k];
      const urdf::Link& child = *link.child_links[k];  // urdfdom pushes both together
      const Pose3 origin = compose(frame, pose(joint->parent_to_joint_origin_transform));
      if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR)
        throw std::invalid_argument("joint '" + joint->name + "' is floating or planar; only the root floats");
      if (planned.count(joint->name)) {
        const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
        if (axis.norm() < 1e-12) throw std::invalid_argument("joint '" + joint->name + "' has no axis");
        joints.push_back({body, origin, axis.normalized()});
        bodies.emplace_back();
        joint_names.push_back(joint->name);
        body_names.push_back(child.name);
        add(child, static_cast<int>(bodies.size()) - 1, Pose3::identity());
      } else {
        add(child, body, origin);  // locked at 0: the joint frame is the child's
      }
    }
  }
};

}  // namespace

UrdfRobot load_urdf(const std::string& path, const std::string& base_link, const std::vector<std::string>& joints) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw std::invalid_argument("path: urdfdom could not parse '" + path + "'");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!base_link.empty() && base_link != root->name)
    throw std::invalid_argument("base_link must be the URDF root '" + root->name + "' (re-rooting is not supported), got '" +
                                base_link + "'");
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
  Builder builder{planned, {}, {BodyInertia{}}, {}, {root->name}};
  builder.add(*root, 0, Pose3::identity());
  std::vector<BodyInertia> carried(builder.bodies.begin() + 1, builder.bodies.end());
  return {SpatialTree(builder.bodies[0], builder.joints, carried), builder.joint_names, builder.body_names};
}

}  // namespace zpm
