// A serial arm from URDF in Orocos KDL: chain, limits, forward and inverse kinematics.
#include "nonplanar_slicer/arm/arm_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

constexpr double kPositionTolerance_m = 1e-5;
constexpr double kAngleTolerance_rad = 1e-4;

Eigen::Isometry3d ToEigen(const KDL::Frame& f) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = f.M(r, c);
    pose.translation()(r) = f.p(r);
  }
  return pose;
}

KDL::Frame ToKdl(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& m = pose.linear();
  return KDL::Frame(KDL::Rotation(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)),
                    KDL::Vector(pose.translation().x(), pose.translation().y(), pose.translation().z()));
}

KDL::JntArray ToKdl(const Eigen::VectorXd& q) {
  KDL::JntArray out(static_cast<unsigned>(q.size()));
  out.data = q;
  return out;
}

// The box, cylinder and sphere collision elements of 'link' in millimetres.
std::vector<CollisionShape> CollisionShapesOf(const urdf::LinkConstSharedPtr& link, const std::string& source) {
  std::vector<CollisionShape> shapes;
  if (!link) return shapes;
  for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
    if (!collision || !collision->geometry) continue;
    CollisionShape shape;
    const urdf::Pose& o = collision->origin;
    double x, y, z, w;
    o.rotation.getQuaternion(x, y, z, w);
    shape.origin = Eigen::Translation3d(o.position.x * 1e3, o.position.y * 1e3, o.position.z * 1e3) *
                   Eigen::Quaterniond(w, x, y, z);
    switch (collision->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
        shape.type = CollisionShape::Type::Box;
        shape.box_size_mm = Vec3(box.dim.x, box.dim.y, box.dim.z) * 1e3;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision->geometry);
        shape.type = CollisionShape::Type::Cylinder;
        shape.radius_mm = cylinder.radius * 1e3;
        shape.length_mm = cylinder.length * 1e3;
        break;
      }
      case urdf::Geometry::SPHERE:
        shape.type = CollisionShape::Type::Sphere;
        shape.radius_mm = static_cast<const urdf::Sphere&>(*collision->geometry).radius * 1e3;
        break;
      default:
        throw InputError(source + ": link '" + link->name +
                         "' has a mesh collision element; the arm's links take boxes, cylinders and spheres");
    }
    shapes.push_back(shape);
  }
  return shapes;
}

}  // namespace

struct ArmModel::Kdl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian;
};

ArmModel::ArmModel(const std::string& urdf, const std::string& source, const std::string& base_link,
                   const std::string& tip_link)
    : base_link_(base_link), tip_link_(tip_link), kdl_(std::make_unique<Kdl>()) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf);
  if (!model) throw InputError(source + ": is not URDF that parses; give a robot description of the arm");
  name_ = model->getName();
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree)) {
    throw InputError(source + ": KDL cannot build a kinematic tree from this URDF");
  }
  if (!tree.getChain(base_link, tip_link, kdl_->chain)) {
    throw InputError(source + ": has no chain of links from '" + base_link + "' to '" + tip_link +
                     "'; the arm's URDF needs both links, the tip below the base");
  }
  for (const KDL::Segment& segment : kdl_->chain.segments) {
    chain_links_.push_back(segment.getName());
    link_shapes_.push_back(CollisionShapesOf(model->getLink(segment.getName()), source));
    if (segment.getJoint().getType() == KDL::Joint::None) continue;
    const std::string& joint_name = segment.getJoint().getName();
    const urdf::JointConstSharedPtr joint = model->getJoint(joint_name);
    if (!joint || !joint->limits || joint->type == urdf::Joint::CONTINUOUS) {
      throw InputError(source + ": joint '" + joint_name +
                       "' has no <limit lower upper velocity>; an arm joint needs its range and speed "
                       "(a continuous joint is not allowed)");
    }
    if (!(joint->limits->velocity > 0.0) || !(joint->limits->upper > joint->limits->lower)) {
      throw InputError(source + ": joint '" + joint_name + "' has limits [" + std::to_string(joint->limits->lower) +
                       ", " + std::to_string(joint->limits->upper) + "] and velocity " +
                       std::to_string(joint->limits->velocity) + "; lower < upper and velocity > 0 are needed");
    }
    joints_.push_back({joint_name, joint->limits->lower, joint->limits->upper, joint->limits->velocity});
  }
  if (joints_.empty()) throw InputError(source + ": the chain from '" + base_link + "' to '" + tip_link + "' has no moving joint");
  kdl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(kdl_->chain);
  // An angle error weighs as its arc at 0.1 m (the tool's length); E is the squared weighted
  // error, so 1e-12 stops at about 1e-6 m: well inside the tolerances solve() checks.
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1;
  kdl_->ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(kdl_->chain, weights, 1e-12, 500, 1e-15);
  kdl_->jacobian = std::make_unique<KDL::ChainJntToJacSolver>(kdl_->chain);
}

ArmModel::~ArmModel() = default;
ArmModel::ArmModel(ArmModel&&) noexcept = default;
ArmModel& ArmModel::operator=(ArmModel&&) noexcept = default;

ArmModel ArmModel::from_file(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) throw InputError("arm URDF '" + path + "': cannot be read; give the path of the arm's URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return ArmModel(text.str(), "arm URDF '" + path + "'", base_link, tip_link);
}

Eigen::Isometry3d ArmModel::tip_pose(const Eigen::VectorXd& q) const {
  KDL::Frame frame;
  kdl_->fk->JntToCart(ToKdl(q), frame);
  return ToEigen(frame);
}

std::vector<Eigen::Isometry3d> ArmModel::link_poses(const Eigen::VectorXd& q) const {
  const KDL::JntArray joints = ToKdl(q);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(chain_links_.size());
  for (std::size_t i = 0; i < chain_links_.size(); ++i) {
    KDL::Frame frame;
    kdl_->fk->JntToCart(joints, frame, static_cast<int>(i) + 1);
    poses.push_back(ToEigen(frame));
  }
  return poses;
}

double ArmModel::manipulability(const Eigen::VectorXd& q) const {
  KDL::Jacobian jacobian(static_cast<unsigned>(dof()));
  kdl_->jacobian->JntToJac(ToKdl(q), jacobian);
  const Eigen::MatrixXd jjt = jacobian.data * jacobian.data.transpose();
  return std::sqrt(std::max(0.0, jjt.determinant()));
}

bool ArmModel::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, Eigen::VectorXd* q) const {
  KDL::JntArray out(static_cast<unsigned>(dof()));
  kdl_->ik->CartToJnt(ToKdl(seed), ToKdl(target), out);
  *q = out.data;
  // Judged by the forward kinematics, not by the solver's return code: only the pose counts.
  const Eigen::Isometry3d reached = tip_pose(*q);
  const double position_error = (reached.translation() - target.translation()).norm();
  const double angle_error = Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle();
  return position_error <= kPositionTolerance_m && angle_error <= kAngleTolerance_rad;
}

bool ArmModel::within_limits(const Eigen::VectorXd& q) const {
  for (std::size_t j = 0; j < dof(); ++j) {
    if (q(j) < joints_[j].lower_rad || q(j) > joints_[j].upper_rad) return false;
  }
  return true;
}

}  // namespace nps
