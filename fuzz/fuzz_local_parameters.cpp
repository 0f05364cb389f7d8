// libFuzzer target: the local parameter file of `ar3 adapt --local-parameters`
// (io/local_parameters.h). What parses is then resolved against a small mesh
// with named and unnamed patches and subdomains, so name resolution and its
// messages are fuzzed too. See fuzz_common.h.
#include <Anisotropic_remeshing_3/io/local_parameters.h>

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ar3 = Anisotropic_remeshing_3;
  static const ar3::Mesh_data mesh = [] {
    ar3::Mesh_data m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
    m.tetrahedron_refs = {1, 2};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 4, 3}, {2, 3, 4}, {1, 2, 4}};
    m.triangle_refs = {1, 1, 2, 2, 5, 5};
    m.patch_names = {{1, "wall"}, {2, "far field"}};
    m.subdomain_names = {{1, "fluid"}};
    return m;
  }();
  std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  ar3_fuzz::expect_data_or_error([&] {
    const ar3::io::Local_parameter_file file = ar3::io::read_local_parameters_from_memory(bytes, "fuzz.par");
    const ar3::Local_parameters p = ar3::io::resolve_local_parameters(file, mesh, "fuzz.mesh");
    (void)ar3::io::local_parameters_summary(p, mesh);
    std::vector<int> patches, subdomains;
    for (const auto& [id, s] : p.patches) patches.push_back(id);
    for (const auto& [id, s] : p.subdomains) subdomains.push_back(id);
    const ar3::Size_bounds b = ar3::local_size_bounds(p, patches, subdomains);
    if (!(b.hmin <= b.hmax)) std::abort();  // the rule: hmax wins over a larger hmin
  });
  return 0;
}
