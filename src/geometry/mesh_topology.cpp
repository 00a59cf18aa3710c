// Edge topology of a TriangleMesh (neighbours, open and non-manifold edges) and facet orientation repair.
#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {
namespace {

// A facet side, from corner 'edge' to corner 'edge + 1', stored by its far vertex under its near
// (smaller-index) vertex.
struct HalfEdge {
  int other_vertex;
  int facet_edge;  // 3 * facet + edge, packed to keep the big array small
  int facet() const { return facet_edge / 3; }
  int edge() const { return facet_edge % 3; }
};

// True when facet 'g' runs edge a->b the same way as the facet that holds a->b: then one of the
// two is turned around.
bool runs_same_way(const std::array<int, 3>& g, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (g[static_cast<std::size_t>(k)] == a && g[static_cast<std::size_t>((k + 1) % 3)] == b) return true;
  return false;
}

// Turns facet 'f' around (swaps corners 1 and 2) and moves its neighbours to the matching edges.
void flip_facet(TriangleMesh& mesh, std::size_t f) {
  std::swap(mesh.facets[f][1], mesh.facets[f][2]);
  std::swap(mesh.neighbours[f][0], mesh.neighbours[f][2]);
}

// One edge-connected component's facets, each with its parity relative to the first facet
// (1: wound the other way), found breadth first without recursion so millions of facets fit.
struct Component {
  std::vector<int> facets;
  std::vector<char> parity;  // parallel to 'facets'
  bool conflicting = false;  // no assignment of orientations agrees along every edge
  bool closed = true;        // every edge has exactly one neighbour
};

Component collect_component(const TriangleMesh& mesh, int seed, std::vector<int>& slot_of) {
  Component c;
  c.facets.push_back(seed);
  c.parity.push_back(0);
  slot_of[static_cast<std::size_t>(seed)] = 0;
  for (std::size_t next = 0; next < c.facets.size(); ++next) {
    const std::size_t f = static_cast<std::size_t>(c.facets[next]);
    const char parity = c.parity[next];
    for (int e = 0; e < 3; ++e) {
      const int g = mesh.neighbours[f][static_cast<std::size_t>(e)];
      if (g < 0) {
        c.closed = false;
        continue;
      }
      const int a = mesh.facets[f][static_cast<std::size_t>(e)];
      const int b = mesh.facets[f][static_cast<std::size_t>((e + 1) % 3)];
      const char wanted = static_cast<char>(parity ^ (runs_same_way(mesh.facets[static_cast<std::size_t>(g)], a, b) ? 1 : 0));
      const int slot = slot_of[static_cast<std::size_t>(g)];
      if (slot < 0) {
        slot_of[static_cast<std::size_t>(g)] = static_cast<int>(c.facets.size());
        c.facets.push_back(g);
        c.parity.push_back(wanted);
      } else if (c.parity[static_cast<std::size_t>(slot)] != wanted) {
        c.conflicting = true;
      }
    }
  }
  return c;
}

double component_volume(const TriangleMesh& mesh, const Component& c) {
  const Vec3 origin = mesh.corner(static_cast<std::size_t>(c.facets.front()), 0);
  double six_volume = 0.0;
  for (int f : c.facets) {
    const std::size_t i = static_cast<std::size_t>(f);
    six_volume += (mesh.corner(i, 0) - origin).dot((mesh.corner(i, 1) - origin).cross(mesh.corner(i, 2) - origin));
  }
  return six_volume / 6.0;
}

}  // namespace

void build_neighbours(TriangleMesh& mesh, MeshReport* report) {
  const std::size_t vertex_count = mesh.vertices.size();
  // Half-edges bucketed by their smaller vertex (counting sort): linear time, no global sort.
  std::vector<int> bucket_start(vertex_count + 1, 0);
  for (const auto& f : mesh.facets)
    for (int e = 0; e < 3; ++e)
      ++bucket_start[static_cast<std::size_t>(std::min(f[static_cast<std::size_t>(e)], f[static_cast<std::size_t>((e + 1) % 3)])) + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<HalfEdge> half_edges(mesh.facets.size() * 3);
  std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
  for (std::size_t f = 0; f < mesh.facets.size(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = mesh.facets[f][static_cast<std::size_t>(e)];
      const int b = mesh.facets[f][static_cast<std::size_t>((e + 1) % 3)];
      half_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] =
          HalfEdge{std::max(a, b), static_cast<int>(3 * f) + e};
    }

  mesh.neighbours.assign(mesh.facets.size(), {-1, -1, -1});
  std::size_t open_edges = 0, non_manifold_edges = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto first = half_edges.begin() + bucket_start[v];
    const auto last = half_edges.begin() + bucket_start[v + 1];
    // A vertex has a handful of edges: sorting its bucket is cheap and keeps results deterministic.
    std::sort(first, last, [](const HalfEdge& p, const HalfEdge& q) {
      return p.other_vertex != q.other_vertex ? p.other_vertex < q.other_vertex : p.facet_edge < q.facet_edge;
    });
    for (auto run = first; run != last;) {
      auto run_end = run;
      while (run_end != last && run_end->other_vertex == run->other_vertex) ++run_end;
      const auto users = run_end - run;
      if (users == 1) {
        ++open_edges;
      } else if (users == 2) {
        mesh.neighbours[static_cast<std::size_t>(run[0].facet())][static_cast<std::size_t>(run[0].edge())] = run[1].facet();
        mesh.neighbours[static_cast<std::size_t>(run[1].facet())][static_cast<std::size_t>(run[1].edge())] = run[0].facet();
      } else {
        ++non_manifold_edges;
      }
      run = run_end;
    }
  }
  if (report) {
    report->open_edges = open_edges;
    report->non_manifold_edges = non_manifold_edges;
  }
}

void repair_orientation(TriangleMesh& mesh, MeshReport* report) {
  std::vector<int> slot_of(mesh.facets.size(), -1);
  std::size_t flipped = 0, repaired = 0, unresolved_components = 0;
  std::size_t inside_out_components = 0, inside_out_facets = 0;
  for (std::size_t seed = 0; seed < mesh.facets.size(); ++seed) {
    if (slot_of[seed] >= 0) continue;
    const Component c = collect_component(mesh, static_cast<int>(seed), slot_of);
    const std::size_t odd = static_cast<std::size_t>(std::count(c.parity.begin(), c.parity.end(), 1));
    // The majority orientation wins; on a tie the seed's side wins and the volume test decides.
    const char minority = odd > c.facets.size() - odd ? 0 : 1;
    const std::size_t minority_count = minority == 1 ? odd : c.facets.size() - odd;
    flipped += minority_count;
    if (c.conflicting) {
      ++unresolved_components;
      continue;
    }
    for (std::size_t i = 0; i < c.facets.size(); ++i)
      if (c.parity[i] == minority) flip_facet(mesh, static_cast<std::size_t>(c.facets[i]));
    repaired += minority_count;
    if (c.closed && component_volume(mesh, c) < 0.0) {
      for (int f : c.facets) flip_facet(mesh, static_cast<std::size_t>(f));
      ++inside_out_components;
      inside_out_facets += c.facets.size();
    }
  }
  if (!report) return;
  report->flipped_facets += flipped;
  report->flipped_facets_repaired += repaired;
  if (repaired > 0)
    report->repairs.push_back("turned " + std::to_string(repaired) +
                              " facets around to agree with their neighbours");
  if (inside_out_components > 0)
    report->repairs.push_back("turned " + std::to_string(inside_out_components) +
                              " inside-out closed parts outward (" + std::to_string(inside_out_facets) + " facets)");
  if (unresolved_components > 0)
    report->repairs.push_back("could not orient " + std::to_string(unresolved_components) +
                              " parts: their facets cannot agree along every edge (non-orientable)");
}

}  // namespace nps
