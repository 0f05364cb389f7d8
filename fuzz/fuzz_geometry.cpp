// libFuzzer target: the --geometry text format (geometry/geometry_file.h).
// Allowed outcomes: a geometry (then every surface is projected onto, to fuzz
// the closest-point code on the parsed parameters too) or an ar3 Error whose
// message starts with the file name.
#include "fuzz_common.h"

#include <Anisotropic_remeshing_3/geometry/geometry_file.h>

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ar3 = Anisotropic_remeshing_3;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ar3_fuzz::expect_data_or_error([&] {
    const ar3::Analytic_geometry_3 g = ar3::parse_geometry(text, "fuzz.geometry");
    for (const auto& [patch, surface] : g.surfaces()) {
      const ar3::Surface_projection q = surface.project(ar3::Vector_3(0.3, -0.2, 0.7));
      // Parameters are finite and checked: the projection must be finite.
      if (!std::isfinite(q.point.norm())) std::abort();
    }
  });
  return 0;
}
