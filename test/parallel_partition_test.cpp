// Frozen patches (Adapt_parameters::frozen_patches), parts as data
// (parallel/partition.h: extract, merge) and the partitioned driver
// (parallel/partitioned_adapt.h): validity, determinism whatever the thread
// count, former cuts inside later parts, quality near former cuts.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/parallel/partition.h>
#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "test_meshes.h"

namespace parallel_partition_test {

using namespace ar3_test;

using Point = std::array<double, 3>;
using Tri = std::array<Point, 3>;

Point point_of(const Tet_mesh_3& m, Index v) {
  const Vector_3& p = m.point(v);
  return {p[0], p[1], p[2]};
}

/// Everything about a mesh that does not depend on its numbering.
struct Canonical {
  std::set<std::pair<std::array<Point, 4>, int>> tets;
  std::set<std::pair<Tri, int>> faces;  // boundary faces with their patch
  std::set<std::pair<std::array<Point, 2>, int>> ridges;
  std::map<Point, std::pair<int, int>> vertices;  // class, ref
  bool operator==(const Canonical&) const = default;
};

Canonical canonical(const Tet_mesh_3& m) {
  Canonical c;
  for (Index t = 0; t < m.tet_capacity(); ++t) {
    if (!m.is_tet_alive(t)) continue;
    const auto& tv = m.tet_vertices(t);
    std::array<Point, 4> p{point_of(m, tv[0]), point_of(m, tv[1]), point_of(m, tv[2]), point_of(m, tv[3])};
    std::sort(p.begin(), p.end());
    c.tets.insert({p, m.subdomain(t)});
    for (int i = 0; i < 4; ++i) {
      if (m.face_patch(t, i) == no_patch) continue;
      const auto& f = tet_face_vertices[i];
      Tri q{point_of(m, tv[f[0]]), point_of(m, tv[f[1]]), point_of(m, tv[f[2]])};
      std::sort(q.begin(), q.end());
      c.faces.insert({q, m.face_patch(t, i)});
    }
  }
  for (const auto& [key, ref] : m.feature_edges()) {
    std::array<Point, 2> e{point_of(m, Index(key >> 32)), point_of(m, Index(key & 0xffffffffu))};
    std::sort(e.begin(), e.end());
    c.ridges.insert({e, ref});
  }
  for (Index v = 0; v < m.vertex_capacity(); ++v)
    if (m.is_vertex_alive(v)) c.vertices[point_of(m, v)] = {int(m.vertex_class(v)), m.vertex_ref(v)};
  return c;
}

Grid_options grid(int n) {
  Grid_options o;
  o.n = n;
  o.subdomains = 2;
  o.jitter = 0.2;
  o.seed = 7;
  o.ridge_refs = true;
  return o;
}

/// A smooth anisotropic field (test_meshes.h), a little coarser for speed.
Metric_3 test_field(const Vector_3& p) { return Metric_3(0.5 * ar3_test::varying_metric(p).tensor()); }

std::vector<Metric_3> vertex_metrics(const Tet_mesh_3& m) {
  std::vector<Metric_3> out(m.vertex_capacity());
  for (Index v = 0; v < m.vertex_capacity(); ++v)
    if (m.is_vertex_alive(v)) out[v] = test_field(m.point(v));
  return out;
}

TEST(Frozen_patches, FrozenFacesAndVerticesSurviveBitIdentical) {
  Tet_mesh_3 mesh(make_grid(grid(4)));
  const Canonical before = canonical(mesh);
  Adapt_parameters p;
  p.max_passes = 6;
  p.optimization_passes = 2;
  p.frozen_patches = {x_min, first_interface_id};  // a side and the interface between the slabs
  const auto report = adapt(mesh, Analytic_metric_field(test_field), p);
  EXPECT_GT(report.total.splits, 100u);
  EXPECT_GT(report.total.moves, 100u);
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  EXPECT_TRUE(consistent(mesh));
  const Canonical after = canonical(mesh);
  std::size_t frozen_faces = 0;
  for (const auto& [face, patch] : before.faces) {
    if (patch != x_min && patch != first_interface_id) continue;
    ++frozen_faces;
    EXPECT_TRUE(after.faces.count({face, patch})) << "a frozen face of patch " << patch << " changed";
    for (const Point& q : face) EXPECT_TRUE(after.vertices.count(q)) << "a frozen vertex moved or went away";
  }
  EXPECT_GT(frozen_faces, 40u);
  // The other patches were adapted: their faces changed.
  std::size_t other_kept = 0, other = 0;
  for (const auto& [face, patch] : before.faces)
    if (patch != x_min && patch != first_interface_id) ++other, other_kept += after.faces.count({face, patch});
  EXPECT_LT(other_kept, other / 2);
}

TEST(Mesh_parts, ExtractAndMergeWithoutAdaptingGiveTheSameMesh) {
  const Tet_mesh_3 mesh(make_grid(grid(5)));
  const std::vector<double> weight(mesh.tet_capacity(), 1.0);
  const int k = 3;
  const std::vector<int> part_of = slab_partition(mesh, weight, k);
  const auto tets = tets_of_parts(mesh, part_of, k);
  const std::vector<Metric_3> metrics = vertex_metrics(mesh);
  std::vector<Mesh_part> parts;
  std::size_t cut = 0;
  for (int i = 0; i < k; ++i) {
    parts.push_back(extract_part(mesh, part_of, i, tets[std::size_t(i)], metrics));
    EXPECT_GT(parts.back().mesh.number_of_tets(), 100u);
    EXPECT_TRUE(consistent(parts.back().mesh));
    cut += parts.back().cut_faces;
  }
  EXPECT_GT(cut, 20u);
  Merged_parts merged;
  const Tet_mesh_3 back = merge_parts(parts, mesh, merged);
  EXPECT_EQ(back.number_of_vertices(), mesh.number_of_vertices());
  EXPECT_EQ(back.number_of_tets(), mesh.number_of_tets());
  EXPECT_TRUE(canonical(back) == canonical(mesh));
  EXPECT_EQ(merged.cut_faces.size(), cut / 2);
  for (Index v = 0; v < back.vertex_capacity(); ++v)
    EXPECT_EQ(merged.metrics[v].tensor(), test_field(back.point(v)).tensor());
}

// A part whose only free vertex is a ridge vertex c between two cut
// vertices (the part is c's ball): the part's collapse of c onto one of them
// leaves a ridge edge between two cut vertices that is not on the cut's
// faces. The merge once took it for the cut's own (its border with the real
// patches) and dropped it, leaving two ridge vertices of one feature edge;
// the end game's moves made such collapses happen in the partitioned rounds.
TEST(Mesh_parts, ARidgeThePartMadeBetweenCutVerticesSurvivesTheMerge) {
  const Tet_mesh_3 mesh(make_grid(grid(5)));
  ASSERT_TRUE(consistent(mesh));
  Index c = invalid_index;  // a ridge vertex on the edge y = z = 0, away from the corners
  for (Index v = 0; v < mesh.vertex_capacity() && c == invalid_index; ++v)
    if (mesh.is_vertex_alive(v) && mesh.vertex_class(v) == Vertex_class::ridge && mesh.point(v)[1] == 0.0 &&
        mesh.point(v)[2] == 0.0 && mesh.point(v)[0] > 0.3 && mesh.point(v)[0] < 0.7)
      c = v;
  ASSERT_NE(c, invalid_index);
  std::vector<Index> ball;
  mesh.ball(c, ball);
  std::vector<int> part_of(mesh.tet_capacity(), 1);
  for (Index t : ball) part_of[t] = 0;
  const auto tets = tets_of_parts(mesh, part_of, 2);
  const std::vector<Metric_3> metrics = vertex_metrics(mesh);
  std::vector<Mesh_part> parts;
  for (int i = 0; i < 2; ++i) parts.push_back(extract_part(mesh, part_of, i, tets[std::size_t(i)], metrics));
  Tet_mesh_3& m = parts[0].mesh;
  const std::size_t vertices = m.number_of_vertices();
  // Edges of metric length ~0.05: the part wants c gone; only c is free.
  Adapt_parameters p;
  p.frozen_patches = {part_interface_patch};
  p.max_passes = 2, p.optimization_passes = 0;
  adapt(m, Analytic_metric_field([](const Vector_3&) { return Metric_3(); }), p);
  ASSERT_EQ(m.number_of_vertices(), vertices - 1) << "the part's free ridge vertex must be collapsed";
  Merged_parts merged;
  const Tet_mesh_3 back = merge_parts(parts, mesh, merged);
  EXPECT_EQ(back.number_of_vertices(), mesh.number_of_vertices() - 1);
  EXPECT_EQ(back.feature_edges().size(), mesh.feature_edges().size() - 1);
  EXPECT_TRUE(consistent(back));
  EXPECT_TRUE(valid_by_oracle(back.to_mesh_data()));
}

/// A merge source without the source mesh (as ar3-mpi's distributed round 1):
/// the cut's vertices by id, the given corners and ridges; classes from the merged mesh.
struct Cut_vertices_only {
  static constexpr bool own_classes = true;
  const Tet_mesh_3* m;
  Vector_3 point(Index s) const { return m->point(s); }
  int vertex_ref(Index s) const { return m->vertex_ref(s); }
  Vertex_class vertex_class(Index s) const {
    return m->vertex_class(s) == Vertex_class::corner ? Vertex_class::corner : Vertex_class::interior;
  }
  bool is_feature_edge(Index a, Index b) const { return m->is_feature_edge(a, b); }
};

TEST(Mesh_parts, MergeWithTheCutsOwnClassificationGivesTheSameMesh) {
  const Tet_mesh_3 mesh(make_grid(grid(5)));
  const std::vector<double> weight(mesh.tet_capacity(), 1.0);
  const int k = 4;
  const std::vector<int> part_of = rcb_partition(mesh, weight, k);
  const auto tets = tets_of_parts(mesh, part_of, k);
  const std::vector<Metric_3> metrics = vertex_metrics(mesh);
  std::vector<Mesh_part> parts;
  for (int i = 0; i < k; ++i) parts.push_back(extract_part(mesh, part_of, i, tets[std::size_t(i)], metrics));
  Merged_parts merged;
  const Tet_mesh_3 back = merge_parts(parts, Cut_vertices_only{&mesh}, merged);
  EXPECT_GT(merged.cut_vertices, 20u);
  EXPECT_EQ(back.number_of_tets(), mesh.number_of_tets());
  EXPECT_TRUE(canonical(back) == canonical(mesh));
  // Without the merged mesh's own classes the cut vertices would be all interior.
  std::size_t boundary_cut_vertices = 0;
  for (Index v = 0; v < merged.cut_vertices; ++v) boundary_cut_vertices += back.vertex_class(v) != Vertex_class::interior;
  EXPECT_GT(boundary_cut_vertices, 5u);
}

Adapt_parameters partitioned_parameters(int threads) {
  Adapt_parameters p;
  p.max_passes = 6;
  p.optimization_passes = 2;
  p.parts = 3;
  p.threads = threads;
  return p;
}

/// The 4-grid is 1 input tet thick per part: no thickness bound on a forced part count.
Partition_parameters unbounded_parts() {
  Partition_parameters q;
  q.min_forced_part_tets = 0.0;
  return q;
}

TEST(Partitioned_adapt, ValidAndKeepsWhatMustBeKept) {
  const Mesh_data input = make_grid(grid(4));
  const Invariants invariants = Invariants::of(input);
  Tet_mesh_3 mesh(input);
  const auto features = feature_lengths(mesh);
  const auto report = adapt_partitioned(mesh, Analytic_metric_field(test_field), partitioned_parameters(2), unbounded_parts());
  ASSERT_GE(report.rounds.size(), 2u);
  EXPECT_EQ(report.rounds[0].parts, 3);
  const Mesh_data out = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(out));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, out));
  EXPECT_TRUE(on_patch_planes(out, grid(4)));
  for (const auto& [ref, length] : features) EXPECT_NEAR(feature_lengths(mesh).at(ref), length, 1e-12);
  for (int patch : patch_ids(out)) EXPECT_NE(patch, part_interface_patch);
}

TEST(Partitioned_adapt, OneAndTwoThreadsGiveTheSameMesh) {
  Tet_mesh_3 a(make_grid(grid(4))), b(make_grid(grid(4)));
  adapt_partitioned(a, Analytic_metric_field(test_field), partitioned_parameters(1), unbounded_parts());
  adapt_partitioned(b, Analytic_metric_field(test_field), partitioned_parameters(2), unbounded_parts());
  EXPECT_TRUE(same_mesh(a.to_mesh_data(), b.to_mesh_data()));
  EXPECT_GT(a.number_of_tets(), 1000u);
}

TEST(Partitioned_adapt, FormerCutsAreInsideLaterPartsAndFreeThere) {
  Tet_mesh_3 mesh(make_grid(grid(4)));
  const int k = 3;
  std::vector<Metric_3> metrics = vertex_metrics(mesh);
  const std::vector<double> weight(mesh.tet_capacity(), 1.0);
  std::vector<int> part_of = slab_partition(mesh, weight, k);
  auto tets = tets_of_parts(mesh, part_of, k);
  std::vector<Mesh_part> parts;
  Adapt_parameters p;
  p.max_passes = 4;
  p.frozen_patches = {part_interface_patch};
  for (int i = 0; i < k; ++i) {
    parts.push_back(extract_part(mesh, part_of, i, tets[std::size_t(i)], metrics));
    p.keep_metrics = true;
    parts.back().metrics = adapt(parts.back().mesh, Analytic_metric_field(test_field), p).metrics;
  }
  Merged_parts merged;
  Tet_mesh_3 round1 = merge_parts(parts, mesh, merged);
  ASSERT_TRUE(valid_by_oracle(round1.to_mesh_data()));
  const std::vector<Face_key> former = merged.cut_faces;
  ASSERT_GT(former.size(), 10u);
  // Round 2: bands around the former cuts, the rest kept.
  const int n = band_partition(round1, former, 2, part_of);
  ASSERT_GE(n, 2);
  tets = tets_of_parts(round1, part_of, n);
  std::map<Face_key, std::vector<int>> sides;
  for (Index t = 0; t < round1.tet_capacity(); ++t) {
    if (!round1.is_tet_alive(t)) continue;
    const auto& tv = round1.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      const auto& f = tet_face_vertices[i];
      const Face_key key = face_key(tv[f[0]], tv[f[1]], tv[f[2]]);
      if (std::binary_search(former.begin(), former.end(), key)) sides[key].push_back(part_of[t]);
    }
  }
  ASSERT_EQ(sides.size(), former.size());
  for (const auto& [key, s] : sides) {
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0], s[1]) << "a former cut face is on a cut again";
    EXPECT_LT(s[0], n - 1) << "a former cut face is in the part kept as it is";
  }
  // Offered to the operators: none of its vertices is on a cut of round 2
  // (so none is frozen there), and round 2 does change those faces.
  std::set<Point> new_cut;
  for (int i = 0; i < n; ++i) {
    Mesh_part part = extract_part(round1, part_of, i, tets[std::size_t(i)], merged.metrics);
    for (const auto& cp : part.cut_points) new_cut.insert(cp.first);
  }
  for (const Face_key& f : former)
    for (Index v : f) EXPECT_FALSE(new_cut.count(point_of(round1, v))) << "a former cut vertex is frozen again";
  parts.clear();
  for (int i = 0; i < n; ++i) {
    parts.push_back(extract_part(round1, part_of, i, tets[std::size_t(i)], merged.metrics));
    if (i + 1 == n) continue;  // the rest, kept
    p.keep_metrics = true;
    parts.back().metrics = adapt(parts.back().mesh, Analytic_metric_field(test_field), p).metrics;
  }
  Merged_parts merged2;
  const Tet_mesh_3 round2 = merge_parts(parts, round1, merged2);
  EXPECT_TRUE(valid_by_oracle(round2.to_mesh_data()));
  std::size_t former_kept = 0;
  std::set<Point> round2_points;
  for (Index v = 0; v < round2.vertex_capacity(); ++v)
    if (round2.is_vertex_alive(v)) round2_points.insert(point_of(round2, v));
  std::set<Index> former_vertices;
  for (const Face_key& f : former) former_vertices.insert(f.begin(), f.end());
  for (Index v : former_vertices) former_kept += round2_points.count(point_of(round1, v));
  EXPECT_LT(former_kept, former_vertices.size()) << "no former cut vertex was moved or removed";
}

TEST(Partitioned_adapt, TetsNearFormerCutsAreAsGoodAsTheRest) {
  Tet_mesh_3 mesh(make_grid(grid(8)));
  // Where the first round cuts (2 parts, as the driver makes them): the x
  // range of its cut faces.
  std::vector<Metric_3> metrics = vertex_metrics(mesh);
  const std::vector<double> predicted = parallel_detail::predicted_tets(mesh, metrics);
  const std::vector<int> part_of = slab_partition(mesh, predicted, 2);
  std::vector<std::pair<double, double>> cut_ranges(1, {1e300, -1e300});
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(t, i);
      if (n == invalid_index || part_of[n] <= part_of[t]) continue;
      const auto& f = tet_face_vertices[i];
      auto& r = cut_ranges[std::size_t(part_of[t])];
      double x = 0.0;  // the cut face's centroid
      for (int c = 0; c < 3; ++c) x += mesh.point(mesh.tet_vertices(t)[f[c]])[0] / 3.0;
      r.first = std::min(r.first, x), r.second = std::max(r.second, x);
    }
  Adapt_parameters p = partitioned_parameters(2);
  p.parts = 2;
  adapt_partitioned(mesh, Analytic_metric_field(test_field), p);
  const Analytic_metric_field field(test_field);
  const Remeshing_context<Tet_mesh_3, Analytic_metric_field<Metric_3 (*)(const Vector_3&)>> ctx(mesh, field);
  // Two layers of tets (centroids about half an extent apart): the median
  // tet extent along x, from the cut's face centroids to the tet centroids.
  std::vector<double> extents;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    double lo = 1e300, hi = -1e300;
    for (Index v : mesh.tet_vertices(t)) lo = std::min(lo, mesh.point(v)[0]), hi = std::max(hi, mesh.point(v)[0]);
    extents.push_back(hi - lo);
  }
  std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
  const double reach = extents[extents.size() / 2];
  double near_min = 1.0, rest_min = 1.0, near_sum = 0.0, rest_sum = 0.0;
  std::size_t near_n = 0, rest_n = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto& tv = mesh.tet_vertices(t);
    const double x = 0.25 * (mesh.point(tv[0])[0] + mesh.point(tv[1])[0] + mesh.point(tv[2])[0] + mesh.point(tv[3])[0]);
    bool near = false;
    for (const auto& [a, b] : cut_ranges) near = near || (x >= a - reach && x <= b + reach);
    const double q = ctx.tet_quality(t);
    if (near) near_min = std::min(near_min, q), near_sum += q, ++near_n;
    else rest_min = std::min(rest_min, q), rest_sum += q, ++rest_n;
  }
  ASSERT_GT(near_n, 100u);
  ASSERT_GT(rest_n, 100u) << "cut x in [" << cut_ranges[0].first << ", " << cut_ranges[0].second << "], reach " << reach;
  const double near_mean = near_sum / double(near_n), rest_mean = rest_sum / double(rest_n);
  EXPECT_GE(near_min, rest_min - 0.05) << "near " << near_min << ", rest " << rest_min;
  EXPECT_GE(near_mean, rest_mean - 0.02) << "near " << near_mean << ", rest " << rest_mean;
}

TEST(Mesh_parts, SplitLargePartsBisectsTheBandsOnlyAndKeepsTheRestLast) {
  const Tet_mesh_3 mesh(make_grid(grid(5)));
  const std::vector<double> weight(mesh.tet_capacity(), 1.0);
  std::vector<int> part = slab_partition(mesh, weight, 3);  // parts 0, 1 "bands", 2 the rest
  std::vector<std::size_t> before(3, 0);
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) ++before[std::size_t(part[t])];
  const std::size_t max_tets = before[0] / 3;
  std::vector<int> split = part;
  const int n = split_large_parts(mesh, split, 3, 2, max_tets);
  ASSERT_GE(n, 1 + 2 * 4);  // each band of ~3 × max_tets: 4 pieces at least (bisection), plus the rest
  std::vector<std::size_t> size(std::size_t(n), 0);
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    ASSERT_GE(split[t], 0);
    ASSERT_LT(split[t], n);
    ++size[std::size_t(split[t])];
    EXPECT_EQ(split[t] == n - 1, part[t] == 2) << "the rest must stay whole and last";
  }
  for (int k = 0; k + 1 < n; ++k) {
    EXPECT_LE(size[std::size_t(k)], max_tets);
    EXPECT_GT(size[std::size_t(k)], max_tets / 3);
  }
  EXPECT_EQ(size.back(), before[2]);
  std::vector<int> again = part;
  EXPECT_EQ(split_large_parts(mesh, again, 3, 2, max_tets), n);
  EXPECT_EQ(again, split);
}

TEST(Mesh_parts, GrowByFaceLayersAddsOneRingOfFaceNeighboursPerLayer) {
  const Tet_mesh_3 mesh(make_grid(grid(4)));
  const std::size_t nt = mesh.tet_capacity();
  Index seed = 0;
  while (!mesh.is_tet_alive(seed)) ++seed;
  // The reference: the tets at face distance <= L from the seed, by a breadth-first walk.
  std::vector<int> distance(nt, -1);
  std::vector<Index> queue{seed};
  distance[seed] = 0;
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(queue[h], i);
      if (n != invalid_index && distance[n] < 0) distance[n] = distance[queue[h]] + 1, queue.push_back(n);
    }
  for (int layers : {0, 1, 2, 3}) {
    std::vector<std::uint8_t> in(nt, 0);
    in[seed] = 1;
    grow_by_face_layers(mesh, in, {seed}, layers);
    std::size_t count = 0;
    for (Index t = 0; t < nt; ++t) {
      EXPECT_EQ(bool(in[t]), distance[t] >= 0 && distance[t] <= layers) << "tet " << t << ", " << layers << " layers";
      count += in[t];
    }
    if (layers > 0) EXPECT_GT(count, 1u);
  }
}

TEST(Mesh_parts, CombinedVerdictNamesTheFirstFailingRank) {
  // The ranks' verdicts as mpi::allreduce_verdict combines them (a fake list:
  // the MPI form takes the minimum failing rank and the failure count).
  EXPECT_EQ(combined_verdict(std::vector<std::string>{"", "", ""}), "");
  EXPECT_EQ(combined_verdict(std::vector<std::string>{}), "");
  const std::string one = combined_verdict(std::vector<std::string>{"", "1 negative tet", ""});
  EXPECT_EQ(one, verdict_message(1, 3, 1, "1 negative tet"));
  EXPECT_NE(one.find("rank 1 of 3"), std::string::npos) << one;
  EXPECT_NE(one.find("1 rank failed"), std::string::npos) << one;
  EXPECT_NE(one.find("1 negative tet"), std::string::npos) << one;
  const std::string two = combined_verdict(std::vector<std::string>{"", "", "a", "b"});
  EXPECT_NE(two.find("rank 2 of 4"), std::string::npos) << two;
  EXPECT_NE(two.find("2 ranks failed"), std::string::npos) << two;
  EXPECT_EQ(two.substr(two.size() - 3), ": a") << "the first failing rank's report";
}

TEST(Partitioned_adapt, CutRefinedBeforeTheFirstRound) {
  Tet_mesh_3 mesh(make_grid(grid(4)));
  std::vector<Metric_3> metrics = vertex_metrics(mesh);
  const std::vector<double> weight(mesh.tet_capacity(), 1.0);
  std::vector<int> part = slab_partition(mesh, weight, 2);
  const Analytic_metric_field field(test_field);
  auto cut_lengths = [&](double& longest) {
    const Vertex_metric_field vf(metrics);
    const Remeshing_context<Tet_mesh_3, Vertex_metric_field> ctx(mesh, vf);
    std::size_t n = 0;
    longest = 0.0;
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      for (int i = 0; i < 4; ++i) {
        const Index o = mesh.neighbor(t, i);
        if (o == invalid_index || part[o] == part[t]) continue;
        const auto& f = tet_face_vertices[i];
        const auto& tv = mesh.tet_vertices(t);
        for (int e = 0; e < 3; ++e) longest = std::max(longest, ctx.edge_length(tv[f[e]], tv[f[(e + 1) % 3]]));
        ++n;
      }
    }
    return n;
  };
  double longest_before = 0.0, longest_after = 0.0;
  const std::size_t faces_before = cut_lengths(longest_before);
  ASSERT_GT(longest_before, 2.0);
  const std::size_t splits =
      parallel_detail::refine_cut(mesh, part, metrics, nullptr, field, std::sqrt(2.0), 8, nullptr, nullptr);
  EXPECT_GT(splits, 50u);
  ASSERT_EQ(part.size(), mesh.tet_capacity());
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      EXPECT_TRUE(part[t] == 0 || part[t] == 1);
    }
  const std::size_t faces_after = cut_lengths(longest_after);
  EXPECT_GT(faces_after, 2 * faces_before);
  EXPECT_LT(longest_after, 0.75 * longest_before);
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  EXPECT_TRUE(consistent(mesh));
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)  // new vertices carry the field's metric
    if (mesh.is_vertex_alive(v)) {
      EXPECT_TRUE(std::isfinite(metrics[v].determinant()));
      EXPECT_GT(metrics[v].determinant(), 0.0);
    }
}

TEST(Partitioned_adapt, SplitBandsGiveARoundThreeAndTheSameMeshOnOneAndTwoThreads) {
  Partition_parameters q = unbounded_parts();
  q.band_piece_tets = 1500;  // the test's band is a few thousand tets: bisect it
  Tet_mesh_3 a(make_grid(grid(4))), b(make_grid(grid(4)));
  Adapt_parameters p = partitioned_parameters(1);
  p.parts = 2;
  p.max_passes = 4, p.optimization_passes = 1;  // the rounds are what is tested: fewer passes, a faster test
  const auto ra = adapt_partitioned(a, Analytic_metric_field(test_field), p, q);
  p.threads = 2;
  const auto rb = adapt_partitioned(b, Analytic_metric_field(test_field), p, q);
  ASSERT_EQ(ra.rounds.size(), 3u) << "the bisection's cut crosses round 1's: a third round around it";
  EXPECT_GE(ra.rounds[1].parts, 2);
  EXPECT_LT(ra.rounds[2].adapted_tets, ra.rounds[1].adapted_tets);
  EXPECT_TRUE(same_mesh(a.to_mesh_data(), b.to_mesh_data()));
  EXPECT_TRUE(valid_by_oracle(a.to_mesh_data()));
  EXPECT_TRUE(consistent(a));
}

/// The faces between tets of different parts (face keys, sorted).
std::vector<Face_key> cut_faces_of(const Tet_mesh_3& m, const std::vector<int>& part) {
  std::vector<Face_key> out;
  for (Index t = 0; t < m.tet_capacity(); ++t) {
    if (!m.is_tet_alive(t)) continue;
    const auto& tv = m.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      const Index n = m.neighbor(t, i);
      if (n == invalid_index || n < t || part[n] == part[t]) continue;
      const auto& f = tet_face_vertices[i];
      out.push_back(face_key(tv[f[0]], tv[f[1]], tv[f[2]]));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Mesh_parts, CoordinateBisectionIsBalancedAndThick) {
  const Tet_mesh_3 mesh(make_grid(grid(6)));
  const std::vector<Metric_3> metrics = vertex_metrics(mesh);
  const std::vector<double> weight = parallel_detail::predicted_tets(mesh, metrics);
  double total = 0.0, largest = 0.0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) total += weight[t], largest = std::max(largest, weight[t]);
  for (int k : {3, 4, 5, 7, 8}) {
    const std::vector<int> part = rcb_partition(mesh, weight, k);
    std::vector<double> w(std::size_t(k), 0.0);
    for (Index t = 0; t < mesh.tet_capacity(); ++t) {
      if (!mesh.is_tet_alive(t)) continue;
      ASSERT_GE(part[t], 0);
      ASSERT_LT(part[t], k);
      w[std::size_t(part[t])] += weight[t];
    }
    // The stated bound: within ceil(log2 k) of the largest tet weight of total / k.
    const double bound = std::ceil(std::log2(double(k))) * largest;
    for (int i = 0; i < k; ++i)
      EXPECT_LE(std::abs(w[std::size_t(i)] - total / k), bound) << k << " parts, part " << i;
    EXPECT_EQ(rcb_partition(mesh, weight, k), part) << "not deterministic";
    EXPECT_EQ(first_partition(mesh, weight, k), part);
  }
  // Thick parts: 4 parts cut by about two planes of the cube, slabs by three.
  const auto rcb_cut = cut_faces_of(mesh, rcb_partition(mesh, weight, 4));
  const auto slab_cut = cut_faces_of(mesh, slab_partition(mesh, weight, 4));
  EXPECT_LT(double(rcb_cut.size()), 0.8 * double(slab_cut.size()));
  EXPECT_EQ(first_partition(mesh, weight, 2), slab_partition(mesh, weight, 2));
}

TEST(Mesh_parts, FacesFrozenInRoundOneAreInsidePartsOfRoundTwoOrThree) {
  // Round 1: 4 parts (coordinate bisection: the cuts cross); round 2: the
  // bands, bisected (small pieces), whose cuts cross round 1's; round 3: the
  // bands around the vertices frozen in both, as the driver makes them.
  const Tet_mesh_3 mesh(make_grid(grid(6)));
  const std::vector<double> weight = parallel_detail::predicted_tets(mesh, vertex_metrics(mesh));
  Partition_parameters q;
  q.band_layers = 1;
  q.band_piece_tets = 300;
  std::vector<int> part1 = first_partition(mesh, weight, 4);
  const std::vector<Face_key> cut1 = cut_faces_of(mesh, part1);
  ASSERT_GT(cut1.size(), 100u);
  auto positions = [&](const std::vector<Face_key>& faces, const std::vector<std::array<double, 3>>* within) {
    std::vector<std::array<double, 3>> out;
    for (const Face_key& f : faces)
      for (Index v : f) {
        const Point p = point_of(mesh, v);
        if (!within || std::binary_search(within->begin(), within->end(), p)) out.push_back(p);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  const auto frozen1 = positions(cut1, nullptr);
  std::vector<int> part2;
  const int n2 = later_partition(mesh, frozen1, 2, q, part2);
  ASSERT_GE(n2, 3) << "the band must be bisected for the test";
  const std::vector<Face_key> cut2 = cut_faces_of(mesh, part2);
  const auto frozen12 = positions(cut2, &frozen1);
  ASSERT_FALSE(frozen12.empty()) << "the bisection's cut crosses round 1's";
  std::vector<int> part3;
  const int n3 = later_partition(mesh, frozen12, 3, q, part3);
  const std::vector<Face_key> cut3 = cut_faces_of(mesh, part3);
  EXPECT_TRUE(positions(cut3, &frozen12).empty()) << "a vertex frozen in every round";
  // Each face of round 1's cut: inside an adapted part (not the rest) of round 2, or else of round 3.
  std::map<Face_key, std::vector<std::pair<int, int>>> sides;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto& tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      const auto& f = tet_face_vertices[i];
      const Face_key key = face_key(tv[f[0]], tv[f[1]], tv[f[2]]);
      if (std::binary_search(cut1.begin(), cut1.end(), key)) sides[key].push_back({part2[t], part3[t]});
    }
  }
  ASSERT_EQ(sides.size(), cut1.size());
  std::size_t in_round2 = 0, in_round3 = 0;
  for (const auto& [key, s] : sides) {
    ASSERT_EQ(s.size(), 2u);
    if (s[0].first == s[1].first && s[0].first < n2 - 1) {
      ++in_round2;
    } else {
      EXPECT_EQ(s[0].second, s[1].second) << "a face frozen in rounds 1 and 2 is on round 3's cut";
      EXPECT_LT(s[0].second, n3 - 1) << "a face frozen in rounds 1 and 2 is in round 3's rest";
      ++in_round3;
    }
  }
  EXPECT_GT(in_round2, in_round3);
  EXPECT_GT(in_round3, 0u);
}

TEST(Partitioned_adapt, FourPartsGiveTheSamePartsAndMeshOnOneAndTwoThreads) {
  Tet_mesh_3 a(make_grid(grid(4))), b(make_grid(grid(4)));
  Adapt_parameters p = partitioned_parameters(1);
  p.parts = 4;
  p.max_passes = 4, p.optimization_passes = 1;
  const auto ra = adapt_partitioned(a, Analytic_metric_field(test_field), p, unbounded_parts());
  p.threads = 2;
  const auto rb = adapt_partitioned(b, Analytic_metric_field(test_field), p, unbounded_parts());
  ASSERT_EQ(ra.rounds.size(), rb.rounds.size());
  ASSERT_GE(ra.rounds.size(), 2u);
  EXPECT_EQ(ra.rounds[0].parts, 4);
  for (std::size_t r = 0; r < ra.rounds.size(); ++r) {
    EXPECT_EQ(ra.rounds[r].parts, rb.rounds[r].parts);
    EXPECT_EQ(ra.rounds[r].adapted_tets, rb.rounds[r].adapted_tets);
    EXPECT_EQ(ra.rounds[r].cut_faces, rb.rounds[r].cut_faces);
  }
  EXPECT_TRUE(same_mesh(a.to_mesh_data(), b.to_mesh_data()));
  EXPECT_TRUE(valid_by_oracle(a.to_mesh_data()));
  EXPECT_TRUE(consistent(a));
}

TEST(Partitioned_adapt, ForcedPartsLoweredOnATooCoarseInput) {
  // Parts at least 3 input tets thick per axis: the 4-grid (tets about 1/4
  // across) holds one, the 8-grid two per axis.
  const Tet_mesh_3 coarse(make_grid(grid(4))), finer(make_grid(grid(8)));
  EXPECT_EQ(resolution_parts(coarse, 3.0), 1);
  EXPECT_EQ(resolution_parts(finer, 3.0), 8);
  EXPECT_EQ(resolution_parts(finer, 0.0), std::numeric_limits<int>::max());
  Tet_mesh_3 mesh(make_grid(grid(4)));
  Adapt_parameters p = partitioned_parameters(1);
  p.max_passes = 2, p.optimization_passes = 0;
  const auto report = adapt_partitioned(mesh, Analytic_metric_field(test_field), p);
  EXPECT_TRUE(report.rounds.empty()) << "the serial engine, no parts";
}

}  // namespace parallel_partition_test
