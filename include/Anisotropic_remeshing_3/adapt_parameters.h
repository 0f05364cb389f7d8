// Anisotropic_remeshing_3 — what adapt() (adapt.h) is asked and what it
// reports: Adapt_parameters (every default the documented one), the reports
// per pass, per round of the partitioned driver and per call, the time per
// phase, and what adapt() returns (Adapt_result: the report and the outputs).
#ifndef ANISOTROPIC_REMESHING_3_ADAPT_PARAMETERS_H
#define ANISOTROPIC_REMESHING_3_ADAPT_PARAMETERS_H

#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/operators/adapt_visitor.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>  // Operation_counts

#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Wall time per phase of adapt() (seconds), when Adapt_parameters::profile is set.
struct Phase_times {
  double metric = 0.0;      ///< metric evaluation: vertex metrics at the start, the field at new and moved points (inside the other phases too)
  double gradation = 0.0;   ///< grading the vertex metrics (hgrad > 1)
  double collapse = 0.0, split = 0.0, swap = 0.0, smooth = 0.0;
  double projection = 0.0;  ///< boundary vertices onto the true geometry
  double validity = 0.0;    ///< the validator callback
  double report = 0.0;      ///< edge lists, quality summaries, progress lines
  double renumber = 0.0;    ///< Morton renumbering
};

/// What one pass did and how the mesh stands after it.
struct Pass_report {
  int pass = 0;
  bool optimization = false;
  int parts = 0;  ///< a round of the partitioned driver: the parts it adapted (0: a pass of adapt())
  Operation_counts counts;
  std::size_t vertices = 0, tets = 0;
  double worst_quality = 0.0, mean_quality = 0.0;
  double unit_share = 0.0;  ///< share of edges with length in [1/√2, √2]
  double seconds = 0.0;     ///< elapsed since the start of adapt()
};

/// One round of the partitioned driver (parallel/partitioned_adapt.h).
struct Round_report {
  int round = 0;
  int parts = 0;                   ///< parts adapted in this round
  std::size_t adapted_tets = 0;    ///< tets in those parts (at the start of the round)
  std::size_t cut_faces = 0;       ///< frozen cut faces, counted from each side
  Operation_counts counts;
  double seconds = 0.0;            ///< the whole round (wall)
  double extract_seconds = 0.0, adapt_seconds = 0.0, merge_seconds = 0.0;  ///< its steps (wall)
  double part_seconds_sum = 0.0, part_seconds_max = 0.0;  ///< adapt() of the parts: their sum and the longest
};

/// What adapt() did: per pass, in total, and how long it took.
struct Adapt_report {
  std::vector<Pass_report> passes;
  std::vector<Round_report> rounds;  ///< partitioned driver: one per round (then `passes` has one per round too)
  int threads = 1;                   ///< threads the parts ran on
  Operation_counts total;
  double seconds = 0.0;
  bool converged = false;
  std::size_t gradation_sweeps = 0;
  std::string stopped;  ///< why the growth guard stopped the size passes (empty: it did not)
  double first_relaxation = 0.0;  ///< q_r of the first size pass
  bool profiled = false;          ///< `phases` was measured
  Phase_times phases;
  std::size_t metric_evaluations = 0;  ///< field evaluations at new and moved points (when profiled)
};

/// Parameters of adapt(); every default is the documented one.
struct Adapt_parameters {
  int max_passes = 10;            ///< size passes (collapse, split, swap, smooth) at most
  int optimization_passes = 4;    ///< swap + smooth passes at the end, q_a = worst quality
  /// The end game (adapt.h, polish_worst_tets): tets below polish_quality get
  /// swaps and optimisation-based smoothing of their vertices, q_a at the
  /// worst quality, for at most polish_rounds rounds (0: none). Its moves keep
  /// each vertex's unit edges and its ball's mean quality (optimize_vertex).
  /// 4 lifts the cube chain's worst tet from 0.492 to 0.601 (doc/engine.md).
  double polish_quality = 0.6;
  int polish_rounds = 4;
  double hgrad = 0.0;             ///< gradation β (> 1 to grade the field; ≤ 1: off)
  Gradation_law gradation_law = Gradation_law::anisotropic;
  double hmin = 0.0;              ///< smallest size allowed (0: none)
  double hmax = std::numeric_limits<double>::infinity();  ///< largest size allowed
  double max_anisotropy = 0.0;    ///< largest size ratio in one metric (0: none)
  double relative_tolerance = 1e6;  ///< q_r of the first pass (≥ 1; scaled down for inputs near unit, see adaptive_relaxation), decreasing geometrically to 1 at the last size pass: coarse anisotropic meshes must get worse in metric before they get better
  double absolute_tolerance = 0.0;  ///< q_a during the size passes
  int smoothing_sweeps = 2;       ///< smoothing sweeps per pass
  double swap_quality = 0.6;      ///< tets below this quality are worked on by swaps
  /// Swap edges of the boundary too (two triangles of a patch exchanged for
  /// the other two on the same four points, within 45° and no farther from
  /// the surface). The CGAL Triangulation_3 backend refuses them: it cannot
  /// yet re-plan its exterior cells for them.
  bool boundary_swaps = true;
  bool validate_each_pass = false;  ///< call `validator` after each pass
  /// The true geometry of boundary patches: new and moved boundary points go
  /// on it, and boundary vertices off it are moved onto it before the first
  /// pass and after each pass. Null: the discrete surface (Hermite curves,
  /// local quadrics). Must outlive adapt().
  const Boundary_projector* geometry = nullptr;
  /// The input's boundary as a surface (e.g. a Reference_surface_3 of its
  /// triangles): vertices of curved patches without a true geometry are
  /// smoothed on it, so the surface never drifts from the input facets.
  /// Null: such vertices do not move. Must outlive adapt().
  const Boundary_projector* initial_surface = nullptr;
  bool keep_boundary = false;  ///< leave boundary vertices, edges and faces untouched (--nosurf)
  /// With a `geometry`: the geometric check of boundary edges (as a Hausdorff
  /// tolerance). A boundary edge on one patch whose midpoint lies farther than
  /// this from the patch's geometry is split, whatever its metric length, and
  /// a collapse that would make such an edge is refused: a curvature peak
  /// narrower than the edges (a metric known at vertices cannot see it) is
  /// resolved. 0: no check (ar3 adapt: --hausd EPS with --geometry).
  double hausd = 0.0;
  /// Frozen boundary patches (sorted ids): their faces and the faces' vertices
  /// come out bit-identical (never moved, removed, split, collapsed or swapped;
  /// no projection). Interior edges between frozen vertices may still be split
  /// or swapped. The parallel driver freezes part interfaces this way
  /// (parallel/partition.h), boundary layers their layers.
  std::vector<int> frozen_patches{};
  /// Threads of the partitioned driver (parallel/partitioned_adapt.h; 0: all
  /// cores). adapt() itself is serial. The parts depend on the mesh only, so
  /// the result does not depend on this number.
  int threads = 0;
  /// Parts of the partitioned driver: 1 (the default) the serial engine, no
  /// parts; 0 from the mesh and metric size only (never from `threads`); K > 1
  /// that many. The default stays serial until curved and CAD boundaries are
  /// measured by parts too (doc/parallel.md: on the ×4 step, 2 threads 1.82×
  /// the serial engine, worst tet 0.399 against 0.439).
  int parts = 1;
  double convergence_ratio = 1e-3;  ///< stop size passes when splits + collapses ≤ this × vertices
  /// Growth guard: stop growing (no more size passes, no splits after) once
  /// the mesh has more than this × the vertices its metric's complexity
  /// predicts on the current mesh (2 per unit of ∫ √det M) and more than 1000.
  /// 0: never (ar3 adapt: 4).
  double max_vertex_ratio = 0.0;
  /// Scale q_r of the first pass by how far the input is from a unit mesh:
  /// q_r0 = relative_tolerance ^ t, t = 0 when at least `near_unit_share` of
  /// the edges are unit, 1 when at most `far_unit_share` are, linear between.
  /// A coarse mesh gets the full relaxation; a mesh already near unit
  /// (re-adaptation) starts at q_r = 1 and is not made worse first.
  bool adaptive_relaxation = true;
  double near_unit_share = 0.99;
  /// With adaptive_relaxation, an input near unit (share ≥ near_unit_share)
  /// smooths only by moves that raise their ball's worst quality by more
  /// than this (in place of smooth_min_gain when larger): re-adapting an
  /// adapted mesh made some 1 700 moves per pass of gains near rounding.
  double near_unit_smooth_min_gain = 1e-2;
  /// With adaptive_relaxation, the same gain from the pass after a size pass
  /// whose splits + collapses are at most this × vertices (the mesh is
  /// settled): re-adapting the cube chain's cycle-6 mesh (98.96 % unit by
  /// the engine's count, under near_unit_share) made some 2 300 moves per
  /// pass that changed neither the worst nor the mean quality.
  double settled_ratio = 2e-3;
  double far_unit_share = 0.96;
  double far_length = 2.0 * 1.4142135623730951;  ///< an edge needing more than one split
  /// Split and collapse must not undo each other: a collapse that would leave
  /// an edge longer than this is refused (√2: it would be split again) ...
  double collapse_max_length = 1.6;
  /// ... and a split that would leave an edge shorter than this is refused
  /// (1/√2: it would be collapsed again), unless the split edge is longer than
  /// `far_length` (a coarse edge must be cut whatever it leaves).
  double split_min_length = 0.0;
  /// Smoothing revisits a vertex whose ball was only reshaped by moves when
  /// the ball holds a tet below this quality (1: always).
  double smooth_poor_quality = 1.0;
  /// Optimisation passes stop when one raises the worst quality by no more
  /// than this and the mean by no more than a tenth of it.
  double optimization_gain = 1e-3;
  double smooth_min_gain = 0.0;  ///< a move must raise the worst quality of its ball by more than this
  bool profile = false;  ///< time the phases (Adapt_report::phases); a little overhead on metric evaluations

  // ---- the inputs that are not numbers (CGAL's named parameters) ----
  /// Called with each pass's report as it ends (a line of progress); the
  /// partitioned driver calls it once per round.
  std::function<void(const Pass_report&)> on_pass{};
  /// Called after each pass when validate_each_pass is set; throws on an invalid mesh.
  std::function<void(int pass)> validator{};
  /// Fields at the vertices of the input (solutions), `values` indexed by the
  /// input's vertex indices. Not owned: adapt() copies them once when it
  /// starts (so they must only live until then); they ride along, linearly
  /// interpolated at new and moved vertices, and Adapt_result::vertex_fields
  /// holds them at the vertices of the result.
  std::span<const Vertex_field> vertex_fields{};
  /// Return the metric at every vertex of the result (Adapt_result::metrics).
  bool keep_metrics = false;
  /// Hooks around every split, collapse, swap and move (operators/adapt_visitor.h);
  /// null: none. Not owned; must outlive adapt(). Vertex indices are the
  /// mesh's own, so the partitioned driver refuses a visitor when it cuts
  /// the mesh into parts (parts = 1 runs the serial engine).
  Adapt_visitor* visitor = nullptr;
};

/// What adapt() returns: its report (the Adapt_report members), and the
/// outputs asked for by Adapt_parameters, in the result's final numbering.
struct Adapt_result : Adapt_report {
  /// The metric at every vertex of the result (Adapt_parameters::keep_metrics; else empty).
  std::vector<Metric_3> metrics;
  /// Adapt_parameters::vertex_fields at the vertices of the result (empty without them).
  std::vector<Vertex_field> vertex_fields;
};

}  // namespace Anisotropic_remeshing_3

#endif
