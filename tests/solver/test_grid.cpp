// Grids: node-centred control volumes, uniform and graded (CML sections), symmetric y grids,
// input validation.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/error.hpp"
#include "solver/grid.hpp"

namespace liftoff {
namespace {

void uniform_grid_control_volumes() {
  const double L = 1.25e-3;
  const Grid1D g = uniform_grid_1d(9, L);
  ASSERT_EQ(g.size(), 9);
  ASSERT_EQ(g.face_m.size(), 10u);
  const double h = L / 8;
  EXPECT_EQ(g.node_m.front(), 0.0);
  EXPECT_EQ(g.node_m.back(), L);
  EXPECT_EQ(g.face_m.front(), 0.0);
  EXPECT_EQ(g.face_m.back(), L);
  double total = 0.0;
  for (int i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g.node_m[i], i * h, 1e-15 * L);
    const double w = (i == 0 || i == 8) ? h / 2 : h;  // half cells at the edges
    EXPECT_NEAR(g.cv_width(i), w, 1e-14 * L);
    EXPECT_LE(g.face_m[i], g.node_m[i]);
    EXPECT_GE(g.face_m[i + 1], g.node_m[i]);
    total += g.cv_width(i);
  }
  EXPECT_NEAR(total, L, 1e-15 * L);
  EXPECT_NEAR(g.cv_centre(0), h / 4, 1e-15 * L);
  EXPECT_NEAR(g.cv_centre(4), g.node_m[4], 1e-15 * L);
}

void graded_grid_ratios() {
  const double L = 1.0e-3;
  // Section 1: [0, 0.2 mm], nodes 0..10, ratio 0.8 (cells shrink toward x = 0.2 mm);
  // section 2: [0.2, 0.5 mm], nodes 10..40, uniform; section 3: [0.5, 1 mm], nodes 40..64, 1.15.
  const std::vector<GridSection> sec = {{0.2e-3, 10, 0.8}, {0.5e-3, 40, 1.0}, {1.0e-3, 64, 1.15}};
  const Grid1D g = graded_grid_1d(65, L, sec);
  ASSERT_EQ(g.size(), 65);
  EXPECT_EQ(g.node_m[0], 0.0);
  EXPECT_NEAR(g.node_m[10], 0.2e-3, 1e-15);
  EXPECT_NEAR(g.node_m[40], 0.5e-3, 1e-15);
  EXPECT_EQ(g.node_m[64], L);
  auto cell = [&](int i) { return g.node_m[i + 1] - g.node_m[i]; };
  for (int i = 0; i + 1 < 10; ++i) EXPECT_NEAR(cell(i + 1) / cell(i), 0.8, 1e-9);
  for (int i = 10; i + 1 < 40; ++i) EXPECT_NEAR(cell(i + 1) / cell(i), 1.0, 1e-9);
  for (int i = 40; i + 1 < 64; ++i) EXPECT_NEAR(cell(i + 1) / cell(i), 1.15, 1e-9);
  // Section 1's first cell from the geometric sum: d (1 - r^m) / (1 - r) = length.
  EXPECT_NEAR(cell(0), 0.2e-3 * (1 - 0.8) / (1 - std::pow(0.8, 10)), 1e-15);
  // Interior faces midway between nodes.
  for (int i = 1; i < 65; ++i)
    EXPECT_NEAR(g.face_m[i], 0.5 * (g.node_m[i - 1] + g.node_m[i]), 1e-18);
  // No sections: uniform.
  const Grid1D u = graded_grid_1d(17, L, {});
  for (int i = 0; i < 17; ++i) EXPECT_NEAR(u.node_m[i], i * L / 16, 1e-18);
}

void graded_grid_rejects_inconsistent_sections() {
  const double L = 1.0e-3;
  using S = std::vector<GridSection>;
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, 1.0}, {0.9e-3, 64, 1.0}}), InputError);  // end
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, 1.0}, {1.0e-3, 60, 1.0}}),
               InputError);  // index
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, 1.0}, {0.4e-3, 50, 1.0}, {1e-3, 64, 1.0}}),
               InputError);  // positions not increasing
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, 1.0}, {0.7e-3, 30, 1.0}, {1e-3, 64, 1.0}}),
               InputError);  // indices not increasing
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, -1.0}, {1e-3, 64, 1.0}}), InputError);
  EXPECT_THROW(graded_grid_1d(65, L, S{{0.5e-3, 40, std::nan("")}, {1e-3, 64, 1.0}}), InputError);
  EXPECT_THROW(uniform_grid_1d(2, L), InputError);
  EXPECT_THROW(uniform_grid_1d(9, -1.0), InputError);
  EXPECT_THROW(make_grid_1d({0.0, 2.0, 1.0}), InputError);
  EXPECT_THROW(make_grid_1d({0.1, 0.5, 1.0}), InputError);
  try {
    graded_grid_1d(65, L, S{{0.5e-3, 40, 1.0}, {1.0e-3, 60, 1.0}});
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "section[2].end_index") << e.what();
  }
  Slider s;
  s.length_m = L;
  s.width_m = 0.5e-3;
  GridSpec spec;
  spec.nx = 65;
  spec.x_sections = S{{0.5e-3, 40, 1.0}, {1.0e-3, 60, 1.0}};
  try {
    make_grid(s, spec);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "numerics.grid.x_section[2].end_index") << e.what();
    EXPECT_NE(e.message().find("64"), std::string::npos) << e.what();
  }
}

void symmetric_y_grid() {
  Slider s;
  s.length_m = 1.0e-3;
  s.width_m = 0.8e-3;
  GridSpec spec;
  spec.nx = 33;
  spec.ny = 41;
  spec.symmetric_y = true;
  // Lower half described: fine near y = 0, coarser toward the centre; mirrored above.
  spec.y_sections = {{0.1e-3, 8, 1.2}, {0.4e-3, 20, 1.0}};
  Grid g = make_grid(s, spec);
  ASSERT_EQ(g.ny(), 41);
  for (int j = 0; j < 41; ++j)
    EXPECT_NEAR(g.y.node_m[j] + g.y.node_m[40 - j], s.width_m, 1e-15) << j;
  EXPECT_NEAR(g.y.node_m[8], 0.1e-3, 1e-15);
  EXPECT_NEAR((g.y.node_m[2] - g.y.node_m[1]) / (g.y.node_m[1] - g.y.node_m[0]), 1.2, 1e-9);
  // Full-width sections are symmetrised.
  spec.y_sections = {{0.3e-3, 10, 1.1}, {0.8e-3, 40, 0.95}};
  g = make_grid(s, spec);
  for (int j = 0; j < 41; ++j)
    EXPECT_NEAR(g.y.node_m[j] + g.y.node_m[40 - j], s.width_m, 1e-15) << j;
  EXPECT_EQ(g.x.size(), 33);
  EXPECT_EQ(g.length_m, s.length_m);
  spec.ny = 40;
  EXPECT_THROW(make_grid(s, spec), InputError);
}

}  // namespace

TEST(Grid, UniformControlVolumes) { uniform_grid_control_volumes(); }
TEST(Grid, GradedRatios) { graded_grid_ratios(); }
TEST(Grid, GradedRejectsInconsistentSections) { graded_grid_rejects_inconsistent_sections(); }
TEST(Grid, SymmetricY) { symmetric_y_grid(); }

}  // namespace liftoff
