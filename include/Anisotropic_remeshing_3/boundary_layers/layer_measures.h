// Anisotropic_remeshing_3 — boundary layers: the measures of a layer mesh
// (heights against the growth law, prism quality, full and stopped columns,
// wall-aligned columns for any mesh) and what `ar3 layers` and
// benchmark/boundary_layers.sh print of them (text and JSON).
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_MEASURES_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_LAYER_MEASURES_H

#include <Anisotropic_remeshing_3/boundary_layers/layer_report.h>
#include <Anisotropic_remeshing_3/boundary_layers/layer_operations.h>
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <nlohmann/json.hpp>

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

/// The measures of a layer mesh that the issue asks for, from a report and the mesh.
struct Boundary_layer_measures {
  std::size_t columns_measured = 0;     ///< columns with all the requested layers
  std::size_t heights_within = 0;       ///< of those, with every layer height within `height_tolerance` of y_k − y_{k−1}
  double worst_height_error = 0.0;      ///< relative, over measured columns
  std::size_t column_edges = 0;         ///< edges between consecutive column vertices still in the mesh
  std::size_t column_edges_missing = 0;
  double worst_column_angle_degrees = 0.0;  ///< of column edges to ∇Φ at the root
  std::size_t column_edges_aligned = 0;     ///< column edges within `angle_tolerance_degrees` of ∇Φ
  /// The layers as prisms: a body triangle's three columns between two
  /// consecutive levels. Aspect: the mean length of the prism's 6 triangle
  /// edges over the mean of its 3 column edges (≫ 1 in thin layers). Skew:
  /// the largest angle between a column edge and the normal of the prism's
  /// bottom triangle, in degrees (0: a right prism).
  std::size_t prisms = 0;
  double prism_aspect_median = 0.0, prism_aspect_max = 0.0;
  double prism_skew_mean_degrees = 0.0, prism_skew_max_degrees = 0.0, prism_skew_p99_degrees = 0.0;
  /// Steps: over the body's edges, the difference of the layer counts of
  /// their two columns; the largest, and the edges where it is more than one.
  int largest_step_layers = 0;
  std::size_t steps_over_one_layer = 0;
};

/// Layer heights along n_P: (c_k − c_{k−1})·n_P against h_k = y_k − y_{k−1};
/// column edges against n_P.
template <Remeshable_mesh_3 Mesh>
Boundary_layer_measures measure_boundary_layers(const Mesh& mesh, const Boundary_layer_report& r,
                                                const Boundary_layer_law& law, double height_tolerance = 0.2,
                                                double angle_tolerance_degrees = 15.0) {
  Boundary_layer_measures m;
  std::vector<Index> shell;
  for (const auto& [root, col] : r.column_vertices) {
    const Vector_3 n = r.column_normal.at(root);
    for (std::size_t k = 1; k < col.size(); ++k) {
      mesh.shell(col[k - 1], col[k], shell, invalid_index);
      if (shell.empty()) {
        ++m.column_edges_missing;
        continue;
      }
      ++m.column_edges;
      const Vector_3 e = mesh.point(col[k]) - mesh.point(col[k - 1]);
      const double angle = std::acos(std::clamp(e.dot(n) / e.norm(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
      m.worst_column_angle_degrees = std::max(m.worst_column_angle_degrees, angle);
      if (angle <= angle_tolerance_degrees) ++m.column_edges_aligned;
    }
    if (int(col.size()) != law.layers + 1) continue;
    ++m.columns_measured;
    bool ok = true;
    for (int k = 1; k <= law.layers; ++k) {
      const double h = (mesh.point(col[k]) - mesh.point(col[k - 1])).dot(n);
      const double expected = law.layer_height(k) - law.layer_height(k - 1);
      const double err = std::abs(h - expected) / expected;
      m.worst_height_error = std::max(m.worst_height_error, err);
      ok = ok && err <= height_tolerance;
    }
    if (ok) ++m.heights_within;
  }
  std::set<std::pair<Index, Index>> body_edges;
  for (const auto& tri : r.body_triangles)
    for (int j = 0; j < 3; ++j) body_edges.insert(std::minmax(tri[j], tri[(j + 1) % 3]));
  for (const auto& [a, b] : body_edges) {
    const auto ia = r.column_vertices.find(a), ib = r.column_vertices.find(b);
    if (ia == r.column_vertices.end() || ib == r.column_vertices.end()) continue;
    const int step = std::abs(int(ia->second.size()) - int(ib->second.size()));
    m.largest_step_layers = std::max(m.largest_step_layers, step);
    if (step > 1) ++m.steps_over_one_layer;
  }
  std::vector<double> aspects, skews;
  for (const auto& tri : r.body_triangles) {
    const std::vector<Index>* col[3];
    bool all = true;
    for (int j = 0; j < 3; ++j) {
      const auto it = r.column_vertices.find(tri[j]);
      all = all && it != r.column_vertices.end();
      if (all) col[j] = &it->second;
    }
    if (!all) continue;
    const std::size_t levels = std::min({col[0]->size(), col[1]->size(), col[2]->size()});
    for (std::size_t k = 1; k < levels; ++k) {
      Vector_3 lo[3], hi[3];
      for (int j = 0; j < 3; ++j) lo[j] = mesh.point((*col[j])[k - 1]), hi[j] = mesh.point((*col[j])[k]);
      double in_plane = 0.0, up = 0.0;
      for (int j = 0; j < 3; ++j)
        in_plane += (lo[(j + 1) % 3] - lo[j]).norm() + (hi[(j + 1) % 3] - hi[j]).norm(), up += (hi[j] - lo[j]).norm();
      const Vector_3 nb = (lo[1] - lo[0]).cross(lo[2] - lo[0]);
      if (!(up > 0.0) || !(nb.norm() > 0.0)) continue;
      double skew = 0.0;
      for (int j = 0; j < 3; ++j) {
        const Vector_3 e = hi[j] - lo[j];
        skew = std::max(skew, std::acos(std::clamp(std::abs(e.dot(nb)) / (e.norm() * nb.norm()), 0.0, 1.0)) * 180.0 /
                                  std::numbers::pi);
      }
      aspects.push_back((in_plane / 6.0) / (up / 3.0));
      skews.push_back(skew);
    }
  }
  m.prisms = aspects.size();
  if (m.prisms) {
    std::sort(aspects.begin(), aspects.end());
    std::sort(skews.begin(), skews.end());
    m.prism_aspect_median = aspects[aspects.size() / 2], m.prism_aspect_max = aspects.back();
    double sum = 0.0;
    for (double x : skews) sum += x;
    m.prism_skew_mean_degrees = sum / double(skews.size()), m.prism_skew_max_degrees = skews.back();
    m.prism_skew_p99_degrees = skews[std::min(skews.size() - 1, std::size_t(0.99 * double(skews.size())))];
  }
  return m;
}

/// A measure that needs no report, for any mesh (the layer route's or the
/// metric route's): from every body vertex P, walk up the edges within
/// `angle_tolerance_degrees` of the body's normal n_P at P (area-weighted, on
/// the side of ∇Φ; body vertices on ridges are left out), each step taking the edge
/// closest in angle, while the height (x − P)·n_P stays within 1.2 y_K. The
/// steps are the wall-aligned cells of P's column.
struct Wall_column_measures {
  std::size_t body_vertices = 0;   ///< measured: the body vertices off ridges
  std::size_t ridge_vertices = 0;  ///< left out: a body triangle's normal is more than 30° from the vertex normal
  std::size_t full_columns = 0;     ///< body vertices with ≥ K aligned cells below 1.2 y_K
  double mean_cells = 0.0;          ///< aligned cells per body vertex (at most 2K counted)
  double median_first_height = 0.0; ///< of the first aligned cell, (W₁ − P)·n_P (0: none)
  std::size_t no_first_cell = 0;    ///< body vertices without an aligned edge going up
  std::size_t layer_vertices = 0;   ///< vertices off the body with Φ ≤ 1.2 y_K
};

template <Remeshable_mesh_3 Mesh>
Wall_column_measures measure_wall_columns(const Mesh& mesh, std::span<const int> body_ids, const Boundary_layer_law& law,
                                          double angle_tolerance_degrees = 15.0) {
  Wall_column_measures m;
  const Body_surface body(mesh, body_ids);
  const Distance_map map = distance_map(mesh, body);
  const double thickness = law.layer_height(law.layers), cos_tol = std::cos(angle_tolerance_degrees * std::numbers::pi / 180.0);
  std::vector<std::uint8_t> on_body(mesh.vertex_capacity(), 0);
  for (Index p : body.vertices()) on_body[p] = 1;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v) && !on_body[v] && map.is_near(v) && map.phi[v] <= 1.2 * thickness) ++m.layer_vertices;
  const auto around = boundary_layer_detail::body_triangles_around(body, mesh.vertex_capacity());
  std::vector<Index> ball, link;
  std::vector<double> first;
  std::size_t cells_total = 0;
  for (Index p : body.vertices()) {
    ++m.body_vertices;
    const Vector_3 g = map.gradient[p];
    if (!(g.norm() > 1e-12)) {
      ++m.no_first_cell;
      continue;
    }
    // n_P: the body's vertex normal (area-weighted, into the domain), the
    // same for any volume mesh on the body.
    // Body vertices on ridges are left out: their normal is a convention.
    Vector_3 n;
    const bool smooth = boundary_layer_detail::body_vertex_normal(body, around[p], g, n);
    const Vector_3 P = mesh.point(p);
    if (!smooth) {
      --m.body_vertices;
      ++m.ridge_vertices;
      continue;
    }
    Index top = p;
    int cells = 0;
    while (cells < 2 * law.layers) {
      mesh.ball(top, ball);
      link_of(mesh, top, ball, link);
      const Vector_3 T = mesh.point(top);
      Index best = invalid_index;
      double best_cos = cos_tol;
      for (Index w : link) {
        const Vector_3 e = mesh.point(w) - T;
        const double c = e.dot(n) / e.norm();
        if (c >= best_cos && (mesh.point(w) - P).dot(n) <= 1.2 * thickness) best = w, best_cos = c;
      }
      if (best == invalid_index) break;
      if (cells == 0) first.push_back((mesh.point(best) - P).dot(n));
      ++cells;
      top = best;
    }
    if (cells == 0) ++m.no_first_cell;
    if (cells >= law.layers) ++m.full_columns;
    cells_total += cells;
  }
  if (m.body_vertices) m.mean_cells = double(cells_total) / double(m.body_vertices);
  if (!first.empty()) {
    std::nth_element(first.begin(), first.begin() + first.size() / 2, first.end());
    m.median_first_height = first[first.size() / 2];
  }
  return m;
}

/// What `ar3 layers` prints: the counts, each layer, the measures, and the first stops.
inline std::string boundary_layer_summary(const Boundary_layer_report& r, const Boundary_layer_measures& m,
                                          const Boundary_layer_law& law, std::size_t stops_shown = 10) {
  std::ostringstream o;
  o << r.layers_complete << " of " << r.layers_requested << " layers complete at " << r.columns << " body vertices, "
    << (r.vertices_after - r.vertices_before) << " vertices and " << (long long)(r.tets_after) - (long long)(r.tets_before)
    << " tets added (" << r.tets_before << " -> " << r.tets_after << "), " << r.swaps << " swaps, " << r.seconds << " s\n";
  for (std::size_t k = 0; k < r.inserted.size(); ++k) {
    o << "  layer " << k + 1 << ": height " << law.layer_height(int(k) + 1) << ", " << r.inserted[k] << " points on the column lines";
    if (r.prism_tets[k]) o << ", " << r.prism_tets[k] << " prism tets\n";
    else o << " (" << r.split_on_edge[k] << " splitting an edge going up, " << r.inserted_in_star[k] << " in the star of the column top)\n";
  }
  o << "  layer tets (all vertices on columns): " << r.layer_tets << ", quality in M_bl min " << r.layer_quality_min
    << " mean " << r.layer_quality_mean << ", " << r.layer_tets_below_0_1 << " below 0.1\n";
  o << "  heights within 20 % of h0 q^k: " << m.heights_within << " of " << m.columns_measured
    << " full columns (worst " << m.worst_height_error * 100 << " %); column edges within 15 deg of grad phi: "
    << m.column_edges_aligned << " of " << m.column_edges << " (worst " << m.worst_column_angle_degrees << " deg)\n";
  if (r.body_edges_split) o << "  interior edges between two body vertices split first: " << r.body_edges_split << "\n";
  if (r.remeshed_rounds || r.tets_absorbed_above)
    o << "  mesh above re-meshed for the layers: " << r.tets_absorbed_above << " tets swapped into the layers' cavities, "
      << r.moved_off_plane_above << " moves off a blocking tet's plane, " << r.edges_removed_above << " edges removed, "
      << r.collapses_above << " vertices collapsed away in " << r.remeshed_rounds << " rounds\n";
  o << "  full columns: " << r.columns - r.stops.size() << " of " << r.columns << "; prisms: " << m.prisms
    << ", aspect (in-plane / height) median " << m.prism_aspect_median << " max " << m.prism_aspect_max
    << ", skew (column edge to bottom normal) mean " << m.prism_skew_mean_degrees << " deg, 99 % below "
    << m.prism_skew_p99_degrees << " deg, max " << m.prism_skew_max_degrees << " deg; steps between neighbouring columns: largest "
    << m.largest_step_layers << " layers, " << m.steps_over_one_layer << " body edges over one layer\n";
  const std::size_t shown = std::min(r.stops.size(), stops_shown);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& s = r.stops[i];
    o << "  stopped: layer " << s.layer << " at body vertex " << s.body_vertex + 1 << ", top "
      << boundary_layer_detail::format_point(s.point) << ": " << s.reason << "\n";
  }
  if (r.stops.size() > shown) o << "  ... " << r.stops.size() - shown << " more columns stopped\n";
  return o.str();
}

/// One line on the wall-aligned columns.
inline std::string wall_column_summary(const Wall_column_measures& w, const Boundary_layer_law& law,
                                       double angle_tolerance_degrees = 15.0) {
  std::ostringstream o;
  o << "wall columns (edges within " << angle_tolerance_degrees << " deg of the body normal, below 1.2 x the thickness "
    << law.layer_height(law.layers) << "): " << w.full_columns << " of " << w.body_vertices
    << " body vertices off ridges (" << w.ridge_vertices << " on ridges left out) with >= "
    << law.layers << " cells, " << w.mean_cells << " cells per body vertex, first cell " << w.median_first_height
    << " (median; h0 " << law.h0 << "), " << w.no_first_cell << " without an aligned edge up; " << w.layer_vertices
    << " vertices within the thickness\n";
  return o.str();
}

/// The wall columns' figures as a JSON object (nlohmann-json:
/// `nlohmann::ordered_json j = w;`).
inline void to_json(nlohmann::ordered_json& j, const Wall_column_measures& w) {
  j = {{"body_vertices", w.body_vertices}, {"ridge_vertices", w.ridge_vertices},
       {"full_columns", w.full_columns},   {"mean_cells", w.mean_cells},
       {"median_first_height", w.median_first_height}, {"no_first_cell", w.no_first_cell},
       {"layer_vertices", w.layer_vertices}};
}

/// The text of to_json(w) (text_format::json_text: indented by 2).
inline std::string wall_column_json(const Wall_column_measures& w) {
  return text_format::json_text(nlohmann::ordered_json(w));
}

/// The stops counted by reason (the text before its first ':' or number) and layer, as a JSON object.
inline nlohmann::ordered_json stop_reasons_json(const Boundary_layer_report& r) {
  std::map<std::string, std::size_t> count;
  for (const auto& s : r.stops) {
    std::string why = s.reason;
    if (why.find("would invert a tet") != std::string::npos) why = "a tet of the mesh above would invert";
    else if (why.find("another part of the body is nearer") != std::string::npos) why = "another part of the body is nearer";
    else if (why.find("is on boundary patch") != std::string::npos) why = "the top is on a wall that is not body";
    else if (why.find("medial axis") != std::string::npos) why = "the medial axis";
    else if (why.find("would not conform") != std::string::npos) why = "the prisms would not conform";
    else if (why.find("tapered") != std::string::npos) why = "tapered next to a stopped column";
    count[why + ", layer " + std::to_string(s.layer)]++;
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [why, n] : count) j[why] = n;
  return j;
}

/// The JSON record of a layer run (benchmark/boundary_layers.sh), as text
/// (text_format::json_text, and a newline).
inline std::string boundary_layer_json(const std::string& input, const Boundary_layer_report& r,
                                       const Boundary_layer_measures& m, const Wall_column_measures& w,
                                       const Boundary_layer_law& law, bool valid) {
  std::size_t on_edge = 0, in_star = 0;
  for (std::size_t k = 0; k < r.inserted.size(); ++k) on_edge += r.split_on_edge[k], in_star += r.inserted_in_star[k];
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["input"] = input;
  j["h0"] = law.h0;
  j["growth"] = law.growth;
  j["layers_requested"] = r.layers_requested;
  j["layers_complete"] = r.layers_complete;
  j["columns"] = r.columns;
  j["vertices_before"] = r.vertices_before;
  j["vertices_after"] = r.vertices_after;
  j["tets_before"] = r.tets_before;
  j["tets_after"] = r.tets_after;
  j["swaps"] = r.swaps;
  j["seconds"] = r.seconds;
  j["split_on_edge"] = on_edge;
  j["inserted_in_star"] = in_star;
  j["pushed_rounds"] = r.pushed_rounds;
  j["remeshed_rounds"] = r.remeshed_rounds;
  j["collapses_above"] = r.collapses_above;
  j["edges_removed_above"] = r.edges_removed_above;
  j["moved_off_plane_above"] = r.moved_off_plane_above;
  j["tets_absorbed_above"] = r.tets_absorbed_above;
  j["layer_tets"] = r.layer_tets;
  j["layer_quality_min"] = r.layer_quality_min;
  j["layer_quality_mean"] = r.layer_quality_mean;
  j["layer_tets_below_0_1"] = r.layer_tets_below_0_1;
  j["columns_measured"] = m.columns_measured;
  j["heights_within_20_percent"] = m.heights_within;
  j["worst_height_error"] = m.worst_height_error;
  j["column_edges"] = m.column_edges;
  j["column_edges_within_15_degrees"] = m.column_edges_aligned;
  j["worst_column_angle_degrees"] = m.worst_column_angle_degrees;
  j["stops"] = r.stops.size();
  j["full_columns"] = r.columns - r.stops.size();
  j["body_edges_split"] = r.body_edges_split;
  j["prisms"] = m.prisms;
  j["prism_aspect_median"] = m.prism_aspect_median;
  j["prism_aspect_max"] = m.prism_aspect_max;
  j["prism_skew_mean_degrees"] = m.prism_skew_mean_degrees;
  j["prism_skew_p99_degrees"] = m.prism_skew_p99_degrees;
  j["prism_skew_max_degrees"] = m.prism_skew_max_degrees;
  j["largest_step_layers"] = m.largest_step_layers;
  j["steps_over_one_layer"] = m.steps_over_one_layer;
  j["stop_reasons"] = stop_reasons_json(r);
  j["wall_columns"] = w;
  j["valid"] = valid;
  return text_format::json_text(j) + "\n";
}

}  // namespace Anisotropic_remeshing_3

#endif
