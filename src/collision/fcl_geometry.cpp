// Turns a printer collision shape into its FCL geometry, in millimetres: the only place that knows FCL shape types.
#include "nonplanar_slicer/collision/fcl_geometry.hpp"

#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace nps {
namespace {

// URDF mesh files are in metres (times the URDF scale); the collision check works in mm.
std::shared_ptr<fcl::CollisionGeometryd> make_mesh_model(const CollisionShape& shape) {
  const FacetSoup soup = read_mesh_file(shape.mesh_path);
  if (soup.facets.empty())
    throw InputError("printer mesh '" + shape.mesh_path + "' has no facets; a collision mesh needs at least one");
  const Vec3 scale_mm = shape.mesh_scale * 1000.0;
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  vertices.reserve(soup.facets.size() * 3);
  triangles.reserve(soup.facets.size());
  for (const auto& facet : soup.facets) {
    const std::size_t first = vertices.size();
    for (const Vec3f& corner : facet) vertices.push_back(corner.cast<double>().cwiseProduct(scale_mm));
    triangles.emplace_back(first, first + 1, first + 2);
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> to_fcl_geometry(const CollisionShape& shape) {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  switch (shape.type) {
    case CollisionShape::Type::Box:
      geometry = std::make_shared<fcl::Boxd>(shape.box_size_mm);
      break;
    case CollisionShape::Type::Cylinder:
      // FCL cylinders, like URDF ones, are centred on their origin along z.
      geometry = std::make_shared<fcl::Cylinderd>(shape.radius_mm, shape.length_mm);
      break;
    case CollisionShape::Type::Sphere:
      geometry = std::make_shared<fcl::Sphered>(shape.radius_mm);
      break;
    case CollisionShape::Type::Mesh:
      geometry = make_mesh_model(shape);
      break;
  }
  geometry->computeLocalAABB();
  return geometry;
}

}  // namespace nps
