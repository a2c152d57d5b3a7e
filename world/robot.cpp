#include "world/robot.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <set>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

#include "world/embedded.hpp"

namespace cslens::world {

namespace {

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  KDL::Rotation R(T(0, 0), T(0, 1), T(0, 2), T(1, 0), T(1, 1), T(1, 2), T(2, 0), T(2, 1), T(2, 2));
  return KDL::Frame(R, KDL::Vector(T(0, 3), T(1, 3), T(2, 3)));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& F) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T(r, c) = F.M(r, c);
    T(r, 3) = F.p(r);
  }
  return T;
}

}  // namespace

struct Robot::Impl {
  urdf::ModelInterfaceSharedPtr model;
  KDL::Chain chain;                       // WAIST -> RARM_TOOL_Link
  std::vector<std::string> segment_link;  // chain segment i ends at this link
  std::vector<LinkVisual> visuals;
  // Links off the chain (static): world pose.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> static_links;
};

namespace {

// The URDF's visual primitives (boxes, cylinders, spheres; meshes are not drawn), link by link.
std::vector<LinkVisual> visuals_of(const urdf::ModelInterface& model) {
  std::vector<LinkVisual> out;
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  for (auto& l : links)
    for (auto& v : l->visual_array) {
      if (!v || !v->geometry) continue;
      render::Primitive p;
      p.pose = to_eigen(v->origin);
      if (v->material) p.rgb = Eigen::Vector3f(v->material->color.r, v->material->color.g, v->material->color.b);
      if (v->geometry->type == urdf::Geometry::BOX) {
        auto b = std::dynamic_pointer_cast<urdf::Box>(v->geometry);
        p.shape = render::Shape::Box;
        p.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z) / 2;
      } else if (v->geometry->type == urdf::Geometry::CYLINDER) {
        auto c = std::dynamic_pointer_cast<urdf::Cylinder>(v->geometry);
        p.shape = render::Shape::Cylinder;
        p.size = Eigen::Vector3d(c->radius, c->radius, c->length / 2);
      } else if (v->geometry->type == urdf::Geometry::SPHERE) {
        auto sp = std::dynamic_pointer_cast<urdf::Sphere>(v->geometry);
        p.shape = render::Shape::Sphere;
        p.size = Eigen::Vector3d::Constant(sp->radius);
      } else {
        continue;
      }
      out.push_back({l->name, p});
    }
  return out;
}

}  // namespace

Robot::Robot(const std::string& urdf_xml) : impl_(std::make_unique<Impl>()) {
  impl_->model = urdf::parseURDF(urdf_xml);
  if (!impl_->model) throw std::invalid_argument("robot URDF: cannot parse the XML");
  const std::string root = "WAIST", tip = "RARM_TOOL_Link";
  if (!impl_->model->getLink(root) || !impl_->model->getLink(tip))
    throw std::invalid_argument("robot URDF: needs links " + root + " and " + tip);

  // Walk from the tip to the root, then build the chain root-first.
  std::vector<urdf::JointConstSharedPtr> joints;
  for (auto link = impl_->model->getLink(tip); link && link->name != root; link = link->getParent()) {
    if (!link->parent_joint) throw std::invalid_argument("robot URDF: " + link->name + " has no parent joint");
    joints.push_back(link->parent_joint);
  }
  std::reverse(joints.begin(), joints.end());
  std::set<std::string> on_chain = {root};
  for (auto& j : joints) {
    Eigen::Isometry3d origin = to_eigen(j->parent_to_joint_origin_transform);
    KDL::Frame F = to_kdl(origin);
    on_chain.insert(j->child_link_name);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
      KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
      // Rotation about the axis through the joint origin, expressed in the parent frame.
      impl_->chain.addSegment(KDL::Segment(j->child_link_name,
                                           KDL::Joint(j->name, F.p, F.M * axis, KDL::Joint::RotAxis), F));
      joint_names_.push_back(j->name);
    } else if (j->type == urdf::Joint::FIXED) {
      impl_->chain.addSegment(KDL::Segment(j->child_link_name, KDL::Joint(j->name, KDL::Joint::None), F));
    } else {
      throw std::invalid_argument("robot URDF: joint " + j->name + " must be revolute or fixed");
    }
    impl_->segment_link.push_back(j->child_link_name);
  }
  if (joint_names_.size() != 6)
    throw std::invalid_argument("robot URDF: expected 6 revolute joints from WAIST to the tool, found " +
                                std::to_string(joint_names_.size()));
  for (int i = 0; i < 6; ++i) {
    auto j = impl_->model->getJoint(joint_names_[i]);
    if (!j->limits) throw std::invalid_argument("robot URDF: joint " + j->name + " has no <limit>");
    lower_[i] = j->limits->lower;
    upper_[i] = j->limits->upper;
    vmax_[i] = j->limits->velocity > 0 ? j->limits->velocity : 0.5;
  }

  // Static links: compose fixed origins from the root (they carry no arm joint).
  std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> stack = {
      {impl_->model->getLink(root), Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    auto [link, T] = stack.back();
    stack.pop_back();
    impl_->static_links.emplace_back(link->name, T);
    for (auto& cj : link->child_joints) {
      if (on_chain.count(cj->child_link_name) && cj->child_link_name != root) continue;
      if (cj->type != urdf::Joint::FIXED) continue;
      stack.push_back({impl_->model->getLink(cj->child_link_name), T * to_eigen(cj->parent_to_joint_origin_transform)});
    }
  }

  impl_->visuals = visuals_of(*impl_->model);
}

Robot::~Robot() = default;
Robot::Robot(Robot&&) noexcept = default;

Robot Robot::nextage() { return Robot(embedded::nextage_urdf()); }

static KDL::JntArray to_jnt(const Joints& q) {
  KDL::JntArray a(6);
  for (int i = 0; i < 6; ++i) a(i) = q[i];
  return a;
}

Eigen::Isometry3d Robot::grip_pose(const Joints& q) const {
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  KDL::Frame F;
  fk.JntToCart(to_jnt(q), F);
  return to_eigen(F);
}

std::vector<std::pair<std::string, Eigen::Isometry3d>> Robot::link_poses(const Joints& q) const {
  auto out = impl_->static_links;
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  KDL::JntArray jq = to_jnt(q);
  for (size_t i = 0; i < impl_->segment_link.size(); ++i) {
    KDL::Frame F;
    fk.JntToCart(jq, F, int(i) + 1);
    out.emplace_back(impl_->segment_link[i], to_eigen(F));
  }
  return out;
}

Eigen::Isometry3d Robot::joint_origin(const std::string& joint_name, const Joints& q) const {
  auto j = impl_->model->getJoint(joint_name);
  if (!j) throw std::invalid_argument("no joint named " + joint_name);
  for (auto& [name, T] : link_poses(q))
    if (name == j->child_link_name) return T;
  throw std::invalid_argument("joint " + joint_name + " is not on the arm");
}

render::Scene Robot::visuals(const Joints& q) const {
  render::Scene scene;
  auto poses = link_poses(q);
  for (const auto& v : impl_->visuals)
    for (const auto& [name, T] : poses)
      if (name == v.link) {
        render::Primitive p = v.primitive;
        p.pose = T * v.primitive.pose;
        scene.push_back(p);
        break;
      }
  return scene;
}

IkResult Robot::ik(const Eigen::Isometry3d& target, const Joints& seed, double tol_m) const {
  Eigen::Matrix<double, 6, 1> L;
  L << 1, 1, 1, 0.5, 0.5, 0.5;  // weights: position (m) and orientation (rad)
  KDL::ChainIkSolverPos_LMA solver(impl_->chain, L, 1e-10, 1000, 1e-15);
  KDL::JntArray out(6);
  IkResult r;
  solver.CartToJnt(to_jnt(seed), to_kdl(target), out);
  for (int i = 0; i < 6; ++i) r.q[i] = out(i);
  Eigen::Isometry3d got = grip_pose(r.q);
  r.position_error = (got.translation() - target.translation()).norm();
  r.orientation_error = Eigen::AngleAxisd(got.linear().transpose() * target.linear()).angle();
  r.ok = r.position_error < tol_m && r.orientation_error < 1e-2;
  if (!r.ok) r.message = "unreachable: " + std::to_string(r.position_error * 1000) + " mm, " +
                         std::to_string(r.orientation_error) + " rad from the target";
  for (int i = 0; i < 6 && r.ok; ++i)
    if (r.q[i] < lower_[i] - 1e-9 || r.q[i] > upper_[i] + 1e-9) {
      r.ok = false;
      r.message = "joint " + joint_names_[i] + " = " + std::to_string(r.q[i]) + " rad is outside [" +
                  std::to_string(lower_[i]) + ", " + std::to_string(upper_[i]) + "]";
    }
  return r;
}

}  // namespace cslens::world
