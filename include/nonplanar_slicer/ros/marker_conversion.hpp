// rviz markers of a slice: 3D toolpaths per layer and feature, travels, candidate surfaces.
#pragma once

#include <cstddef>
#include <string>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nonplanar_slicer {

// The marker namespace of 'path': "perimeter", "external_perimeter", "infill", "solid", "top",
// "nonplanar_top" (a nonplanar path of the top role), "nonplanar_solid" (any other nonplanar
// path), "skirt_brim" or "gap_fill".
std::string FeatureNamespace(const nps::ExtrusionPath& path);

// Builds the markers of 'result' in 'frame_id' (points in metres): first a DELETEALL, then one
// LINE_LIST per layer and feature (ns = feature, id = layer index, scale.x = line width in m),
// one LINE_LIST per layer of travels (ns "travel": straight segments from each path's end to
// the next path's start), and one LINE_LIST per candidate surface (ns "surfaces", id = surface
// id; the projection's edges at z_max; green accepted, yellow clipped, red rejected), the URDF
// head's collisions (ns "collisions": SPHERE_LIST id 0 of the material points hit, id 1 of the
// nozzle positions that hit) and the printed volume of the head review (ns "printed_volume":
// one CUBE_LIST). When the points would exceed 'max_points', travels are decimated first, then
// dropped.
visualization_msgs::MarkerArray ToToolpathMarkers(const nps::SliceResult& result,
                                                  const std::string& frame_id,
                                                  const ros::Time& stamp,
                                                  std::size_t max_points = 2000000);

}  // namespace nonplanar_slicer
