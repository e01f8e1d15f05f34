// Malformed inputs: each gives an InputError whose what() names the file, the right line (found
// here independently, by searching the text the test built) and the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/grid.hpp"
#include "tests/test_util.hpp"

namespace {

using namespace liftoff;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
int line_of(const std::string& text, const std::string& needle, size_t from = 0) {
  size_t pos = text.find(needle, from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << needle << "' not in the text";
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}
std::string replace_first(std::string s, const std::string& from, const std::string& to) {
  size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the text";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

struct Expect {
  std::string file;
  int line;
  std::string field;
  std::string message_part;
};

template <class F>
void expect_input_error(F&& f, const Expect& w) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected " << w.file << ":" << w.line << " field '" << w.field
                  << "')";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), w.file) << what;
    EXPECT_EQ(e.line(), w.line) << what;
    EXPECT_EQ(e.field(), w.field) << what;
    const std::string where = w.file + (w.line > 0 ? ":" + std::to_string(w.line) : std::string()) +
                              ": " +
                              (w.field.empty() ? std::string() : "field '" + w.field + "': ");
    EXPECT_EQ(what.compare(0, where.size(), where), 0)
        << what << "\n(expected to start with '" << where << "')";
    EXPECT_NE(what.find(w.message_part), std::string::npos)
        << what << "\n(expected to contain '" << w.message_part << "')";
  }
}

struct Own {
  std::string run = slurp(test::source_path("examples/own-cml/run.dat"));
  std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
};

// ------------------------------------------------------------------ CML

void cml_truncated_files() {
  Own o;
  // rail.dat cut inside rail 3's vertex list
  const size_t cut = o.rail.find("1.0000E-03      7.5000E-04");
  const std::string rail = o.rail.substr(0, cut);
  const int last = static_cast<int>(std::count(rail.begin(), rail.end(), '\n'));
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", last, "rail 3 vertex 2 x", "unexpected end of file"});
  // run.dat cut after the load records
  const std::string run = o.run.substr(0, o.run.find("***************Grid Control"));
  const int run_last = static_cast<int>(std::count(run.begin(), run.end(), '\n'));
  expect_input_error([&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", run_last, "a header line", "unexpected end of file"});
  // empty rail.dat
  expect_input_error([&] { parse_cml(o.run, "run.dat", "", "rail.dat"); },
                     {"rail.dat", 1, "the second header line", "unexpected end of file"});
}

void cml_wrong_count() {
  Own o;
  // numWalls 3 -> 4: the fourth wall count is read from the next record, a distance
  const std::string rail = replace_first(o.rail, " 4                3", " 4                4");
  const int line = line_of(rail, " 0.0000E+00  5.0000E-06");
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", line, "wall 4 point count", "not an integer: '0.0000E+00'"});
  // irad = 2 but only one skew: the list carries on to the "RPMs" header
  std::string run = replace_first(o.run, "  -5.0000E+000    1.0000E+001", "  -5.0000E+000");
  expect_input_error([&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run, "RPMs"), "skew 2", "not a number: 'RPMs'"});
}

void cml_non_numeric() {
  Own o;
  // rail 2, vertex 3 (1.0E-3, 2.5E-4): y -> abc
  const std::string rail =
      replace_first(o.rail, "1.0000E-03      2.5000E-04      1", "1.0000E-03      abc      1");
  expect_input_error(
      [&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
      {"rail.dat", line_of(rail, "abc"), "rail 2 vertex 3 y", "not a number: 'abc'"});
  const std::string run =
      replace_first(o.run, "2.5000E-003    0.0000E+000", "2.5x-003    0.0000E+000");
  expect_input_error([&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run, "2.5x-003"), "f0", "not a number: '2.5x-003'"});
  // an integer field given as a float
  const std::string run2 = replace_first(o.run, " 129     129", " 129.0     129");
  expect_input_error([&] { parse_cml(run2, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run2, " 129.0"), "nx", "not an integer: '129.0'"});
}

void cml_negative_length() {
  Own o;
  const std::string rail =
      replace_first(o.rail, "1.2500E-03      1.0000E-03", "-1.2500E-03      1.0000E-03");
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", 3, "xl", "must be > 0, got '-1.2500E-03'"});
  const std::string run =
      replace_first(o.run, "   2.0000E-002    4.0000E-002", "   2.0000E-002    -4.0000E-002");
  expect_input_error([&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run, "-4.0000E-002"), "radii", "must be > 0"});
  const std::string rail2 =
      replace_first(o.rail, " 0.0000E+00  8.0000E-07", " 0.0000E+00  -8.0000E-07");
  expect_input_error(
      [&] { parse_cml(o.run, "run.dat", rail2, "rail.dat"); },
      {"rail.dat", line_of(rail2, "-8.0000E-07"), "wall 1 recess 2", "must be >= 0"});
}

void cml_polygon_too_few_vertices() {
  Own o;
  // the centre pad declares 2 vertices
  const std::string rail = replace_first(o.rail, " 5                1", " 2                1");
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", line_of(rail, " 2                1"), "rail 4 point count",
                      "must lie in [3, 100000], got 2"});
}

void cml_self_intersecting() {
  Own o;
  // rail 2's last vertex (0, 0.25) mm moved to (1.2, 0.15) mm: edge 4-1 crosses edge 2-3
  const std::string rail = replace_first(o.rail, "0.0000E+00      2.5000E-04      0",
                                         "1.2000E-03      1.5000E-04      0");
  const int header = line_of(rail, "0.0000E+00      5.0000E-05") - 1;  // rail 2's "npoints istep"
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", header, "rail 2", "self-intersecting"});
}

void cml_nan_inf() {
  Own o;
  const std::string rail =
      replace_first(o.rail, "1.5000E-04      8.0000E-03", "NaN      8.0000E-03");
  expect_input_error([&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
                     {"rail.dat", line_of(rail, "NaN"), "xt", "not a finite number: 'NaN'"});
  const std::string run = replace_first(o.run, "   7.2000E+003", "   Infinity");
  expect_input_error(
      [&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
      {"run.dat", line_of(run, "Infinity"), "rpm 1", "not a finite number: 'Infinity'"});
  const std::string run2 =
      replace_first(o.run, "1.0000E-007    6.0000E+000", "1.0000E+999    6.0000E+000");
  expect_input_error(
      [&] { parse_cml(run2, "run.dat", o.rail, "rail.dat"); },
      {"run.dat", line_of(run2, "1.0000E+999"), "akmax", "number out of range: '1.0000E+999'"});
}

void cml_out_of_range() {
  Own o;
  // a wall index below zero, a scheme CML does not have, a grid too large for memory
  const std::string rail = replace_first(o.rail, "1.0000E-03      5.0000E-05      3",
                                         "1.0000E-03      5.0000E-05      -3");
  expect_input_error(
      [&] { parse_cml(o.run, "run.dat", rail, "rail.dat"); },
      {"rail.dat", line_of(rail, "      -3"), "rail 2 vertex 2 wall index", "must be >= 0"});
  const std::string run = replace_first(o.run, " 2              3             1.0000E-007",
                                        " 7              3             1.0000E-007");
  expect_input_error(
      [&] { parse_cml(run, "run.dat", o.rail, "rail.dat"); },
      {"run.dat", line_of(run, " 7              3"), "ischeme", "must be 0 (upwind)"});
  const std::string run2 = replace_first(o.run, " 129     129", " 1000000     1000000");
  expect_input_error([&] { parse_cml(run2, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run2, " 1000000"), "nx/ny", "MemAvailable"});
  // a Latin-1 byte inside a value is shown as UTF-8 in the message
  const std::string run3 = replace_first(o.run, "   7.2000E+003",
                                         "   7.2\xB5"
                                         "E+003");
  expect_input_error([&] { parse_cml(run3, "run.dat", o.rail, "rail.dat"); },
                     {"run.dat", line_of(run3, "7.2\xB5"), "rpm 1",
                      "not a number: '7.2\xC2\xB5"
                      "E+003'"});
}

// ------------------------------------------------------------------ TOML

const char* kCase = R"(name = "t"
[slider]
length_mm = 1.25
width_mm = 1.0
thickness_mm = 0.3
[[slider.rail]]
name = "pad"
depth_um = 0.0
vertices_mm = [[0.1, 0.1], [1.2, 0.1], [1.2, 0.9], [0.1, 0.9]]
[disk]
radius_mm = 30.0
rpm = 5400
[suspension]
preload_gf = 2.5
[contact]
poisson_ratio = 0.3
[numerics]
nx = 129
ny = 129
)";

void toml_baseline_is_valid() { EXPECT_NO_THROW(parse_case_toml(kCase, "case.toml")); }

void toml_unknown_keys() {
  std::string t = replace_first(kCase, "width_mm = 1.0\n", "width_mm = 1.0\nlenght_mm = 2.0\n");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "lenght_mm"), "slider.lenght_mm", "unknown key"});
  t = replace_first(kCase, "depth_um = 0.0\n", "depht_um = 0.0\ndepth_um = 0.0\n");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "depht_um"), "slider.rail[1].depht_um", "unknown key"});
  t = std::string(kCase) + "[solver]\nfoo = 1\n";
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "[solver]"), "solver", "unknown key"});
  t = replace_first(kCase, "nx = 129\n", "nx = 129\ngrid.difmax = 3.0\n");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "grid.difmax"), "numerics.grid.difmax", "unknown key"});
}

void toml_wrong_types() {
  std::string t = replace_first(kCase, "length_mm = 1.25", "length_mm = \"1.25\"");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "length_mm"), "slider.length_mm",
                      "expected a number, got a string"});
  t = replace_first(kCase, "nx = 129", "nx = 129.5");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "nx = "), "numerics.nx",
                      "expected an integer, got a float '129.5'"});
  t = replace_first(kCase, "[0.1, 0.9]]", "[0.1, \"x\"]]");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "vertices_mm"), "slider.rail[1].vertices_mm[4].y",
                      "expected a number"});
  t = replace_first(kCase, "[0.1, 0.9]]", "[0.1, 0.9, 3.0]]");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "vertices_mm"), "slider.rail[1].vertices_mm[4]",
                      "a vertex is [x, y], got 3 values"});
  t = std::string(kCase) + "[air]\nslip = \"magic\"\n";
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "slip"), "air.slip", "unknown value \"magic\""});
}

void toml_nan_inf() {
  std::string t =
      replace_first(kCase, "thickness_mm = 0.3\n", "thickness_mm = 0.3\ncrown_nm = nan\n");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "crown_nm"), "slider.crown_nm", "not a finite number: 'nan'"});
  t = replace_first(kCase, "rpm = 5400", "rpm = [5400, -inf]");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "rpm = "), "disk.rpm[2]", "not a finite number: '-inf'"});
}

void toml_negative_and_range() {
  std::string t = replace_first(kCase, "width_mm = 1.0", "width_mm = -1.0");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "width_mm"), "slider.width_mm", "must be > 0, got '-1.0'"});
  t = replace_first(kCase, "depth_um = 0.0", "depth_um = -0.5");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "depth_um"), "slider.rail[1].depth_um", "must be >= 0"});
  t = replace_first(kCase, "poisson_ratio = 0.3", "poisson_ratio = 0.7");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "poisson_ratio"), "contact.poisson_ratio", "must lie in [0, 0.5]"});
  t = std::string(kCase) + "[air]\naccommodation = 0.0\n";
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "accommodation"), "air.accommodation", "must lie in"});
  t = replace_first(kCase, "rpm = 5400", "rpm = 5400\nskew_deg = [1.0, 2.0]");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "skew_deg"), "disk.skew_deg",
                      "needs one skew per radius (1), got 2"});
}

void toml_polygons() {
  std::string t = replace_first(kCase, "[[0.1, 0.1], [1.2, 0.1], [1.2, 0.9], [0.1, 0.9]]",
                                "[[0.1, 0.1], [1.2, 0.1]]");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "vertices_mm"), "slider.rail[1].vertices_mm",
                      "at least 3 vertices, got 2"});
  t = replace_first(kCase, "[[0.1, 0.1], [1.2, 0.1], [1.2, 0.9], [0.1, 0.9]]",
                    "[[0.1, 0.1], [1.2, 0.9], [1.2, 0.1], [0.1, 0.9]]");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "vertices_mm"), "slider.rail[1].vertices_mm",
                      "self-intersecting: edge 1-2 meets edge 3-4"});
  // a second, colinear polygon and an edge-wall index beyond the walls
  t = std::string(kCase) +
      "[[slider.rail]]\ndepth_um = 0.1\nvertices_mm = [[0, 0], [1, 0], [0.5, 0]]\n";
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "[[0, 0]"), "slider.rail[2].vertices_mm",
                      "folds back on itself at vertex 2"});
  t = replace_first(kCase, "depth_um = 0.0\n", "depth_um = 0.0\nedge_walls = [0, 0, 1, 0]\n");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "edge_walls"), "slider.rail[1].edge_walls[3]",
                      "must lie in [0, 0], got 1"});
}

void toml_missing_required() {
  std::string t = replace_first(kCase, "preload_gf = 2.5\n", "");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "[suspension]"), "suspension.preload_gf", "required field missing"});
  t = replace_first(kCase, "radius_mm = 30.0\n", "");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "[disk]"), "disk.radius_mm", "required field missing"});
  t = replace_first(kCase,
                    "[[slider.rail]]\nname = \"pad\"\ndepth_um = 0.0\nvertices_mm = [[0.1, 0.1], "
                    "[1.2, 0.1], [1.2, 0.9], [0.1, 0.9]]\n",
                    "");
  expect_input_error(
      [&] { parse_case_toml(t, "case.toml"); },
      {"case.toml", line_of(t, "[slider]"), "slider.rail", "at least one rail is required"});
}

void toml_grid_too_large() {
  std::string t = replace_first(kCase, "nx = 129\nny = 129", "nx = 1000000\nny = 1000000");
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "nx = "), "numerics.nx/ny",
                      "numerics.nx x numerics.ny = 1000000 x 1000000"});
  expect_input_error([] { check_grid_memory("big.toml", 1 << 20, 1 << 20); },
                     {"big.toml", 0, "numerics.nx/ny", "MemAvailable"});
  EXPECT_NO_THROW(check_grid_memory("small.toml", 193, 193));
}

void toml_syntax_and_truncation() {
  std::string t(kCase);
  t = t.substr(0, t.find("[0.1, 0.9]]"));  // cut inside the vertex array
  expect_input_error([&] { parse_case_toml(t, "case.toml"); },
                     {"case.toml", line_of(t, "vertices_mm"), "", "TOML syntax error"});
  const std::string dup =
      replace_first(kCase, "width_mm = 1.0\n", "width_mm = 1.0\nwidth_mm = 2.0\n");
  expect_input_error([&] { parse_case_toml(dup, "case.toml"); },
                     {"case.toml", line_of(dup, "width_mm = 2.0"), "", "TOML syntax error"});
}

}  // namespace

TEST(CaseErrors, CmlTruncated) { cml_truncated_files(); }
TEST(CaseErrors, CmlWrongCount) { cml_wrong_count(); }
TEST(CaseErrors, CmlNonNumeric) { cml_non_numeric(); }
TEST(CaseErrors, CmlNegativeLength) { cml_negative_length(); }
TEST(CaseErrors, CmlPolygonTooFewVertices) { cml_polygon_too_few_vertices(); }
TEST(CaseErrors, CmlSelfIntersecting) { cml_self_intersecting(); }
TEST(CaseErrors, CmlNanInf) { cml_nan_inf(); }
TEST(CaseErrors, CmlOutOfRange) { cml_out_of_range(); }
TEST(CaseErrors, TomlBaselineIsValid) { toml_baseline_is_valid(); }
TEST(CaseErrors, TomlUnknownKeys) { toml_unknown_keys(); }
TEST(CaseErrors, TomlWrongTypes) { toml_wrong_types(); }
TEST(CaseErrors, TomlNanInf) { toml_nan_inf(); }
TEST(CaseErrors, TomlNegativeAndRange) { toml_negative_and_range(); }
TEST(CaseErrors, TomlPolygons) { toml_polygons(); }
TEST(CaseErrors, TomlMissingRequired) { toml_missing_required(); }
TEST(CaseErrors, TomlGridTooLarge) { toml_grid_too_large(); }
TEST(CaseErrors, TomlSyntaxAndTruncation) { toml_syntax_and_truncation(); }
