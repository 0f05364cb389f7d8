// Anisotropic_remeshing_3 — boundary layers, layer by layer (paper Section
// 4.2; doc/design.md "Boundary layers, layer by layer").
//
// From the body patches the user names, the distance map Φ (with ∇Φ by L2
// projection) and the boundary-layer metric M_bl of eq. 11 are built
// (metric_fields/). Every body vertex P starts a column: its current top T
// (first P itself) and its direction n_P: the body's vertex normal where the
// body is smooth at P (the exact ∇Φ at a smooth wall), else (ridges and
// corners, where the normal is a cone) the unit L2-projected ∇Φ(P). For each
// layer k, with height y_k from the growth law (y_k = h0 (q^k − 1)/(q − 1)
// for the geometric law), each column still growing gets its new point at
// P + y_k n_P, exactly on the column's line, by one of two methods:
//
// prisms (the default): the front advances. The front is the body's
// triangles at the columns' tops. Every tet above the front that holds a
// moving top takes the top's new point instead, and each front triangle
// becomes a prism from the old tops to the new points, cut into 3 tets (the
// diagonal of each quad face through its lexicographically smallest point,
// io/prism_layers.h: neighbouring prisms agree, and a prism written to a
// file and read back is cut into the same tets). All of it is one cavity, every new tet checked
// positive by exact predicates first. Where a tet above would invert, the
// vertices of the mesh above in it are pushed away from the body (along ∇Φ,
// as far as their balls stay positive) and the layer is tried again. Where
// pushing does not help, the mesh above is re-meshed there (remesh_above):
// in the layer's cavity a tet whose top crosses its opposite face takes in
// the tet beyond (a 2-3 swap with the move); a lone vertex of the mesh above
// in a tet that would invert is moved off the plane of the other three;
// edges of such tets are offered to edge removal; vertices in them are
// collapsed away from the column tops (the engine's move, remove_edge and
// collapse_edge). A column stops only where none of that helps. The layers
// are then sheets of prisms, as a solver expects.
//
// paper (Section 4.2): among the edges (T, W) going up within max_angle of
// n_P, closest in angle first, the first whose split with the new point at
// P + y_k n_P keeps every tet positive (a split and the alignment move in one
// cavity); else the point is inserted in the star of T (insert_in_star). The
// columns are exact, but the points of a layer are joined to the mesh above
// rather than to each other.
//
// Then, with either method, every edge from a new point to the mesh above
// (not the prisms' edges, not the column edges) is offered to edge removal
// (operators/swap_edge.h), kept only if the worst quality in M_bl rises. Only
// the balls of the body vertices and of the new points are remeshed, so
// every input tet without a body vertex is kept (by its vertices; prisms may
// push vertices of the mesh above).
//
// A column stops, and the report says where (layer, body vertex, point, why),
// when: ‖∇Φ(P)‖ < min_gradient (no direction: the medial axis); the exact
// distance at the new point differs from y_k by more than
// `collision_tolerance` (another part of the body is nearer: layers would
// collide); paper: the room above T along n_P (where the ray leaves the ball
// of T) is less than the rise to y_k over max_split_parameter, or the point
// on n_P cannot be inserted without an invalid tet (e.g. it lies on a wall
// that is not body: a column at the rim of the body); prisms: the top is on a
// boundary patch that is not the body (the rim), or moving it would invert a
// tet even after pushing. A point off the column's line is never inserted.
// Generation ends at the requested count or when no column is left.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_H

#include <Anisotropic_remeshing_3/boundary_layers/fan.h>
#include <Anisotropic_remeshing_3/boundary_layers/frozen_layers.h>
#include <Anisotropic_remeshing_3/boundary_layers/layer_measures.h>
#include <Anisotropic_remeshing_3/boundary_layers/layer_operations.h>
#include <Anisotropic_remeshing_3/boundary_layers/layer_report.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/distance_map.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/operators/swap_edge.h>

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

// The parts (each header compiles on its own):
//   boundary_layers/layer_report.h      the options and the report
//   boundary_layers/layer_operations.h  the local operations (boundary_layer_detail)
//   boundary_layers/layer_measures.h    measures, summaries, JSON
//   boundary_layers/frozen_layers.h     layers marked in files, adaptation above them
//   boundary_layers/fan.h               fans of normals at convex ridges (not used yet)

namespace Anisotropic_remeshing_3 {

/// Adds opt.law.layers layers on the body patches of `mesh` (see the file comment).
/// Throws on a body id the mesh does not have, h0 ≤ 0, q < 1, or no layer asked.
template <Remeshable_mesh_3 Mesh>
Boundary_layer_report generate_boundary_layers(Mesh& mesh, const Boundary_layer_options& opt) {
  using namespace boundary_layer_detail;
  const auto start = std::chrono::steady_clock::now();
  opt.law.check();
  if (opt.law.layers < 1) throw Error("boundary layers: ask for at least one layer, got " + std::to_string(opt.law.layers));
  Boundary_layer_report r;
  r.layers_requested = opt.law.layers;
  r.tets_before = mesh.number_of_tets();
  r.vertices_before = mesh.number_of_vertices();
  double hmax = opt.hmax;
  if (!(hmax > 0.0)) {
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.is_vertex_alive(v)) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
    hmax = (hi - lo).norm();
  }
  if (opt.method == Boundary_layer_method::prisms && opt.split_body_edges)
    r.body_edges_split = split_interior_body_edges(mesh, opt, hmax);
  const auto body_ptr = std::make_shared<const Body_surface>(mesh, opt.body);
  const Body_surface& body = *body_ptr;
  const auto map_ptr = std::make_shared<const Distance_map>(distance_map(mesh, body));
  const Distance_map& map = *map_ptr;
  const Boundary_layer_metric_field field(body_ptr, map_ptr, opt.law, hmax);
  Remeshing_context<Mesh, Boundary_layer_metric_field> ctx(mesh, field);
  Cavity cavity;
  const double cos_max = std::cos(opt.max_angle_degrees * std::numbers::pi / 180.0);

  struct Column {
    Index root, top;
    Vector_3 n;
    bool growing = true;
    /// The walls that are not body around the root (its rim), each planar
    /// there: (patch, unit normal). The column slides on them: n_P is
    /// projected onto them, and its points are on them.
    std::vector<std::pair<int, Vector_3>> slide;
  };
  const std::set<int> body_ids(opt.body.begin(), opt.body.end());
  std::vector<Column> columns;
  std::vector<std::uint8_t> layer_vertex(mesh.vertex_capacity(), 0);
  auto mark_layer_vertex = [&](Index v) {
    if (v >= layer_vertex.size()) layer_vertex.resize(std::max<std::size_t>(v + 1, layer_vertex.size() * 3 / 2), 0);
    layer_vertex[v] = 1;
  };
  // n_P: the body's vertex normal where the body is smooth there (the exact
  // ∇Φ at a smooth wall is its normal); on ridges and corners, where the
  // normal is a cone, the L2-projected ∇Φ.
  const auto around = body_triangles_around(body, mesh.vertex_capacity());
  for (Index p : body.vertices()) {
    Vector_3 n = field.vertex_normal(p), smooth_normal;
    if (body_vertex_normal(body, around[p], n, smooth_normal)) {
      n = smooth_normal;
    } else if (opt.ridge_pseudo_normal) {
      // A ridge or corner: the angle-weighted mean of the unit normals of the
      // body triangles at P (the bisector of a wedge such as a sharp
      // trailing edge), on the side of ∇Φ: as far from both faces as can be.
      Vector_3 sum = Vector_3::Zero();
      for (Index k : around[p]) {
        const auto& tri = body.triangles()[k];
        int i = 0;
        while (tri[i] != p) ++i;
        const Vector_3 a = body.point(tri[(i + 1) % 3]) - body.point(p), b = body.point(tri[(i + 2) % 3]) - body.point(p);
        const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
        sum += angle * body.area_normal(k).normalized();
      }
      if (sum.norm() > 1e-12 && sum.dot(n) > 0.0) n = sum.normalized();
    }
    std::vector<std::pair<int, Vector_3>> slide;
    if (opt.slide_on_planar_walls) slide = planar_walls_around(mesh, p, body_ids, ctx.ball);
    if (!slide.empty()) {
      // n_P in the walls' planes: projected on one plane, along the line of two.
      if (slide.size() == 1) n -= n.dot(slide[0].second) * slide[0].second;
      else if (slide.size() == 2) {
        const Vector_3 line = slide[0].second.cross(slide[1].second);
        n = line.dot(n) >= 0.0 ? line : Vector_3(-line);
      } else n = Vector_3::Zero();
      if (!(n.norm() > 1e-3)) slide.clear(), n = field.vertex_normal(p);  // no direction in the walls: the column stops there
      else n.normalize();
    }
    columns.push_back({p, p, n, true, slide});
    mark_layer_vertex(p);
    r.column_vertices[p] = {p};
    r.column_normal[p] = columns.back().n;
  }
  r.columns = columns.size();
  r.body_triangles = body.triangles();
  // Tapering (opt.taper_stopped_columns): per column the layers it may get
  // at most, lowered around every stop (a breadth-first walk on the front's edges).
  std::vector<std::vector<int>> column_neighbors;
  std::vector<int> allowed_layers;
  auto stop = [&](Column& c, int layer, std::string why) {
    c.growing = false;
    r.stops.push_back({layer, c.root, mesh.point(c.top), std::move(why)});
    if (!opt.taper_stopped_columns || column_neighbors.empty()) return;
    const int from = int(&c - columns.data());
    std::vector<int> wave = {from}, next;
    allowed_layers[std::size_t(from)] = std::min(allowed_layers[std::size_t(from)], layer - 1);
    for (int d = 1; !wave.empty() && layer - 1 + d < opt.law.layers; ++d) {
      next.clear();
      for (int i : wave)
        for (int j : column_neighbors[std::size_t(i)])
          if (allowed_layers[std::size_t(j)] > layer - 1 + d) allowed_layers[std::size_t(j)] = layer - 1 + d, next.push_back(j);
      std::swap(wave, next);
    }
  };
  std::vector<Index> link, new_vertices;
  std::vector<std::pair<double, Index>> candidates;
  std::map<std::uint64_t, char> column_edges;

  // ---- method prisms: the front advances by one layer --------------------
  // The front: the body triangles, as triples of columns, oriented with their
  // normal into the domain; its vertices are the columns' tops. Every tet
  // above the front that holds a moving top gets the top's new vertex
  // instead (P + y_k n_P), and each front triangle becomes a prism from its
  // tops to their new vertices, cut in 3 tets by the rule "the diagonal of a
  // quad face through its lexicographically smallest point" (so neighbouring
  // prisms agree; a column that stays makes its prisms pyramids or tets). Every new
  // tet is checked positive by exact predicates before anything changes; a
  // column whose move would invert a tet stays, and the report says where.
  std::vector<int> column_of(mesh.vertex_capacity(), -1);
  for (std::size_t i = 0; i < columns.size(); ++i) column_of[columns[i].root] = int(i);
  std::vector<std::array<int, 3>> front;
  for (const auto& tr : body.triangles()) front.push_back({column_of[tr[0]], column_of[tr[1]], column_of[tr[2]]});
  allowed_layers.assign(columns.size(), opt.law.layers);
  if (opt.taper_stopped_columns) {
    column_neighbors.assign(columns.size(), {});
    for (const auto& tri : front)
      for (int j = 0; j < 3; ++j) {
        auto& nb = column_neighbors[std::size_t(tri[j])];
        for (int o : {tri[(j + 1) % 3], tri[(j + 2) % 3]})
          if (std::find(nb.begin(), nb.end(), o) == nb.end()) nb.push_back(o);
      }
  }
  std::vector<std::uint8_t> below;  // per tet: a prism tet of a layer (under the front)
  std::map<Index, int> pushes;  // per vertex of the mesh above, the times it was pushed away
  auto advance_front = [&](int k, double y, std::size_t& inserted, std::size_t& prism_count) {
    below.resize(mesh.tet_capacity(), 0);
    pushes.clear();
    std::vector<char> moving(columns.size(), 0);
    std::vector<Vector_3> target(columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i) {
      Column& c = columns[i];
      if (!c.growing) continue;
      if (allowed_layers[i] < k) {
        stop(c, k, "tapered to " + std::to_string(allowed_layers[i]) + " layers next to a stopped column");
        continue;
      }
      if (map.gradient[c.root].norm() < opt.min_gradient) {
        stop(c, k, "|grad phi| = " + std::to_string(map.gradient[c.root].norm()) + " < " +
                       std::to_string(opt.min_gradient) + ": the medial axis, layers from two sides would collide");
        continue;
      }
      target[i] = body.point(c.root) + y * c.n;
      const Body_closest_point at_target = body.closest(target[i]);
      if (std::abs(at_target.distance - y) > opt.collision_tolerance * y) {
        stop(c, k, "the distance at the target is " + std::to_string(at_target.distance) + " for a layer height " +
                       std::to_string(y) + ": another part of the body is nearer, layers would collide");
        continue;
      }
      // A top on a boundary face other than the body under the first layer
      // (a wall, an interface) stays: moving it would move that face.
      mesh.ball(c.top, ctx.ball);
      int wall = no_patch;
      for (Index t : ctx.ball) {
        const auto tv = mesh.tet_vertices(t);
        for (int f = 0; f < 4 && wall == no_patch; ++f) {
          const int patch = mesh.face_patch(t, f);
          if (patch == no_patch || tv[f] == c.top) continue;
          if (k == 1 && body_ids.count(patch) && mesh.neighbor(t, f) == invalid_index) continue;
          if (mesh.neighbor(t, f) == invalid_index &&
              std::any_of(c.slide.begin(), c.slide.end(), [&](const auto& w) { return w.first == patch; }))
            continue;  // a planar wall the column slides on
          wall = patch;
        }
      }
      if (wall != no_patch) {
        stop(c, k, "the column's top is on boundary patch " + std::to_string(wall) +
                       ", which is not the body: the layer cannot leave it there");
        continue;
      }
      moving[i] = 1;
    }
    std::vector<Index> renamed(mesh.vertex_capacity(), invalid_index);  // top -> its new vertex
    std::vector<Index> region;
    std::vector<New_tet> tets;
    std::vector<char> prism_tet;
    int remesh_rounds = 0;
    bool absorb = opt.remesh_above;
    for (int round = 0; round < 64 + (opt.remesh_above ? opt.remesh_rounds_per_layer : 0); ++round) {
      renamed.resize(mesh.vertex_capacity(), invalid_index);
      std::fill(renamed.begin(), renamed.end(), invalid_index);
      // Placeholders for the new vertices: ids past every vertex.
      const Index base = Index(mesh.vertex_capacity());
      std::vector<Vector_3> placeholder_point;
      std::vector<std::size_t> placeholder_column;
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (moving[i]) {
          renamed[columns[i].top] = base + Index(placeholder_point.size());
          placeholder_point.push_back(target[i]);
          placeholder_column.push_back(i);
        }
      if (placeholder_point.empty()) return;
      auto point = [&](Index v) -> Vector_3 { return v >= base ? placeholder_point[v - base] : Vector_3(mesh.point(v)); };
      auto positive = [&](const std::array<Index, 4>& v) {
        return ctx.orientation(point(v[0]), point(v[1]), point(v[2]), point(v[3])) == CGAL::POSITIVE;
      };
      region.clear();
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (moving[i]) {
          mesh.ball(columns[i].top, ctx.ball);
          for (Index t : ctx.ball)
            if (!below[t]) region.push_back(t);
        }
      std::sort(region.begin(), region.end());
      region.erase(std::unique(region.begin(), region.end()), region.end());
      tets.clear();
      prism_tet.clear();
      std::vector<char> blocked(columns.size(), 0);
      bool any_blocked = false;
      std::vector<Index> offenders;  // vertices of the mesh above in a tet that would invert
      auto block = [&](const std::array<Index, 4>& v) {
        for (Index x : v)
          if (x >= base) {
            blocked[placeholder_column[x - base]] = 1, any_blocked = true;
          } else if (!(x < layer_vertex.size() && layer_vertex[x])) {
            offenders.push_back(x);
          }
      };
      // Re-meshing above (opt.remesh_above), within the layer's cavity: a
      // tet (T, a, b, c) of a moving top T that would invert, T's new point
      // having crossed the face (a, b, c), takes in the tet (a, b, c, d)
      // beyond that face: the two become (T', a, b, d), (T', b, c, d),
      // (T', c, a, d) (a 2-3 swap with the move), when all three are
      // positive. The tet beyond must be free: inside, of the same
      // subdomain, no patch on its faces, not a prism, not in the cavity,
      // d no moving top.
      std::vector<Index> absorbed, stuck;  // tets of the mesh above taken in; those that would invert
      std::vector<std::pair<Index, Vector_3>> off_plane;  // a vertex of the mesh above, where it would unblock a tet
      auto absorb_beyond = [&](Index t, const New_tet& moved) {
        int i = -1;
        for (int j = 0; j < 4; ++j)
          if (moved.vertices[j] >= base) {
            if (i >= 0) return false;
            i = j;
          }
        if (i < 0) return false;
        const Index u = mesh.neighbor(t, i);
        if (u == invalid_index || mesh.face_patch(t, i) != no_patch || mesh.subdomain(u) != mesh.subdomain(t) ||
            (u < below.size() && below[u]) || std::binary_search(region.begin(), region.end(), u) ||
            std::find(absorbed.begin(), absorbed.end(), u) != absorbed.end())
          return false;
        for (int f = 0; f < 4; ++f)
          if (mesh.face_patch(u, f) != no_patch) return false;
        const int j = mesh.neighbor_index(u, t);
        if (j < 0) return false;
        const Index d = mesh.tet_vertices(u)[j];
        if (renamed[d] != invalid_index) return false;
        std::array<New_tet, 3> three;
        int m = 0;
        for (int k = 0; k < 4; ++k) {
          if (k == i) continue;
          New_tet nt = moved;
          nt.vertices[k] = d;
          nt.patch = {no_patch, no_patch, no_patch, no_patch};
          nt.patch[k] = moved.patch[k];  // the face of t opposite its vertex k
          if (!positive(nt.vertices)) return false;
          three[m++] = nt;
        }
        for (const New_tet& nt : three) tets.push_back(nt), prism_tet.push_back(0);
        absorbed.push_back(u);
        return true;
      };
      std::map<std::array<Index, 3>, int> face_subdomain;
      for (Index t : region) {
        const auto tv = mesh.tet_vertices(t);
        for (int f = 0; f < 4; ++f) {
          std::array<Index, 3> key;
          int m = 0;
          for (int j = 0; j < 4; ++j)
            if (j != f) key[m++] = tv[j];
          std::sort(key.begin(), key.end());
          face_subdomain[key] = mesh.subdomain(t);
        }
        New_tet nt;
        nt.vertices = tv;
        for (Index& x : nt.vertices)
          if (renamed[x] != invalid_index) x = renamed[x];
        nt.subdomain = mesh.subdomain(t);
        // Walls keep their patches (faces on the walls a column slides on
        // are renamed; the body's faces under the first layer are not kept:
        // the prisms' bottoms take them).
        for (int f = 0; f < 4; ++f)
          if (mesh.neighbor(t, f) == invalid_index && !body_ids.count(mesh.face_patch(t, f)))
            nt.patch[f] = mesh.face_patch(t, f);
        if (!positive(nt.vertices) && !(absorb && absorb_beyond(t, nt))) {
          block(nt.vertices);
          stuck.push_back(t);
          // One vertex x of the mesh above in it: where x should go for the
          // tet to be positive (off the plane of the other three, by two
          // layer heights beyond it), if that stays above twice the layer.
          int xi = -1, others = 0;
          for (int j = 0; j < 4; ++j)
            if (nt.vertices[j] < base && !(nt.vertices[j] < layer_vertex.size() && layer_vertex[nt.vertices[j]])) xi = j, ++others;
          if (others == 1 && map.is_near(nt.vertices[xi])) {
            std::array<Vector_3, 4> q;
            for (int j = 0; j < 4; ++j) q[j] = point(nt.vertices[j]);
            auto vol = [&](const Vector_3& at) {
              auto qq = q;
              qq[xi] = at;
              return (qq[1] - qq[0]).cross(qq[2] - qq[0]).dot(qq[3] - qq[0]);
            };
            const Vector_3 x0 = q[xi];
            const double v0 = vol(x0);
            const Vector_3 g(vol(x0 + Vector_3::UnitX()) - v0, vol(x0 + Vector_3::UnitY()) - v0, vol(x0 + Vector_3::UnitZ()) - v0);
            const double h = y - opt.law.layer_height(k - 1);
            const Vector_3 to = g.norm() > 0.0 ? Vector_3(x0 + (std::max(0.0, -v0) / g.norm() + 2.0 * h) * g.normalized()) : x0;
            if (g.norm() > 0.0 && body.closest(to).distance > 2.0 * y) off_plane.push_back({nt.vertices[xi], to});
          }
          continue;
        }
        if (!positive(nt.vertices)) continue;  // replaced by the tets of absorb_beyond()
        tets.push_back(nt);
        prism_tet.push_back(0);
      }
      region.insert(region.end(), absorbed.begin(), absorbed.end());
      // The prisms. Labels 0-2: the front triangle's tops in its order, 3-5 their new vertices.
      static constexpr double unit[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
      for (const auto& tri : front) {
        if (!moving[tri[0]] && !moving[tri[1]] && !moving[tri[2]]) continue;
        std::array<Index, 6> label;
        for (int j = 0; j < 3; ++j) {
          label[j] = columns[tri[j]].top;
          label[j + 3] = moving[tri[j]] ? renamed[label[j]] : label[j];
        }
        std::array<Index, 3> key = {label[0], label[1], label[2]};
        std::sort(key.begin(), key.end());
        const auto above = face_subdomain.find(key);
        if (above == face_subdomain.end()) {  // no tet above this front triangle in the cavity
          for (int j = 0; j < 3; ++j)
            if (moving[tri[j]]) blocked[tri[j]] = 1, any_blocked = true;
          continue;
        }
        // The cut of io/prism_layers.h (each quad's diagonal through its
        // lexicographically smallest point), so that the prisms written and
        // read back are cut into these very tets.
        auto lex_less = [&](int x, int z) {
          const Vector_3 px = point(label[x]), pz = point(label[z]);
          return std::lexicographical_compare(px.data(), px.data() + 3, pz.data(), pz.data() + 3);
        };
        const auto staircase = prism_cut(lex_less);
        for (auto st : staircase) {
          auto u = [&](int j) { return Vector_3(unit[st[j]][0], unit[st[j]][1], unit[st[j]][2]); };
          if ((u(1) - u(0)).cross(u(2) - u(0)).dot(u(3) - u(0)) < 0.0) std::swap(st[0], st[1]);
          New_tet nt;
          for (int j = 0; j < 4; ++j) nt.vertices[j] = label[st[j]];
          bool degenerate = false;
          for (int a = 0; a < 4; ++a)
            for (int b = a + 1; b < 4; ++b) degenerate = degenerate || nt.vertices[a] == nt.vertices[b];
          if (degenerate) continue;  // a column that stays
          nt.subdomain = above->second;
          // A face of the prism on a wall its columns slide on: the wall's patch.
          for (int f = 0; f < 4; ++f) {
            std::array<int, 3> lf;
            for (int j = 0; j < 3; ++j) lf[j] = st[tet_face_vertices[f][j]] % 3;
            const Column& c0 = columns[tri[lf[0]]];
            for (const auto& slide_entry : c0.slide) {
              const auto patch = slide_entry.first;  // not a structured binding: clang 14 cannot capture one
              const auto& m = slide_entry.second;
              auto slides = [&](int j) {
                const auto& sl = columns[tri[lf[j]]].slide;
                return std::any_of(sl.begin(), sl.end(), [&](const auto& w) { return w.first == patch; });
              };
              if (!slides(1) || !slides(2)) continue;
              const std::array<Index, 3> fv = {nt.vertices[tet_face_vertices[f][0]], nt.vertices[tet_face_vertices[f][1]],
                                               nt.vertices[tet_face_vertices[f][2]]};
              if (fv[0] == fv[1] || fv[1] == fv[2] || fv[0] == fv[2]) continue;
              const Vector_3 fn = (point(fv[1]) - point(fv[0])).cross(point(fv[2]) - point(fv[0]));
              if (std::abs(fn.normalized().dot(m)) >= 1.0 - 1e-6) nt.patch[f] = patch;
            }
          }
          if (!positive(nt.vertices)) {
            block(nt.vertices);
            continue;
          }
          tets.push_back(nt);
          prism_tet.push_back(1);
        }
      }
      if (any_blocked) {
        // First make room: the vertices of the mesh above in the tets that
        // would invert are pushed away from the body (along ∇Φ, two layer
        // heights, as far as their balls stay positive), then the layer is
        // tried again; a column stops only where that does not help.
        std::sort(offenders.begin(), offenders.end());
        offenders.erase(std::unique(offenders.begin(), offenders.end()), offenders.end());
        bool pushed = false;
        for (Index x : round < 48 ? offenders : std::vector<Index>{}) {
          if (pushes[x] >= opt.pushes_per_layer || !map.is_near(x) || mesh.vertex_class(x) != Vertex_class::interior) continue;
          ++pushes[x];
          const Vector_3 g = map.gradient[x];
          if (!(g.norm() > 0.5)) continue;
          const double h = y - opt.law.layer_height(k - 1);
          pushed = move_vertex_towards(ctx, x, Vector_3(mesh.point(x)) + 2.0 * h * g.normalized()) > 0.0 || pushed;
        }
        if (pushed) {
          ++r.pushed_rounds;
          continue;
        }
        // Pushing does not help: re-mesh the mesh above there (lone
        // vertices moved off a blocking tet's plane, else make_room_above:
        // edge removal, collapses away from the column tops), then try the
        // layer again.
        if (opt.remesh_above && remesh_rounds < opt.remesh_rounds_per_layer) {
          ++remesh_rounds;
          // First the vertices alone in a tet that would invert, moved off
          // the plane of its other three (the engine's trial move).
          std::size_t moved = 0;
          for (const auto& [x, to] : off_plane)
            if (mesh.is_vertex_alive(x) && mesh.vertex_class(x) == Vertex_class::interior && pushes[x] < 2 * opt.pushes_per_layer + 3) {
              ++pushes[x];
              moved += move_vertex_towards(ctx, x, to) > 0.0;
            }
          if (moved) {
            r.moved_off_plane_above += moved;
            ++r.remeshed_rounds;
            continue;
          }
          const auto [removed, made] = make_room_above(ctx, cavity, map, layer_vertex, below, stuck, offenders);
          if (removed + made) {
            r.edges_removed_above += removed;
            r.collapses_above += made;
            ++r.remeshed_rounds;
            renamed.resize(mesh.vertex_capacity(), invalid_index);
            below.resize(mesh.tet_capacity(), 0);
            continue;
          }
        }
        for (std::size_t i = 0; i < columns.size(); ++i)
          if (blocked[i]) {
            moving[i] = 0;
            stop(columns[i], k, "moving the column's top to " + format_point(target[i]) +
                                    " would invert a tet: the layer would collide with the mesh above");
          }
        continue;
      }
      // Every new tet is positive: create the vertices, then the tets.
      std::vector<Index> created_vertex;
      for (std::size_t j = 0; j < placeholder_point.size(); ++j) {
        const std::size_t walls = columns[placeholder_column[j]].slide.size();
        created_vertex.push_back(mesh.add_vertex(
            placeholder_point[j], walls == 0 ? Vertex_class::interior : walls == 1 ? Vertex_class::surface : Vertex_class::ridge));
      }
      for (New_tet& nt : tets)
        for (Index& x : nt.vertices)
          if (x >= base) x = created_vertex[x - base];
      const bool planned = cavity.plan(mesh, region, tets);
      if (!planned && !absorbed.empty()) {
        for (Index v : created_vertex) mesh.remove_vertex(v);
        absorb = false;  // this layer without the swaps: they did not conform
        continue;
      }
      if (!planned) {
        for (Index v : created_vertex) mesh.remove_vertex(v);
        for (std::size_t i = 0; i < columns.size(); ++i)
          if (moving[i])
            stop(columns[i], k, "the layer's prisms would not conform with the mesh around (not inserted)");
        return;
      }
      const std::vector<Index>& made = cavity.commit(mesh);
      r.tets_absorbed_above += absorbed.size();
      below.resize(mesh.tet_capacity(), 0);
      for (std::size_t j = 0; j < made.size(); ++j) below[made[j]] = prism_tet[j];
      prism_count = std::size_t(std::count(prism_tet.begin(), prism_tet.end(), char(1)));
      // Feature edges from a sliding top to the mesh above (a ridge
      // between two walls) now start at its new vertex; the column edge
      // between them is on that ridge too.
      for (std::size_t j = 0; j < created_vertex.size(); ++j) {
        const Column& c = columns[placeholder_column[j]];
        if (c.slide.size() < 2) continue;
        mesh.ball(created_vertex[j], ctx.ball);
        link_of(mesh, created_vertex[j], ctx.ball, link);
        for (Index w : link) {
          if (w < layer_vertex.size() && layer_vertex[w]) continue;
          if (!mesh.is_feature_edge(c.top, w)) continue;
          const int ref = mesh.feature_edge_ref(c.top, w);
          mesh.remove_feature_edge(c.top, w);
          mesh.add_feature_edge(created_vertex[j], w, ref);
          mesh.add_feature_edge(c.top, created_vertex[j], ref);
        }
      }
      for (std::size_t j = 0; j < created_vertex.size(); ++j) {
        Column& c = columns[placeholder_column[j]];
        const Index v = created_vertex[j];
        ctx.set_metric(v, field.at(mesh.point(v)));
        const Index src[1] = {c.top};
        const double w[1] = {1.0};
        ctx.after_split(v, src, w);
        mark_layer_vertex(v);
        column_edges[edge_key(c.top, v)] = 1;
        c.top = v;
        r.column_vertices[c.root].push_back(v);
        new_vertices.push_back(v);
        ++inserted;
      }
      return;
    }
  };
  for (int k = 1; k <= opt.law.layers; ++k) {
    const double y = opt.law.layer_height(k);
    std::size_t inserted = 0, on_edge = 0, in_star = 0;
    new_vertices.clear();
    std::size_t prism_count = 0;
    if (opt.method == Boundary_layer_method::prisms) {
      advance_front(k, y, inserted, prism_count);
    } else {
      for (Column& c : columns) {
        if (!c.growing) continue;
        const Vector_3 P = body.point(c.root);
        if (map.gradient[c.root].norm() < opt.min_gradient) {
          stop(c, k, "|grad phi| = " + std::to_string(map.gradient[c.root].norm()) + " < " +
                         std::to_string(opt.min_gradient) + ": the medial axis, layers from two sides would collide");
          continue;
        }
        const Vector_3 target = P + y * c.n;
        const Body_closest_point at_target = body.closest(target);
        if (std::abs(at_target.distance - y) > opt.collision_tolerance * y) {
          stop(c, k, "the distance at the target is " + std::to_string(at_target.distance) + " for a layer height " +
                         std::to_string(y) + ": another part of the body is nearer, layers would collide");
          continue;
        }
        // The room above: where the ray T + s n leaves the ball of the top.
        mesh.ball(c.top, ctx.ball);
        const Vector_3 T = mesh.point(c.top);
        const double rise = y - (T - P).dot(c.n), room = ray_exit(mesh, ctx.ball, c.top, T, c.n);
        if (!(rise <= opt.max_split_parameter * room)) {
          stop(c, k, "the mesh above the column is at height " + std::to_string((T - P).dot(c.n) + room) +
                         ", too close to the layer height " + std::to_string(y) + ": the layer would collide with the mesh above");
          continue;
        }
        // The edges going up, closest to n first.
        link_of(mesh, c.top, ctx.ball, link);
        candidates.clear();
        for (Index w : link) {
          if (w < layer_vertex.size() && layer_vertex[w]) continue;
          const Vector_3 e = mesh.point(w) - T;
          if (!(e.dot(c.n) > 0.0)) continue;
          candidates.push_back({e.dot(c.n) / e.norm(), w});
        }
        std::sort(candidates.begin(), candidates.end(), std::greater<>());
        // The split of the edge closest to ∇Φ with the new point already on ∇Φ
        // (split and alignment in one cavity) when that keeps every tet
        // positive, else the next closest edges within max_angle, each split
        // at most max_split_parameter along it.
        bool on_boundary = false;
        Index v = invalid_index;
        for (const auto& [cs, w] : candidates) {
          if (cs < cos_max) break;
          const Vector_3 e = mesh.point(w) - T;
          if (rise / e.dot(c.n) > opt.max_split_parameter) continue;
          v = split_edge_at(ctx, cavity, c.top, w, target, on_boundary);
          if (v != invalid_index) break;
        }
        // Else the point on ∇Φ inserted in the star of the column's top: the
        // column edge is then exactly along ∇Φ too. A point off ∇Φ is never
        // inserted: the column stops.
        if (v != invalid_index) {
          ++on_edge;
        } else {
          v = insert_in_star(ctx, cavity, c.top, target);
          if (v != invalid_index) ++in_star;
        }
        if (v == invalid_index) {
          const bool best_on_boundary = !candidates.empty() && edge_on_boundary(ctx, c.top, candidates.front().second);
          stop(c, k, "the point on grad phi at " + format_point(target) + " cannot be inserted without an invalid tet" +
                         (best_on_boundary ? " (the edge closest to grad phi lies on a boundary patch)" : ""));
          continue;
        }
        mark_layer_vertex(v);
        ++inserted;
        column_edges[edge_key(c.top, v)] = 1;
        c.top = v;
        r.column_vertices[c.root].push_back(v);
        new_vertices.push_back(v);
      }
    }
    // Swaps in M_bl around the new layer (column edges kept); a few rounds.
    // Prisms: after the last layer only (unless swap_every_layer): the
    // swaps make tets flat along the body, from tops across several front
    // triangles, which the next layer's new points would invert.
    const bool swap_now = opt.method != Boundary_layer_method::prisms || opt.swap_every_layer || k == opt.law.layers;
    for (int round = 0; swap_now && round < opt.swap_passes; ++round) {
      std::size_t swapped = 0;
      for (Index v : new_vertices) {
        mesh.ball(v, ctx.ball);
        link_of(mesh, v, ctx.ball, link);
        for (Index w : link) {
          if (column_edges.count(edge_key(v, w))) continue;
          // The prisms' edges stay: only edges to the mesh above are offered.
          if (opt.method == Boundary_layer_method::prisms && w < layer_vertex.size() && layer_vertex[w]) continue;
          if (remove_edge(ctx, cavity, v, w)) ++swapped;
        }
      }
      r.swaps += swapped;
      if (!swapped) break;
    }
    r.inserted.push_back(inserted);
    r.split_on_edge.push_back(on_edge);
    r.inserted_in_star.push_back(in_star);
    r.prism_tets.push_back(prism_count);
    if (inserted == columns.size()) r.layers_complete = k;
    if (inserted == 0) break;
  }
  // The layer tets' quality in M_bl.
  {
    std::vector<std::uint8_t> on_column(mesh.vertex_capacity(), 0);
    for (const auto& [root, col] : r.column_vertices)
      for (Index v : col) on_column[v] = 1;
    double sum = 0.0, worst = 1.0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      const auto tv = mesh.tet_vertices(t);
      if (!(on_column[tv[0]] && on_column[tv[1]] && on_column[tv[2]] && on_column[tv[3]])) continue;
      const double q = ctx.quality(tv);
      ++r.layer_tets;
      sum += q, worst = std::min(worst, q);
      if (q < 0.1) ++r.layer_tets_below_0_1;
    }
    if (r.layer_tets) r.layer_quality_min = worst, r.layer_quality_mean = sum / double(r.layer_tets);
  }
  r.tets_after = mesh.number_of_tets();
  r.vertices_after = mesh.number_of_vertices();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace Anisotropic_remeshing_3

#endif
