// Places a part on the bed: scale, rotate about its centre, centre or translate, set down on z = 0.
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {
namespace {

double radians(double degrees) { return degrees * M_PI / 180.0; }

void check_finite(const Vec3& value, const std::string& name) {
  if (!value.allFinite())
    throw InputError("placement " + name + " must be finite numbers; got a NaN or infinite value");
}

}  // namespace

void place_mesh(TriangleMesh& mesh, const Placement& placement, const Vec2& bed_size_mm) {
  if (!std::isfinite(placement.scale) || placement.scale <= 0.0)
    throw InputError("placement scale " + std::to_string(placement.scale) +
                     " is not allowed; the scale must be a finite number greater than 0");
  check_finite(placement.rotation_deg, "rotation_deg");
  check_finite(placement.translation_mm, "translation_mm");
  if (mesh.vertices.empty()) return;

  for (Vec3& v : mesh.vertices) v *= placement.scale;

  if (!placement.rotation_deg.isZero(0.0)) {
    // X first, then Y, then Z: the rightmost factor acts first.
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(radians(placement.rotation_deg.z()), Vec3::UnitZ()) *
         Eigen::AngleAxisd(radians(placement.rotation_deg.y()), Vec3::UnitY()) *
         Eigen::AngleAxisd(radians(placement.rotation_deg.x()), Vec3::UnitX()))
            .toRotationMatrix();
    const BoundingBox3 box = mesh.bounds();
    const Vec3 centre = 0.5 * (box.min + box.max);
    for (Vec3& v : mesh.vertices) v = centre + rotation * (v - centre);
  }

  const BoundingBox3 box = mesh.bounds();
  Vec3 shift = Vec3::Zero();
  if (placement.center_on_bed) {
    shift.x() = 0.5 * bed_size_mm.x() - 0.5 * (box.min.x() + box.max.x());
    shift.y() = 0.5 * bed_size_mm.y() - 0.5 * (box.min.y() + box.max.y());
  } else {
    shift.x() = placement.translation_mm.x();
    shift.y() = placement.translation_mm.y();
  }
  // Whatever was asked, the part rests on the bed.
  shift.z() = -box.min.z();
  for (Vec3& v : mesh.vertices) v += shift;

  compute_facet_normals(mesh);
}

}  // namespace nps
