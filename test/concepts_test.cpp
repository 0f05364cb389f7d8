// Tests of concepts.h: which types model Remeshable_mesh_3, its named
// refinements (Cavity_vetoing_mesh_3, Cavity_observing_mesh_3,
// Move_vetoing_mesh_3), Metric_field_3 and the field's optional hooks
// (Split_placing_metric_field_3, Move_placing_metric_field_3,
// Rewrapping_metric_field_3).
// A type missing one requirement is rejected (the compile-time error it gets
// at a call of adapt() is tested by concepts_compile_fail.sh).
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/bounded_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/local_parameters.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>

#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <gtest/gtest.h>

namespace {

namespace ar3 = Anisotropic_remeshing_3;
using Remeshing_tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<CGAL::Exact_predicates_inexact_constructions_kernel>;

/// Everything of Tet_mesh_3 but one requirement: remove_tet.
struct Mesh_without_remove_tet : ar3::Tet_mesh_3 {
  void remove_tet(ar3::Index) = delete;
};
/// Everything but the shell (a requirement that joined the concept with the CGAL backend).
struct Mesh_without_shell : ar3::Tet_mesh_3 {
  void shell(ar3::Index, ar3::Index, std::vector<ar3::Index>&, ar3::Index) const = delete;
};
/// Everything but compact() (the renumbering between passes).
struct Mesh_without_compact : ar3::Tet_mesh_3 {
  std::vector<ar3::Index> compact() = delete;
};
/// A wrong return type: tet_vertices must give 4 indices.
struct Mesh_with_wrong_tet_vertices : ar3::Tet_mesh_3 {
  int tet_vertices(ar3::Index) const { return 0; }
};
/// The concept before point evaluation with a hint: metrics per vertex number.
struct Field_with_vertex_metric {
  ar3::Metric_3 vertex_metric(ar3::Index, const ar3::Vector_3&) const { return {}; }
  ar3::Metric_3 interpolate(const ar3::Vector_3&, std::span<const ar3::Metric_3>, std::span<const double>) const {
    return {};
  }
};
struct Field_without_interpolate {
  ar3::Metric_3 metric(const ar3::Vector_3&, ar3::Location_hint&) const { return {}; }
};

static_assert(ar3::Remeshable_mesh_3<ar3::Tet_mesh_3>);
static_assert(ar3::Remeshable_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
static_assert(!ar3::Remeshable_mesh_3<Mesh_without_remove_tet>);
static_assert(!ar3::Remeshable_mesh_3<Mesh_without_shell>);
static_assert(!ar3::Remeshable_mesh_3<Mesh_without_compact>);
static_assert(!ar3::Remeshable_mesh_3<Mesh_with_wrong_tet_vertices>);
static_assert(!ar3::Remeshable_mesh_3<int>);
static_assert(ar3::Metric_field_3<ar3::Analytic_metric_field<ar3::Metric_3 (*)(const ar3::Vector_3&)>>);
static_assert(ar3::Metric_field_3<ar3::Vertex_metric_field>);
static_assert(!ar3::Metric_field_3<Field_without_interpolate>);
static_assert(!ar3::Metric_field_3<Field_with_vertex_metric>);
// The named refinements for the optional members: the CGAL backend has all
// three (its mesh is embedded in the triangulation's exterior), Tet_mesh_3 none.
static_assert(ar3::Cavity_vetoing_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
static_assert(ar3::Cavity_observing_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
static_assert(ar3::Move_vetoing_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
static_assert(!ar3::Cavity_vetoing_mesh_3<ar3::Tet_mesh_3>);
static_assert(!ar3::Cavity_observing_mesh_3<ar3::Tet_mesh_3>);
static_assert(!ar3::Move_vetoing_mesh_3<ar3::Tet_mesh_3>);
/// A refinement's member on a type that is no Remeshable_mesh_3 does not make it one.
struct Move_veto_only {
  bool accepts_move(ar3::Index, const ar3::Vector_3&) const { return true; }
};
static_assert(!ar3::Move_vetoing_mesh_3<Move_veto_only>);
/// The wrong result type (not convertible to bool) is not the refinement.
struct Mesh_with_void_accepts_move : ar3::Tet_mesh_3 {
  void accepts_move(ar3::Index, const ar3::Vector_3&) const {}
};
static_assert(!ar3::Move_vetoing_mesh_3<Mesh_with_void_accepts_move>);
// The field's optional hooks: local parameters have all three, and keep the
// two placing ones through the engine's bounds; an analytic field none.
using Analytic = ar3::Analytic_metric_field<ar3::Metric_3 (*)(const ar3::Vector_3&)>;
using Local = ar3::Local_size_field<Analytic, ar3::Tet_mesh_3>;
static_assert(ar3::Split_placing_metric_field_3<Local, ar3::Tet_mesh_3>);
static_assert(ar3::Move_placing_metric_field_3<Local, ar3::Tet_mesh_3>);
static_assert(ar3::Rewrapping_metric_field_3<Local, ar3::Vertex_metric_field>);
static_assert(ar3::Split_placing_metric_field_3<ar3::Bounded_metric_field<Local>, ar3::Tet_mesh_3>);
static_assert(ar3::Move_placing_metric_field_3<ar3::Bounded_metric_field<Local>, ar3::Tet_mesh_3>);
static_assert(!ar3::Split_placing_metric_field_3<Analytic, ar3::Tet_mesh_3>);
static_assert(!ar3::Move_placing_metric_field_3<ar3::Bounded_metric_field<Analytic>, ar3::Tet_mesh_3>);
static_assert(!ar3::Rewrapping_metric_field_3<Analytic, ar3::Vertex_metric_field>);

TEST(Concepts, ModelsAndNonModels) {
  EXPECT_TRUE(ar3::Remeshable_mesh_3<ar3::Tet_mesh_3>);
  EXPECT_TRUE(ar3::Remeshable_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
  EXPECT_FALSE(ar3::Remeshable_mesh_3<Mesh_without_remove_tet>);
  EXPECT_FALSE(ar3::Remeshable_mesh_3<Mesh_without_shell>);
  EXPECT_FALSE(ar3::Remeshable_mesh_3<Mesh_without_compact>);
  EXPECT_FALSE(ar3::Metric_field_3<Field_without_interpolate>);
  EXPECT_TRUE(ar3::Move_vetoing_mesh_3<ar3::Triangulation_3_mesh<Remeshing_tr>>);
  EXPECT_FALSE(ar3::Move_vetoing_mesh_3<ar3::Tet_mesh_3>);
  EXPECT_FALSE(ar3::Move_vetoing_mesh_3<Mesh_with_void_accepts_move>);
}

}  // namespace
