// Anisotropic_remeshing_3 — the quality acceptance rule of every operation.
//
// With Q in [0, 1], Q_old the worst quality of the cavity removed and Q_new
// the worst of the cavity that replaces it, an operation is accepted iff
//     Q_new ≥ Q_old / q_r   and   Q_new ≥ q_a.
// q_r ≥ 1 relaxes the rule (quality may drop, which lets the mesh leave local
// minima, as in simulated annealing) and decreases to 1 pass after pass; at
// the end q_a is raised to the worst quality of the mesh so nothing gets worse.
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_QUALITY_ACCEPTANCE_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_QUALITY_ACCEPTANCE_H

#include <Anisotropic_remeshing_3/error.h>

#include <cmath>
#include <string>

namespace Anisotropic_remeshing_3 {

struct Quality_acceptance {
  double relative = 1.0;  ///< q_r ≥ 1
  double absolute = 0.0;  ///< q_a in [0, 1)

  bool accepts(double q_old, double q_new) const { return q_new >= q_old / relative && q_new >= absolute; }

  /// q_r for pass k (0-based) of n: geometric decrease from q_r0 to 1 over
  /// the first n − 1 passes, then 1.
  static double relaxation_schedule(double q_r0, int pass, int passes) {
    if (q_r0 < 1.0) throw Error("relative quality tolerance q_r must be >= 1, got " + std::to_string(q_r0));
    if (passes <= 1 || pass >= passes - 1) return 1.0;
    const double t = double(pass) / double(passes - 1);
    return std::pow(q_r0, 1.0 - t);
  }
};

}  // namespace Anisotropic_remeshing_3

#endif
