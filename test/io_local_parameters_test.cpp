// Tests of io/local_parameters.h: the local parameter file of `ar3 adapt
// --local-parameters`, every error path of the parser, and the resolution
// of patch and subdomain names against a mesh's names.
#include <Anisotropic_remeshing_3/io/local_parameters.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <string>

using namespace Anisotropic_remeshing_3;

namespace local_parameters_io_test {

io::Local_parameter_file parse(const std::string& text) {
  return io::read_local_parameters_from_memory(std::span<const char>(text.data(), text.size()), "case.par");
}
std::string parse_error(const std::string& text) {
  return ar3_test::error_of([&] { parse(text); });
}

/// Two tets, patches 1 "wall", 2 "far field", 5 (unnamed); subdomains 1 "fluid" and 3.
Mesh_data named_mesh() {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tetrahedron_refs = {1, 3};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 4, 3}, {2, 3, 4}, {1, 2, 4}};
  m.triangle_refs = {1, 1, 2, 2, 5, 5};
  m.patch_names = {{1, "wall"}, {2, "far field"}};
  m.subdomain_names = {{1, "fluid"}};
  return m;
}

TEST(Local_parameter_file, ReadsEntriesCommentsQuotesAndNumbers) {
  const auto f = parse(
      "# local parameters\n"
      "\n"
      "patch wall hmax=0.02 hausd=0.001   # the body\n"
      "  patch\t\"far field\"\thmin=0.5\r\n"
      "patch 5 hmin=1e-3 hmax=2\n"
      "subdomain fluid hmax=0.25\n"
      "subdomain 3 hmin=0.125");
  ASSERT_EQ(f.entries.size(), 5u);
  EXPECT_FALSE(f.entries[0].subdomain);
  EXPECT_EQ(f.entries[0].entity, "wall");
  EXPECT_EQ(f.entries[0].line, 3);
  EXPECT_EQ(*f.entries[0].size.hmax, 0.02);
  EXPECT_EQ(*f.entries[0].size.hausd, 0.001);
  EXPECT_FALSE(f.entries[0].size.hmin);
  EXPECT_EQ(f.entries[1].entity, "far field");
  EXPECT_EQ(*f.entries[1].size.hmin, 0.5);
  EXPECT_EQ(f.entries[1].line, 4);
  EXPECT_EQ(*f.entries[2].size.hmin, 1e-3);
  EXPECT_TRUE(f.entries[3].subdomain);
  EXPECT_EQ(f.entries[4].entity, "3");
  EXPECT_EQ(f.entries[4].line, 7);

  const Local_parameters p = io::resolve_local_parameters(f, named_mesh(), "case.mesh", {0.01, 4.0});
  EXPECT_EQ(p.hmin, 0.01);
  EXPECT_EQ(p.hmax, 4.0);
  ASSERT_EQ(p.patches.size(), 3u);
  EXPECT_EQ(*p.patches.at(1).hmax, 0.02);
  EXPECT_EQ(*p.patches.at(2).hmin, 0.5);
  EXPECT_EQ(*p.patches.at(5).hmax, 2.0);
  EXPECT_EQ(*p.subdomains.at(1).hmax, 0.25);
  EXPECT_EQ(*p.subdomains.at(3).hmin, 0.125);
  EXPECT_EQ(p.patch_hausdorff(), (std::map<int, double>{{1, 0.001}}));
  EXPECT_TRUE(p.has_size_bounds());
  EXPECT_EQ(io::local_parameters_summary(p, named_mesh()),
            "patch wall (1) hmax 0.02 hausd 0.001; patch far field (2) hmin 0.5; patch 5 hmin 0.001 hmax 2; "
            "subdomain fluid (1) hmax 0.25; subdomain 3 hmin 0.125");
}

TEST(Local_parameter_file, HausdOnlyHasNoSizeBounds) {
  const Local_parameters p = io::resolve_local_parameters(parse("patch 1 hausd=0.1\n"), named_mesh(), "m");
  EXPECT_FALSE(p.has_size_bounds());
  EXPECT_EQ(p.patch_hausdorff(), (std::map<int, double>{{1, 0.1}}));
}

TEST(Local_parameter_file, EachErrorNamesFileLineAndWhatWasExpected) {
  EXPECT_EQ(parse_error("# nothing\n\n"),
            "case.par: no entry: expected lines such as 'patch wall hmax=0.1' or 'subdomain 1 hmin=0.01'");
  EXPECT_EQ(parse_error("\nface wall hmax=1\n"),
            "case.par: line 2: expected 'patch' or 'subdomain' to start an entry, got 'face'");
  EXPECT_EQ(parse_error("patch\n"), "case.par: line 1: 'patch' needs a patch number or name");
  EXPECT_EQ(parse_error("subdomain hmax=1\n"), "case.par: line 1: 'subdomain' needs a subdomain number or name");
  EXPECT_EQ(parse_error("patch wall\n"), "case.par: line 1: patch 'wall' sets nothing: expected hmin=H, hmax=H or hausd=E");
  EXPECT_EQ(parse_error("subdomain 2 # nothing\n"),
            "case.par: line 1: subdomain '2' sets nothing: expected hmin=H, hmax=H");
  EXPECT_EQ(parse_error("patch wall size=1\n"),
            "case.par: line 1: expected hmin=H, hmax=H or hausd=E, got 'size=1'");
  EXPECT_EQ(parse_error("patch wall hmax 1\n"), "case.par: line 1: expected hmin=H, hmax=H or hausd=E, got 'hmax'");
  EXPECT_EQ(parse_error("subdomain 1 hausd=0.1\n"),
            "case.par: line 1: hausd is the surface tolerance of a boundary patch: a subdomain takes hmin and hmax only");
  EXPECT_EQ(parse_error("patch wall hmax=1 hmax=2\n"), "case.par: line 1: hmax given twice");
  EXPECT_EQ(parse_error("patch wall hmax=-1\n"), "case.par: line 1: hmax: expected a positive number, got '-1'");
  EXPECT_EQ(parse_error("patch wall hmin=0\n"), "case.par: line 1: hmin: expected a positive number, got '0'");
  EXPECT_EQ(parse_error("patch wall hmax=\n"), "case.par: line 1: hmax: expected a positive number, got ''");
  EXPECT_EQ(parse_error("patch wall hmax=nan\n"), "case.par: line 1: hmax: expected a positive number, got 'nan'");
  EXPECT_EQ(parse_error("patch wall hmax=inf\n"), "case.par: line 1: hmax: expected a positive number, got 'inf'");
  EXPECT_EQ(parse_error("patch wall hausd=1cm\n"), "case.par: line 1: hausd: expected a positive number, got '1cm'");
  EXPECT_EQ(parse_error("patch wall hmin=2 hmax=1\n"),
            "case.par: line 1: hmin 2 is larger than hmax 1: expected hmin <= hmax");
  EXPECT_EQ(parse_error("patch wall hmax=1\n# again\npatch wall hmin=0.1\n"),
            "case.par: line 3: patch 'wall' is already given on line 1");
  EXPECT_EQ(parse_error("patch \"far field hmax=1\n"),
            "case.par: line 1: a name opened by '\"' is not closed on the line");
  EXPECT_EQ(parse_error("patch \"\" hmax=1\n"), "case.par: line 1: an empty name \"\"");
  EXPECT_EQ(parse_error("patch \"far\"field hmax=1\n"),
            "case.par: line 1: expected a blank after the closing '\"' of \"far\"");
  EXPECT_EQ(parse_error("patch far\"field\" hmax=1\n"),
            "case.par: line 1: a '\"' inside a word: quote the whole name");
  EXPECT_EQ(parse_error(std::string("patch 1 hmax=1\npatch 2\0 hmax=1\n", 31)),
            "case.par: line 2: a NUL byte: expected a text file");
  EXPECT_EQ(parse_error("\x01\x02 wall\n"), "case.par: line 1: expected 'patch' or 'subdomain' to start an entry, got '\?\?'");
  // A patch and a subdomain may share a number: they are different entities.
  EXPECT_EQ(parse("patch 1 hmax=1\nsubdomain 1 hmax=2\n").entries.size(), 2u);
}

TEST(Local_parameter_file, UnknownEntitiesListTheMeshsOwn) {
  const Mesh_data m = named_mesh();
  auto resolve_error = [&](const std::string& text) {
    return ar3_test::error_of([&] { io::resolve_local_parameters(parse(text), m, "case.mesh"); });
  };
  EXPECT_EQ(resolve_error("patch 1 hmax=1\npatch nose hmax=1\n"),
            "case.par: line 2: no patch named 'nose' in case.mesh; its patches: wall (1), far field (2), 5");
  EXPECT_EQ(resolve_error("patch 4 hmax=1\n"),
            "case.par: line 1: no patch '4' in case.mesh; its patches: wall (1), far field (2), 5");
  EXPECT_EQ(resolve_error("subdomain solid hmax=1\n"),
            "case.par: line 1: no subdomain named 'solid' in case.mesh; its subdomains: fluid (1), 3");
  // A name that only a subdomain has is not a patch.
  EXPECT_EQ(resolve_error("patch fluid hmax=1\n"),
            "case.par: line 1: no patch named 'fluid' in case.mesh; its patches: wall (1), far field (2), 5");
  // The same patch by its number and by its name.
  EXPECT_EQ(resolve_error("patch 1 hmax=1\npatch wall hmin=0.1\n"),
            "case.par: line 2: patch 'wall' is patch 1, already given on line 1");
  Mesh_data bare = m;
  bare.triangles.clear(), bare.triangle_refs.clear();
  EXPECT_EQ(ar3_test::error_of([&] { io::resolve_local_parameters(parse("patch 1 hmax=1\n"), bare, "bare.mesh"); }),
            "case.par: line 1: no patch '1' in bare.mesh; its patches: none");
}

TEST(Local_parameter_file, MissingFileIsAnError) {
  EXPECT_EQ(ar3_test::error_of([] { io::read_local_parameters("/nonexistent/case.par"); }),
            "/nonexistent/case.par: cannot open the local parameter file");
}

TEST(Local_parameter_file, LibraryParametersAreChecked) {
  Local_parameters p;
  p.patches[3].hmax = -1.0;
  EXPECT_EQ(ar3_test::error_of([&] { p.check(); }), "local parameters: patch 3: hmax must be a positive number, got -1.000000");
  p.patches[3] = {.hmin = 2.0, .hmax = 1.0};
  EXPECT_HAS(ar3_test::error_of([&] { p.check(); }), "patch 3: hmin 2.000000 is larger than hmax 1.000000");
  p.patches.clear();
  p.subdomains[1].hausd = 0.1;
  EXPECT_EQ(ar3_test::error_of([&] { p.check(); }),
            "local parameters: subdomain 1: hausd is a tolerance of boundary patches");
  p.subdomains.clear();
  p.hmin = 2.0, p.hmax = 1.0;
  EXPECT_EQ(ar3_test::error_of([&] { p.check(); }), "local parameters: the global bounds need 0 <= hmin <= hmax");
  p.hmin = 0.0;
  p.check();
}

}  // namespace local_parameters_io_test
