// Conversions between ROS messages (SI units) and the core's types (millimetres, degrees).
#pragma once

#include <geometry_msgs/Pose.h>
#include <shape_msgs/Mesh.h>

#include "nonplanar_slicer/Slice.h"
#include "nonplanar_slicer/SurfaceReport.h"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace nonplanar_slicer {

// Converts 'mesh' (metres) to facets in millimetres. Throws nps::InputError naming 'source'
// when a triangle refers to a vertex that does not exist or the mesh has no triangles.
nps::FacetSoup ToFacetSoup(const shape_msgs::Mesh& mesh, const std::string& source);

// Converts 'mesh' (metres) to a built (merged, oriented) mesh in millimetres; fills 'report'.
nps::TriangleMesh ToTriangleMesh(const shape_msgs::Mesh& mesh, const std::string& source,
                                 nps::MeshReport* report);

// Returns true when 'pose' is the identity or the all-zero default of an empty field.
bool IsIdentityOrEmpty(const geometry_msgs::Pose& pose);

// Applies 'pose' (part in print_bed) to the placement options of 'config': the identity keeps
// the config's placement (centred on the bed by default); any other pose turns off
// center_on_bed, rotates the part about its centre by the pose's roll, pitch and yaw and
// shifts it by the pose's x and y (m -> mm). The part always rests on the bed (z is ignored).
void ApplyMeshPose(const geometry_msgs::Pose& pose, nps::PrintConfig& config);

// Converts 'surface' (mm, mm^2, degrees) to its report (m, m^2, rad).
SurfaceReport ToSurfaceReport(const nps::NonplanarSurface& surface);

// Fills the result fields of 'response' (counts, surfaces, estimates in SI units) from
// 'result'; leaves success, message, job_id, gcode_path and gcode alone.
void FillSliceResponse(const nps::SliceResult& result, Slice::Response& response);

}  // namespace nonplanar_slicer
