// Anisotropic_remeshing_3 — local parameters, as mmg3d's: hmin, hmax and
// hausd per boundary patch, hmin and hmax per subdomain.
//
// Where they act:
//   - the size bounds clamp the metric of a vertex by where the vertex is: a
//     vertex on a boundary patch (a face of its ball carries the patch id,
//     interfaces included) takes that patch's bounds; a vertex in the tets
//     of a subdomain takes that subdomain's bounds. New vertices take the
//     bounds of where they are made (a split: the patches of the faces
//     holding the split edge, the subdomains of its shell; a move: the
//     vertex's own ball), so a patch with a small hmax stays fine as it is
//     refined and smoothed;
//   - per bound (hmin and hmax separately), a patch entry wins over a
//     subdomain entry at the patch's vertices (it is the more specific); several entries
//     of the same kind at one vertex (a ridge between two patches, an
//     interface between two subdomains) combine to the tightest: the largest
//     hmin and the smallest hmax; where none is given the global bound
//     (Local_parameters::hmin/hmax) holds; when hmin ends up above hmax,
//     hmax wins (a fine patch stays fine up to its edges);
//   - hausd per patch is the surface-deviation tolerance of that patch: it
//     goes to the surface metric (Surface_metric_parameters::patch_hausdorff),
//     not to this wrapper.
// The wrapper Local_size_field clamps the metric of another field this way.
// It must be the field given to adapt() (not wrapped in another field): the
// engine asks it for the metric of a new vertex with the vertex's place
// (metric_at_split / metric_at_move); with --hgrad the graded vertex metrics
// are clamped again (with_field), so gradation cannot undo a local hmin.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LOCAL_PARAMETERS_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_LOCAL_PARAMETERS_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/metric_fields/metric_field_ref.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// What one patch or subdomain asks for; a bound not given is not set.
struct Local_size {
  std::optional<double> hmin{}, hmax{};
  std::optional<double> hausd{};  ///< patches only: the surface-deviation tolerance
};

/// The library's local parameters (what `ar3 adapt --local-parameters FILE`
/// reads, ids resolved; see io/local_parameters.h for the file).
struct Local_parameters {
  std::map<int, Local_size> patches;     ///< by patch id (triangle ref)
  std::map<int, Local_size> subdomains;  ///< by subdomain id (tetrahedron ref); hausd unused
  double hmin = 0.0;                                      ///< the global bounds where no entry gives one
  double hmax = std::numeric_limits<double>::infinity();

  /// Any size bound per patch or subdomain (else only hausd: nothing to clamp).
  bool has_size_bounds() const {
    for (const auto* m : {&patches, &subdomains})
      for (const auto& [id, s] : *m)
        if (s.hmin || s.hmax) return true;
    return false;
  }
  /// The per-patch hausd, for Surface_metric_parameters::patch_hausdorff.
  std::map<int, double> patch_hausdorff() const {
    std::map<int, double> h;
    for (const auto& [id, s] : patches)
      if (s.hausd) h[id] = *s.hausd;
    return h;
  }
  /// Throws unless every value is a positive finite number and hmin <= hmax per entry.
  void check(const std::string& what = "local parameters") const {
    auto positive = [&](const std::optional<double>& x, const char* name, const char* kind, int id) {
      if (x && !(*x > 0.0 && std::isfinite(*x)))
        throw Error(what + ": " + kind + " " + std::to_string(id) + ": " + name + " must be a positive number, got " +
                    std::to_string(*x));
    };
    for (const auto& [kind, m] : {std::pair{"patch", &patches}, std::pair{"subdomain", &subdomains}})
      for (const auto& [id, s] : *m) {
        positive(s.hmin, "hmin", kind, id), positive(s.hmax, "hmax", kind, id), positive(s.hausd, "hausd", kind, id);
        if (s.hmin && s.hmax && *s.hmin > *s.hmax)
          throw Error(what + ": " + kind + " " + std::to_string(id) + ": hmin " + std::to_string(*s.hmin) +
                      " is larger than hmax " + std::to_string(*s.hmax));
        if (s.hausd && m == &subdomains)
          throw Error(what + ": subdomain " + std::to_string(id) + ": hausd is a tolerance of boundary patches");
      }
    if (!(hmin >= 0.0) || !(hmax > 0.0) || hmin > hmax)
      throw Error(what + ": the global bounds need 0 <= hmin <= hmax");
  }
};

/// The size bounds of one place (a vertex, or where a new vertex is made).
struct Size_bounds {
  double hmin = 0.0;
  double hmax = std::numeric_limits<double>::infinity();
};

/// The bounds at a place touching these patches and subdomains (the rule at
/// the top of this file). Ids without an entry are ignored.
inline Size_bounds local_size_bounds(const Local_parameters& p, std::span<const int> patches,
                                     std::span<const int> subdomains) {
  std::optional<double> lo[2], hi[2];  // [0] patches, [1] subdomains
  auto take = [&](const std::map<int, Local_size>& m, std::span<const int> ids, int k) {
    for (int id : ids) {
      const auto it = m.find(id);
      if (it == m.end()) continue;
      if (it->second.hmin) lo[k] = lo[k] ? std::max(*lo[k], *it->second.hmin) : *it->second.hmin;
      if (it->second.hmax) hi[k] = hi[k] ? std::min(*hi[k], *it->second.hmax) : *it->second.hmax;
    }
  };
  take(p.patches, patches, 0);
  take(p.subdomains, subdomains, 1);
  Size_bounds b;
  b.hmin = lo[0] ? *lo[0] : lo[1] ? *lo[1] : p.hmin;
  b.hmax = hi[0] ? *hi[0] : hi[1] ? *hi[1] : p.hmax;
  if (b.hmin > b.hmax) b.hmin = b.hmax;
  return b;
}

/// m with its sizes (λ^-1/2) clamped to [b.hmin, b.hmax], eigenvectors kept.
inline Metric_3 clamp_sizes(const Metric_3& m, const Size_bounds& b) {
  if (b.hmin <= 0.0 && !std::isfinite(b.hmax)) return m;
  return m.bounded(b.hmin > 0.0 ? b.hmin : 1e-300, std::isfinite(b.hmax) ? b.hmax : 1e300);
}

/// The patches and subdomains at vertex v of `mesh`, from the tets of its
/// ball: the patch ids of the ball's faces through v and the ball's subdomains.
template <Remeshable_mesh_3 Mesh>
void vertex_place(const Mesh& mesh, Index v, std::span<const Index> ball, std::vector<int>& patches,
                  std::vector<int>& subdomains) {
  patches.clear(), subdomains.clear();
  for (Index t : ball) {
    const int iv = mesh.local_index(t, v);
    for (int i = 0; i < 4; ++i)
      if (i != iv && mesh.face_patch(t, i) != no_patch) patches.push_back(mesh.face_patch(t, i));
    subdomains.push_back(mesh.subdomain(t));
  }
}

/// The same where edge (a, b) is split: the patch ids of the shell's faces
/// holding the edge, and the shell's subdomains.
template <Remeshable_mesh_3 Mesh>
void edge_place(const Mesh& mesh, Index a, Index b, std::span<const Index> shell, std::vector<int>& patches,
                std::vector<int>& subdomains) {
  patches.clear(), subdomains.clear();
  for (Index t : shell) {
    const int ia = mesh.local_index(t, a), ib = mesh.local_index(t, b);
    for (int i = 0; i < 4; ++i)
      if (i != ia && i != ib && mesh.face_patch(t, i) != no_patch) patches.push_back(mesh.face_patch(t, i));
    subdomains.push_back(mesh.subdomain(t));
  }
}

/// `field` with its sizes clamped by the local parameters at every vertex of
/// `mesh` (the mesh adapt() works on: it is read, never changed, here) and at
/// every new vertex. The field and the parameters are held (the field by
/// value, Metric_field_ref(f) to refer to one; the parameters shared by
/// copies); `mesh` is referred to and must outlive it.
template <Metric_field_3 Field, Remeshable_mesh_3 Mesh>
class Local_size_field {
 public:
  /// Holds `field` and `parameters` (checked); refers to `mesh`.
  Local_size_field(Field field, const Mesh& mesh, Local_parameters parameters)
      : Local_size_field(std::move(field), mesh, std::make_shared<const Local_parameters>(std::move(parameters))) {}
  /// The same with parameters shared with other fields (not null).
  Local_size_field(Field field, const Mesh& mesh, std::shared_ptr<const Local_parameters> parameters)
      : f_(std::move(field)), mesh_(&mesh), p_(std::move(parameters)), sized_(p_->has_size_bounds()) {
    p_->check();
  }

  /// The metric at x; at vertex `hint.vertex` of the mesh, clamped by the
  /// bounds of its place there, elsewhere by the global bounds.
  Metric_3 metric(const Vector_3& x, Location_hint& hint) const {
    const Index v = hint.vertex;
    const Metric_3 m = f_.metric(x, hint);
    if (!sized_ || v == invalid_index || v >= mesh_->vertex_capacity() || !mesh_->is_vertex_alive(v))
      return clamp_sizes(m, global());
    auto& s = scratch();
    mesh_->ball(v, s.tets);
    vertex_place(*mesh_, v, std::span<const Index>(s.tets), s.patches, s.subdomains);
    return clamp_sizes(m, local_size_bounds(*p_, s.patches, s.subdomains));
  }
  /// Without a place (a caller other than the engine's operators): the global bounds.
  Metric_3 interpolate(const Vector_3& x, std::span<const Metric_3> c, std::span<const double> w) const {
    return clamp_sizes(f_.interpolate(x, c, w), global());
  }
  /// The metric of the vertex that splits edge (a, b) at x (split_edge.h).
  template <class M>
  Metric_3 metric_at_split(const M& mesh, Index a, Index b, std::span<const Index> shell, const Vector_3& x,
                           std::span<const Metric_3> c, std::span<const double> w) const {
    const Metric_3 m = f_.interpolate(x, c, w);
    if (!sized_) return clamp_sizes(m, global());
    auto& s = scratch();
    edge_place(mesh, a, b, shell, s.patches, s.subdomains);
    return clamp_sizes(m, local_size_bounds(*p_, s.patches, s.subdomains));
  }
  /// The metric of vertex v moved to x (smooth_vertex.h); `ball` is v's ball.
  template <class M>
  Metric_3 metric_at_move(const M& mesh, Index v, std::span<const Index> ball, const Vector_3& x,
                          std::span<const Metric_3> c, std::span<const double> w) const {
    const Metric_3 m = f_.interpolate(x, c, w);
    if (!sized_) return clamp_sizes(m, global());
    auto& s = scratch();
    vertex_place(mesh, v, ball, s.patches, s.subdomains);
    return clamp_sizes(m, local_size_bounds(*p_, s.patches, s.subdomains));
  }
  /// The same local clamp around another field (adapt() with hgrad > 1: the
  /// graded vertex metrics), referred to: `inner` must outlive the result.
  template <Metric_field_3 Inner>
  Local_size_field<Metric_field_ref<Inner>, Mesh> with_field(const Inner& inner) const {
    return Local_size_field<Metric_field_ref<Inner>, Mesh>(Metric_field_ref(inner), *mesh_, p_);
  }

  const Local_parameters& parameters() const { return *p_; }

 private:
  struct Scratch {
    std::vector<Index> tets;
    std::vector<int> patches, subdomains;
  };
  static Scratch& scratch() {
    static thread_local Scratch s;
    return s;
  }
  Size_bounds global() const { return {p_->hmin, p_->hmax}; }

  Field f_;
  const Mesh* mesh_;
  std::shared_ptr<const Local_parameters> p_;
  bool sized_;
};

}  // namespace Anisotropic_remeshing_3

#endif
