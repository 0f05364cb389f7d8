// Anisotropic_remeshing_3 — the one exception type of the library.
#ifndef ANISOTROPIC_REMESHING_3_ERROR_H
#define ANISOTROPIC_REMESHING_3_ERROR_H

#include <stdexcept>
#include <string>

namespace Anisotropic_remeshing_3 {

/// Thrown for bad input (files, metrics, parameters) and for broken invariants.
/// The message always names the file (when there is one), the place (line,
/// byte offset or entity) and what was expected, so a user can act on it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace Anisotropic_remeshing_3

#endif
