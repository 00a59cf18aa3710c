// rviz markers of a slice (mm in the core, metres in the messages).
#include "nonplanar_slicer/ros/marker_conversion.hpp"

#include <algorithm>
#include <map>
#include <vector>

#include <geometry_msgs/Point.h>
#include <std_msgs/ColorRGBA.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nonplanar_slicer {
namespace {

constexpr double kMmToM = 1e-3;
constexpr double kScaledToM = 1e-6;  // polygons: 1 unit = 1 um

std_msgs::ColorRGBA Rgba(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

std_msgs::ColorRGBA FeatureColor(const std::string& ns) {
  if (ns == "external_perimeter") return Rgba(1.0f, 0.5f, 0.0f);
  if (ns == "perimeter") return Rgba(1.0f, 0.9f, 0.3f);
  if (ns == "infill") return Rgba(0.7f, 0.2f, 0.2f);
  if (ns == "solid") return Rgba(0.6f, 0.2f, 0.8f);
  if (ns == "top") return Rgba(0.9f, 0.2f, 0.2f);
  if (ns == "nonplanar_top") return Rgba(0.0f, 0.8f, 1.0f);
  if (ns == "nonplanar_solid") return Rgba(0.0f, 0.4f, 0.9f);
  if (ns == "skirt_brim") return Rgba(0.0f, 0.6f, 0.5f);
  if (ns == "gap_fill") return Rgba(1.0f, 1.0f, 1.0f);
  if (ns == "support") return Rgba(0.3f, 0.9f, 0.3f);
  if (ns == "bridge") return Rgba(0.3f, 0.5f, 1.0f);
  if (ns == "overhang_perimeter") return Rgba(0.1f, 0.2f, 0.9f);
  if (ns == "travel") return Rgba(0.5f, 0.5f, 0.5f, 0.4f);
  return Rgba(0.8f, 0.8f, 0.8f);
}

geometry_msgs::Point ToPoint(const nps::Vec3& p) {
  geometry_msgs::Point q;
  q.x = p.x() * kMmToM;
  q.y = p.y() * kMmToM;
  q.z = p.z() * kMmToM;
  return q;
}

visualization_msgs::Marker LineList(const std::string& frame_id, const ros::Time& stamp,
                                    const std::string& ns, int id, double width_m) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::LINE_LIST;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = width_m;
  m.color = FeatureColor(ns);
  m.frame_locked = false;
  return m;
}

void AddRing(const nps::Polygon& ring, double z_m, visualization_msgs::Marker& m) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& a = ring[i];
    const auto& b = ring[(i + 1) % ring.size()];
    geometry_msgs::Point pa, pb;
    pa.x = static_cast<double>(a.X) * kScaledToM;
    pa.y = static_cast<double>(a.Y) * kScaledToM;
    pb.x = static_cast<double>(b.X) * kScaledToM;
    pb.y = static_cast<double>(b.Y) * kScaledToM;
    pa.z = pb.z = z_m;
    m.points.push_back(pa);
    m.points.push_back(pb);
  }
}

}  // namespace

std::string FeatureNamespace(const nps::ExtrusionPath& path) {
  using nps::ExtrusionRole;
  if (path.nonplanar && path.role != ExtrusionRole::Ironing) {
    return path.role == ExtrusionRole::TopSolidInfill ? "nonplanar_top" : "nonplanar_solid";
  }
  switch (path.role) {
    case ExtrusionRole::ExternalPerimeter: return "external_perimeter";
    case ExtrusionRole::Perimeter: return "perimeter";
    case ExtrusionRole::GapFill: return "gap_fill";
    case ExtrusionRole::InternalInfill: return "infill";
    case ExtrusionRole::SolidInfill:
    case ExtrusionRole::BottomSolidInfill: return "solid";
    case ExtrusionRole::TopSolidInfill: return "top";
    case ExtrusionRole::Skirt:
    case ExtrusionRole::Brim: return "skirt_brim";
    case ExtrusionRole::Ironing: return "ironing";
    case ExtrusionRole::BridgeInfill: return "bridge";
    case ExtrusionRole::OverhangPerimeter: return "overhang_perimeter";
    case ExtrusionRole::SupportMaterial:
    case ExtrusionRole::SupportInterface: return "support";
  }
  return "perimeter";
}

visualization_msgs::MarkerArray ToToolpathMarkers(const nps::SliceResult& result,
                                                  const std::string& frame_id,
                                                  const ros::Time& stamp, std::size_t max_points) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.pose.orientation.w = 1.0;
  array.markers.push_back(clear);

  // Extrusions: one LINE_LIST per layer and feature; width = widest path of the feature.
  std::size_t extrusion_points = 0;
  std::vector<visualization_msgs::Marker> travels;
  std::size_t travel_points = 0;
  for (const nps::LayerToolpaths& layer : result.toolpaths) {
    std::map<std::string, visualization_msgs::Marker> features;
    visualization_msgs::Marker travel = LineList(frame_id, stamp, "travel", layer.index, 0.0001);
    const nps::ExtrusionPath* previous = nullptr;
    for (const nps::ExtrusionPath& path : layer.paths) {
      if (path.points.empty()) continue;
      if (previous != nullptr) {
        travel.points.push_back(ToPoint(previous->points.back()));
        travel.points.push_back(ToPoint(path.points.front()));
      }
      previous = &path;
      if (path.points.size() < 2) continue;
      const std::string ns = FeatureNamespace(path);
      auto it = features.find(ns);
      if (it == features.end()) {
        it = features.emplace(ns, LineList(frame_id, stamp, ns, layer.index, path.width_mm * kMmToM)).first;
      }
      visualization_msgs::Marker& m = it->second;
      m.scale.x = std::max(m.scale.x, path.width_mm * kMmToM);
      for (std::size_t i = 1; i < path.points.size(); ++i) {
        m.points.push_back(ToPoint(path.points[i - 1]));
        m.points.push_back(ToPoint(path.points[i]));
      }
    }
    for (auto& entry : features) {
      extrusion_points += entry.second.points.size();
      array.markers.push_back(std::move(entry.second));
    }
    if (!travel.points.empty()) {
      travel_points += travel.points.size();
      travels.push_back(std::move(travel));
    }
  }

  // Candidate surfaces: the outlines at the surface's top, the part printed nonplanar (green)
  // apart from what the head cannot reach (orange: clipped away) or a rejected surface (red).
  for (const nps::NonplanarSurface& surface : result.surfaces) {
    const double z_m = surface.z_max_mm * kMmToM;
    auto add_outline = [&](const nps::ExPolygons& outline, int id, const std_msgs::ColorRGBA& color) {
      visualization_msgs::Marker m = LineList(frame_id, stamp, "surfaces", id, 0.0003);
      m.color = color;
      for (const nps::ExPolygon& ex : outline) {
        AddRing(ex.contour, z_m, m);
        for (const nps::Polygon& hole : ex.holes) AddRing(hole, z_m, m);
      }
      extrusion_points += m.points.size();
      if (!m.points.empty()) array.markers.push_back(std::move(m));
    };
    if (surface.verdict == nps::SurfaceVerdict::Rejected) {
      add_outline(surface.found_projection, 2 * surface.id, Rgba(1.0f, 0.0f, 0.0f));
      continue;
    }
    add_outline(surface.projection, 2 * surface.id, Rgba(0.0f, 1.0f, 0.0f));
    if (surface.verdict == nps::SurfaceVerdict::Clipped)
      add_outline(nps::diff_ex(surface.found_projection, surface.projection), 2 * surface.id + 1,
                  Rgba(1.0f, 0.5f, 0.0f));
  }

  // What the URDF head hit: the material touched (red) and the nozzle tip then (orange).
  if (!result.head_collisions.empty()) {
    visualization_msgs::Marker contacts = LineList(frame_id, stamp, "collisions", 0, 0.0015);
    contacts.type = visualization_msgs::Marker::SPHERE_LIST;
    contacts.scale.y = contacts.scale.z = contacts.scale.x;
    contacts.color = Rgba(1.0f, 0.0f, 0.0f);
    visualization_msgs::Marker tips = contacts;
    tips.id = 1;
    tips.scale.x = tips.scale.y = tips.scale.z = 0.0008;
    tips.color = Rgba(1.0f, 0.5f, 0.0f);
    for (const nps::HeadCollision& c : result.head_collisions) {
      contacts.points.push_back(ToPoint(c.contact_mm));
      for (const nps::Vec3& tip : c.all_tips_mm) tips.points.push_back(ToPoint(tip));
    }
    extrusion_points += contacts.points.size() + tips.points.size();
    array.markers.push_back(std::move(contacts));
    array.markers.push_back(std::move(tips));
  }

  // The printed volume the head review tested against, as cubes.
  if (!result.printed_volume.centres_mm.empty()) {
    visualization_msgs::Marker cubes = LineList(frame_id, stamp, "printed_volume", 0, 0.0);
    cubes.type = visualization_msgs::Marker::CUBE_LIST;
    cubes.scale.x = cubes.scale.y = cubes.scale.z = result.printed_volume.edge_mm * kMmToM;
    cubes.color = Rgba(0.6f, 0.6f, 0.6f, 0.5f);
    for (const nps::Vec3& c : result.printed_volume.centres_mm) cubes.points.push_back(ToPoint(c));
    extrusion_points += cubes.points.size();
    array.markers.push_back(std::move(cubes));
  }

  // Travels last, decimated (every n-th segment) when the total would be too large.
  const std::size_t budget = max_points > extrusion_points ? max_points - extrusion_points : 0;
  std::size_t step = 1;
  if (travel_points > budget) step = budget == 0 ? 0 : (travel_points + budget - 1) / budget;
  if (step == 0) return array;
  for (visualization_msgs::Marker& travel : travels) {
    if (step > 1) {
      std::vector<geometry_msgs::Point> kept;
      const std::size_t segments = travel.points.size() / 2;
      for (std::size_t s = 0; s < segments; s += step) {
        kept.push_back(travel.points[2 * s]);
        kept.push_back(travel.points[2 * s + 1]);
      }
      travel.points.swap(kept);
    }
    if (!travel.points.empty()) array.markers.push_back(std::move(travel));
  }
  return array;
}

}  // namespace nonplanar_slicer
