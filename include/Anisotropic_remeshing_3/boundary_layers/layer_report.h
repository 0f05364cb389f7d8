// Anisotropic_remeshing_3 — boundary layers: what generate_boundary_layers()
// (boundary_layers.h) is asked (Boundary_layer_options) and what it reports
// (Boundary_layer_report, one Boundary_layer_stop per stopped column).
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_REPORT_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_REPORT_H

#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// How a layer is inserted (see the file comment).
enum class Boundary_layer_method {
  prisms,  ///< the front advances: each layer is a sheet of prisms (3 tets each) on the previous one
  paper    ///< the paper's: a point per column, splitting the edge going up, then edge removal
};

struct Boundary_layer_options {
  std::vector<int> body;            ///< the body's patch ids (required)
  Boundary_layer_method method = Boundary_layer_method::prisms;
  Boundary_layer_law law;           ///< h0, growth, and the number of layers (≥ 1)
  double hmax = 0.0;                ///< M_bl's largest size (0: the bounding-box diagonal)
  double max_angle_degrees = 60.0;  ///< an edge split for the column is at most this far from ∇Φ
  double min_gradient = 0.1;        ///< ‖∇Φ‖ below this: no direction (the medial axis), the column stops
  double max_split_parameter = 0.5; ///< the new point is at most this far along its edge, or along the room above
  double collision_tolerance = 0.2; ///< |Φ(target) − y_k| ≤ this · y_k
  int swap_passes = 4;              ///< rounds of edge removal and re-alignment per layer
  /// Method prisms: the swaps after every layer, not only after the last.
  /// Off by default: their tets, flat along the body and joining tops
  /// across several front triangles, are inverted by the next layer's
  /// points, and the columns stopped there (measured in
  /// doc/boundary_layers.md, "No stopped columns").
  bool swap_every_layer = false;
  /// Method prisms: first split, at its midpoint, every interior edge whose
  /// two ends are body vertices (repeated while such edges remain, at most 4
  /// rounds). A tet holding only body vertices (across a sharp trailing edge,
  /// around a convex ridge) leaves no vertex of the mesh above to push out of
  /// the way of the front: with the split it has one.
  bool split_body_edges = true;
  int pushes_per_layer = 3;
  /// Method prisms: a column whose root is on walls that are not body (the
  /// body's rim on a symmetry plane, an outflow plane), planar around the
  /// root, slides on them (its direction projected on them); else it stops
  /// at the rim.
  bool slide_on_planar_walls = true;
  /// Columns at ridges and corners of the body along the angle-weighted mean
  /// of the body triangles' normals there (else the L2-projected ∇Φ).
  bool ridge_pseudo_normal = true;  ///< method prisms: times a vertex of the mesh above may be pushed, per layer
  /// Method prisms: the neighbours of a stopped column taper: a column d
  /// front edges away from one that stopped with j layers gets at most
  /// j + d layers, so neighbouring columns differ by at most one layer (no
  /// step), at the price of shorter columns around each stop.
  bool taper_stopped_columns = false;
  /// Method prisms: where pushing the mesh above does not make room for a
  /// layer, re-mesh it there (make_room_above: the blocking vertices
  /// collapsed away from the column tops by the engine's collapse) and try
  /// the layer again, at most `remesh_rounds_per_layer` times per layer.
  bool remesh_above = true;
  int remesh_rounds_per_layer = 32;  ///< see remesh_above
};

/// Where and why a column stopped.
struct Boundary_layer_stop {
  int layer = 0;  ///< the layer that could not be inserted (1-based)
  Index body_vertex = invalid_index;
  Vector_3 point = Vector_3::Zero();  ///< the column's top when it stopped
  std::string reason;
};

struct Boundary_layer_report {
  int layers_requested = 0;
  int layers_complete = 0;  ///< layers inserted at every column
  std::size_t columns = 0;  ///< body vertices
  std::vector<std::size_t> inserted;  ///< per layer, the points inserted
  std::vector<std::size_t> split_on_edge;     ///< per layer, the points inserted by splitting an edge going up
  std::vector<std::size_t> inserted_in_star;  ///< per layer, the points inserted in the star of the column's top
  std::vector<std::size_t> prism_tets;        ///< per layer, the tets of its prisms (method prisms)
  std::size_t tets_before = 0, tets_after = 0, vertices_before = 0, vertices_after = 0;
  std::size_t swaps = 0;
  std::size_t pushed_rounds = 0;  ///< method prisms: retries after pushing the mesh above away
  std::size_t remeshed_rounds = 0;  ///< method prisms: retries after re-meshing the mesh above (remesh_above)
  std::size_t moved_off_plane_above = 0;  ///< method prisms: moves of vertices of the mesh above off a blocking tet's plane (remesh_above)
  std::size_t edges_removed_above = 0;  ///< method prisms: edges of the mesh above removed for the layers (remesh_above)
  std::size_t collapses_above = 0;  ///< method prisms: vertices of the mesh above collapsed away for the layers
  std::size_t tets_absorbed_above = 0;  ///< method prisms: tets of the mesh above swapped into a layer's cavity (remesh_above)
  std::size_t body_edges_split = 0;  ///< interior edges between two body vertices split first (split_body_edges)
  /// The layer tets (all four vertices on columns: the body's or the layers'),
  /// and their quality (UGAWG mean ratio) in M_bl.
  std::size_t layer_tets = 0, layer_tets_below_0_1 = 0;
  double layer_quality_min = 0.0, layer_quality_mean = 0.0;
  std::vector<Boundary_layer_stop> stops;
  double seconds = 0.0;
  /// Per body vertex, its column's vertices from the body up (first: the body vertex).
  std::map<Index, std::vector<Index>> column_vertices;
  /// Per body vertex, the column's direction n_P (unit ∇Φ at P when generated).
  std::map<Index, Vector_3> column_normal;
  /// The body's triangles (their vertices, oriented into the domain): with
  /// column_vertices, the layers' prisms.
  std::vector<std::array<Index, 3>> body_triangles;
};


}  // namespace Anisotropic_remeshing_3

#endif
