// Polygon operations over Clipper; the suffix names the result type (_ex: ExPolygons, _pl: polylines).
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

// Flattens ExPolygons to their contours and holes.
Polygons to_polygons(const ExPolygons& expolygons);
Polygons to_polygons(const ExPolygon& expolygon);

// Boolean operations (non-zero fill of the inputs).
ExPolygons union_ex(const Polygons& subject);
ExPolygons union_ex(const ExPolygons& subject);
ExPolygons union_ex(const ExPolygons& a, const ExPolygons& b);
ExPolygons diff_ex(const ExPolygons& subject, const ExPolygons& clip);
ExPolygons intersection_ex(const ExPolygons& subject, const ExPolygons& clip);
// Builds ExPolygons from closed loops under the even-odd rule (a slice's raw contours).
ExPolygons union_even_odd_ex(const Polygons& loops);

// Grows (delta > 0) or shrinks (delta < 0) by 'delta' units with mitered corners.
ExPolygons offset_ex(const ExPolygons& expolygons, coord_t delta);
Polygons offset(const ExPolygons& expolygons, coord_t delta);
// Shrinks by 'shrink' then grows by 'grow': removes parts thinner than 2 * shrink.
ExPolygons opening_ex(const ExPolygons& expolygons, coord_t shrink, coord_t grow);

// The parts of open 'polylines' inside 'clip'.
Polylines intersection_pl(const Polylines& polylines, const ExPolygons& clip);

// Areas in mm^2 (holes subtract).
double area_mm2(const Polygon& polygon);  // signed: positive counter-clockwise
double area_mm2(const ExPolygon& expolygon);
double area_mm2(const ExPolygons& expolygons);

// True when 'point' is inside 'expolygon' (on the boundary counts as inside).
bool contains(const ExPolygon& expolygon, const Point& point);
bool contains(const ExPolygons& expolygons, const Point& point);

// Distance in units from 'point' to the nearest boundary edge of 'expolygons'.
double distance_to_boundary(const ExPolygons& expolygons, const Point& point);

// Convex hull of 'points' (counter-clockwise).
Polygon convex_hull(Polygon points);

// Douglas-Peucker simplification keeping the end points; 'tolerance' in units.
Polyline simplify_polyline(const Polyline& polyline, coord_t tolerance);
// The same for a closed loop (keeps at least 3 points).
Polygon simplify_polygon(const Polygon& polygon, coord_t tolerance);

// Simplifies every loop of 'expolygons' (Douglas-Peucker); loops that collapse are dropped and
// the result is cleaned by a union, so simplification cannot leave self-intersections.
ExPolygons simplify_ex(const ExPolygons& expolygons, coord_t tolerance);

double length_mm(const Polyline& polyline, bool closed);

// The islands of 'expolygons' whose box comes within 'margin' (units) of the box of 'near': a
// cheap first cut before a boolean operation that only the parts near 'near' can change.
ExPolygons islands_near(const ExPolygons& expolygons, const ExPolygons& near, coord_t margin);

// Douglas-Peucker in 3D (millimetres), keeping the end points: drops the points that lie
// within 'tolerance_mm' of the simplified path.
std::vector<Vec3> simplify_path_3d(const std::vector<Vec3>& path, double tolerance_mm);

}  // namespace nps
