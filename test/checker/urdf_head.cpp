// Reads a printer URDF with urdfdom, solves its prismatic joints for the tip and turns each moving link's collision shapes into triangles in tip-relative millimetres.
#include "checker/urdf_head.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace nps::check {
namespace {

constexpr double kMm = 1000.0;  // URDF lengths are metres
constexpr const char* kPackageUri = "package://nonplanar_slicer/";

using Triangles = std::vector<std::array<Vec3, 3>>;

struct Joint {
  std::string name, parent;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // mm
  bool prismatic = false;
  Vec3 axis = Vec3::Zero();
  std::string mimic;  // the joint it follows, empty for none
  double multiplier = 1.0, offset_mm = 0.0;
};

struct Kinematics {
  std::string root;
  std::map<std::string, Joint> joint_of_child;  // the joint above each link
  std::vector<std::string> free_joints;         // prismatic, not mimics: the solved values q

  double value(const Joint& j, const Eigen::VectorXd& q) const {
    if (!j.prismatic) return 0.0;
    const std::string& solved = j.mimic.empty() ? j.name : j.mimic;
    for (std::size_t i = 0; i < free_joints.size(); ++i)
      if (free_joints[i] == solved) {
        const double v = q[static_cast<Eigen::Index>(i)];
        return j.mimic.empty() ? v : j.multiplier * v + j.offset_mm;
      }
    return 0.0;
  }
  Eigen::Isometry3d in_root(const std::string& link, const Eigen::VectorXd& q) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (std::string at = link; at != root;) {
      const auto found = joint_of_child.find(at);
      if (found == joint_of_child.end()) break;
      Eigen::Isometry3d step = found->second.origin;
      step.translate(found->second.axis * value(found->second, q));
      pose = step * pose;
      at = found->second.parent;
    }
    return pose;
  }
  Eigen::Isometry3d on_bed(const std::string& link, const Eigen::VectorXd& q) const {
    return in_root(kBedLink, q).inverse() * in_root(link, q);
  }
  // Where 'link' is on the bed: p0 + B q (prismatic joints only, so exactly affine).
  void affine(const std::string& link, Vec3& p0, Eigen::MatrixXd& b) const {
    const auto n = static_cast<Eigen::Index>(free_joints.size());
    p0 = on_bed(link, Eigen::VectorXd::Zero(n)).translation();
    b.resize(3, n);
    for (Eigen::Index i = 0; i < n; ++i) b.col(i) = on_bed(link, Eigen::VectorXd::Unit(n, i)).translation() - p0;
  }
};

Eigen::Isometry3d to_mm(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z) * kMm;
  return t;
}

Kinematics read_joints(const urdf::ModelInterface& model, const std::string& source) {
  Kinematics k;
  k.root = model.getRoot()->name;
  for (const auto& [name, uj] : model.joints_) {
    if (uj->type != urdf::Joint::FIXED && uj->type != urdf::Joint::PRISMATIC)
      throw std::invalid_argument("printer URDF '" + source + "': joint '" + name +
                                  "' is neither fixed nor prismatic; the checker places the head with those only");
    Joint j;
    j.name = name;
    j.parent = uj->parent_link_name;
    j.origin = to_mm(uj->parent_to_joint_origin_transform);
    j.prismatic = uj->type == urdf::Joint::PRISMATIC;
    if (j.prismatic) {
      j.axis = Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
      if (j.axis.norm() < 1e-12)
        throw std::invalid_argument("printer URDF '" + source + "': prismatic joint '" + name + "' has no axis");
      j.axis.normalize();
      if (uj->mimic) {
        j.mimic = uj->mimic->joint_name;
        j.multiplier = uj->mimic->multiplier;
        j.offset_mm = uj->mimic->offset * kMm;
      } else {
        k.free_joints.push_back(name);
      }
    }
    k.joint_of_child[uj->child_link_name] = j;
  }
  return k;
}

void add_quad(Triangles& t, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  t.push_back({a, b, c});
  t.push_back({a, c, d});
}

Triangles box(const Vec3& size) {
  const Vec3 h = size / 2.0;
  const auto v = [&](int i) { return Vec3(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z()); };
  Triangles t;
  add_quad(t, v(0), v(1), v(3), v(2));
  add_quad(t, v(4), v(5), v(7), v(6));
  add_quad(t, v(0), v(1), v(5), v(4));
  add_quad(t, v(2), v(3), v(7), v(6));
  add_quad(t, v(0), v(2), v(6), v(4));
  add_quad(t, v(1), v(3), v(7), v(5));
  return t;
}

// A prism around the cylinder (its polygon's edges touch the circle), along local z.
Triangles cylinder(double radius, double length) {
  const int n = 64;
  const double r = radius / std::cos(M_PI / n), h = length / 2.0;
  Triangles t;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2.0 * M_PI * i / n, a1 = 2.0 * M_PI * (i + 1) / n;
    const Vec3 p0(r * std::cos(a0), r * std::sin(a0), 0.0), p1(r * std::cos(a1), r * std::sin(a1), 0.0);
    add_quad(t, p0 - Vec3(0, 0, h), p1 - Vec3(0, 0, h), p1 + Vec3(0, 0, h), p0 + Vec3(0, 0, h));
    t.push_back({Vec3(0, 0, -h), p0 - Vec3(0, 0, h), p1 - Vec3(0, 0, h)});
    t.push_back({Vec3(0, 0, h), p0 + Vec3(0, 0, h), p1 + Vec3(0, 0, h)});
  }
  return t;
}

// A latitude-longitude polyhedron grown until every face plane lies at least 'radius' out.
Triangles sphere(double radius) {
  const int lat = 16, lon = 32;
  const auto v = [&](int i, int j) {
    const double th = M_PI * i / lat, ph = 2.0 * M_PI * j / lon;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  Triangles t;
  for (int i = 0; i < lat; ++i)
    for (int j = 0; j < lon; ++j) {
      if (i > 0) t.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
      if (i + 1 < lat) t.push_back({v(i, j + 1), v(i + 1, j), v(i + 1, j + 1)});
    }
  double nearest = 1.0;
  for (const auto& f : t) {
    const Vec3 n = (f[1] - f[0]).cross(f[2] - f[0]).normalized();
    nearest = std::min(nearest, std::abs(n.dot(f[0])));
  }
  for (auto& f : t)
    for (Vec3& p : f) p *= radius / nearest;
  return t;
}

std::string mesh_path(const std::string& filename, const std::string& where, const std::string& urdf_dir,
                      const std::string& package_dir) {
  namespace fs = std::filesystem;
  fs::path path;
  if (filename.rfind(kPackageUri, 0) == 0)
    path = fs::path(package_dir) / filename.substr(std::string(kPackageUri).size());
  else if (filename.rfind("file://", 0) == 0)
    path = filename.substr(7);
  else if (filename.find("://") != std::string::npos)
    throw std::invalid_argument(where + ": mesh '" + filename + "' is neither " + kPackageUri +
                                "..., file://... nor a file path");
  else
    path = fs::path(urdf_dir) / filename;
  if (!fs::is_regular_file(path)) throw std::invalid_argument(where + ": mesh file '" + path.string() + "' does not exist");
  return path.string();
}

// Any mesh assimp reads (STL binary or ASCII, DAE, OBJ...), with its node transforms applied.
Triangles mesh(const std::string& path, const Vec3& scale, const std::string& where) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene) throw std::invalid_argument(where + ": mesh '" + path + "' does not load: " + importer.GetErrorString());
  Triangles t;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (mesh.mFaces[f].mNumIndices != 3) continue;  // points and lines have no underside
      std::array<Vec3, 3> tri;
      for (int c = 0; c < 3; ++c) {
        const aiVector3D& p = mesh.mVertices[mesh.mFaces[f].mIndices[c]];
        tri[static_cast<std::size_t>(c)] = Vec3(p.x, p.y, p.z).cwiseProduct(scale);
      }
      t.push_back(tri);
    }
  }
  if (t.empty()) throw std::invalid_argument(where + ": mesh '" + path + "' has no triangles");
  return t;
}

// The shape of one <collision> in its own frame, millimetres.
Triangles shape(const urdf::Geometry& g, const std::string& where, const std::string& urdf_dir,
                const std::string& package_dir) {
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(g).dim;
      return box(Vec3(d.x, d.y, d.z) * kMm);
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return cylinder(c.radius * kMm, c.length * kMm);
    }
    case urdf::Geometry::SPHERE: return sphere(static_cast<const urdf::Sphere&>(g).radius * kMm);
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      return mesh(mesh_path(m.filename, where, urdf_dir, package_dir), Vec3(m.scale.x, m.scale.y, m.scale.z) * kMm,
                  where);
    }
  }
  throw std::invalid_argument(where + ": geometry of unknown type");
}

bool near(double v, double want) { return std::abs(v - want) < 1e-6; }

}  // namespace

HeadModel read_urdf_head(const std::string& urdf_path, const std::string& package_dir) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw std::invalid_argument("printer URDF '" + urdf_path + "' cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) throw std::invalid_argument("printer URDF '" + urdf_path + "' does not parse as a URDF <robot>");
  for (const char* link : {kBedLink, kTipLink})
    if (!model->getLink(link))
      throw std::invalid_argument("printer URDF '" + urdf_path + "' has no link '" + link + "'; the checker needs '" +
                                  kBedLink + "' (the G-code origin) and '" + kTipLink + "' (the nozzle's tip)");
  const Kinematics k = read_joints(*model, urdf_path);
  Vec3 tip0;
  Eigen::MatrixXd a;
  k.affine(kTipLink, tip0, a);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
  cod.setThreshold(1e-9);
  if (a.cols() < 3 || cod.rank() < 3)
    throw std::invalid_argument("printer URDF '" + urdf_path + "': its prismatic joints do not move '" + kTipLink +
                                "' in x, y and z over '" + kBedLink + "'");
  const Eigen::MatrixXd solve = cod.pseudoInverse();  // tip offset -> joint values (least norm)

  HeadModel head;
  head.robot = model->getName();
  std::string dir = std::filesystem::path(urdf_path).parent_path().string();
  if (dir.empty()) dir = ".";
  for (const auto& [name, link] : model->links_) {
    std::vector<urdf::CollisionSharedPtr> collisions = link->collision_array;
    if (collisions.empty() && link->collision) collisions.push_back(link->collision);
    if (collisions.empty()) continue;
    Vec3 p0;
    Eigen::MatrixXd b;
    k.affine(name, p0, b);
    const Eigen::Matrix3d follow = b * solve;  // d(link on bed) / d(tip on bed)
    bool axis_follows[3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double v = follow(r, c);
        const bool ok = r == c ? (near(v, 0.0) || near(v, 1.0)) : near(v, 0.0);
        if (!ok)
          throw std::invalid_argument("printer URDF '" + urdf_path + "': link '" + name +
                                      "' moves with the tip neither rigidly nor not at all along each of x, y, z "
                                      "(a slanted or geared axis); the checker cannot place it");
        if (r == c) axis_follows[r] = near(v, 1.0);
      }
    if (!axis_follows[2]) {
      head.left_out.push_back(name + " (does not rise with the nozzle: it is on the bed's side)");
      continue;
    }
    HeadSolid solid;
    solid.link = name;
    solid.follows_x = axis_follows[0];
    solid.follows_y = axis_follows[1];
    const Eigen::Isometry3d link_on_bed = k.on_bed(name, Eigen::VectorXd::Zero(b.cols()));
    const std::string where = "printer URDF '" + urdf_path + "': link '" + name + "'";
    for (const auto& collision : collisions) {
      if (!collision || !collision->geometry) continue;
      const Eigen::Isometry3d place = link_on_bed * to_mm(collision->origin);
      for (auto tri : shape(*collision->geometry, where, dir, package_dir)) {
        for (Vec3& p : tri) {
          p = place * p;
          if (solid.follows_x) p.x() -= tip0.x();
          if (solid.follows_y) p.y() -= tip0.y();
          p.z() -= tip0.z();
        }
        solid.triangles.push_back(tri);
      }
    }
    if (!solid.triangles.empty()) head.solids.push_back(std::move(solid));
  }
  return head;
}

}  // namespace nps::check
