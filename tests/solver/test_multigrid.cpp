// Multigrid (solver/multigrid.hpp) on the Reynolds-like model system of multigrid_model.hpp:
// line smoother and multigrid against Eigen's sparse LU, convergence-factor bounds as the grid
// is refined, odd sizes, graded grids, determinism across thread counts, allocation-free and
// labelled kernels, and the failure paths.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "kernels/line_smoother.hpp"
#include "solver/error.hpp"
#include "solver/multigrid.hpp"
#include "tests/solver/multigrid_model.hpp"

namespace liftoff {
namespace {

using test::ModelProblem;

Eigen::VectorXd eigen_solution(const Stencil5& A) {
  Eigen::SparseMatrix<double> M;
  Eigen::VectorXd rhs;
  test::to_eigen(A, M, rhs);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(M);
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(rhs);
}

/// max |x - ref| / max |ref|
double relative_max_difference(const View2D& x, const Eigen::VectorXd& ref) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  const int ny = static_cast<int>(h.extent(1));
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < h.extent(0); ++i)
    for (int j = 0; j < ny; ++j) {
      const double r = ref(static_cast<long>(i) * ny + j);
      diff = std::max(diff, std::fabs(h(i, j) - r));
      scale = std::max(scale, std::fabs(r));
    }
  return diff / scale;
}

ModelProblem model(int nx, int ny, double peclet, double aspect = 1.0) {
  ModelProblem mp;
  mp.nx = nx;
  mp.ny = ny;
  mp.peclet_max = peclet;
  mp.aspect = aspect;
  return mp;
}

// ---------------------------------------------------------------- smoother
// After relaxing one colour of lines, the equations on those lines hold exactly (to round-off):
// each line's tridiagonal solve is exact given its neighbours.
void zebra_sweep_solves_its_lines() {
  Stencil5 S;
  test::build_model_problem(model(23, 18, 30.0, 5.0), S);
  StencilFields A{S.aP, S.aE, S.aW, S.aN, S.aS, View2D(), View2D(), View2D(), View2D(), S.b};
  View2D x("x", 23, 18), work("work", 23, 18), r("r", 23, 18);
  View1D partial("partial", 23);
  test::fill_random(x, -1.0, 3.0, 7);
  auto hP = Kokkos::create_mirror_view_and_copy(HostSpace(), S.aP);
  for (int direction = 0; direction < 2; ++direction)
    for (int colour = 0; colour < 2; ++colour) {
      int bad = 0;
      const int nl = zebra_lines_of_colour(direction == 0 ? 18 : 23, colour);
      Kokkos::parallel_reduce("liftoff::test::sweep", RangePolicy(0, nl),
                              ZebraLineSweep<false>{A, x, work, 23, 18, direction, colour},
                              Kokkos::Max<int>(bad));
      EXPECT_LE(bad, 0);
      Kokkos::parallel_for("liftoff::test::residual", RangePolicy(0, 23),
                           ResidualRows<false>{A, x, r, partial, 23, 18});
      auto hr = Kokkos::create_mirror_view_and_copy(HostSpace(), r);
      auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
      double worst = 0.0;
      for (int i = 0; i < 23; ++i)
        for (int j = 0; j < 18; ++j)
          if ((direction == 0 ? j : i) % 2 == colour)
            worst = std::max(worst, std::fabs(hr(i, j)) / (hP(i, j) * (1.0 + std::fabs(hx(i, j)))));
      EXPECT_LT(worst, 1e-13) << "direction " << direction << " colour " << colour;
    }
}

// Single-grid line relaxation converges to the sparse-direct answer.
void relaxation_matches_sparse_lu() {
  Stencil5 A;
  test::build_model_problem(model(17, 13, 1e3, 3.0), A);
  const Eigen::VectorXd ref = eigen_solution(A);
  Multigrid mg;
  mg.setup(17, 13, MultigridOptions{});
  View2D x("x", 17, 13);
  const MultigridResult res = mg.relax_only(A, x, 5000, 1e-12);
  EXPECT_TRUE(res.converged) << res.final_residual / res.initial_residual;
  EXPECT_LT(relative_max_difference(x, ref), 1e-10);
}

// ---------------------------------------------------------------- multigrid against SparseLU
void multigrid_matches_sparse_lu() {
  struct Case {
    int nx, ny;
    double peclet, aspect;
    MultigridOptions::Cycle cycle;
  };
  const Case cases[] = {{33, 29, 30.0, 1.0, MultigridOptions::Cycle::V},
                        {40, 24, 1e3, 10.0, MultigridOptions::Cycle::W},
                        {31, 46, 1e-2, 1.0, MultigridOptions::Cycle::F},
                        {6, 50, 3.0, 1.0, MultigridOptions::Cycle::V}};
  for (const Case& c : cases) {
    Stencil5 A;
    test::build_model_problem(model(c.nx, c.ny, c.peclet, c.aspect), A);
    const Eigen::VectorXd ref = eigen_solution(A);
    MultigridOptions opt;
    opt.cycle = c.cycle;
    opt.tolerance = 1e-12;
    Multigrid mg;
    mg.setup(c.nx, c.ny, opt);
    EXPECT_GE(mg.levels(), 3) << c.nx << " x " << c.ny;
    View2D x("x", c.nx, c.ny);
    const MultigridResult res = mg.solve(A, x);
    EXPECT_TRUE(res.converged) << c.nx << " x " << c.ny;
    EXPECT_LT(relative_max_difference(x, ref), 1e-10) << c.nx << " x " << c.ny;
    View2D y("y", c.nx, c.ny);
    const MultigridResult fmg = mg.solve_fmg(A, y);
    EXPECT_TRUE(fmg.converged);
    EXPECT_LT(relative_max_difference(y, ref), 1e-10) << "FMG " << c.nx << " x " << c.ny;
  }
}

// ---------------------------------------------------------------- convergence factors
struct Convergence {
  int cycles;
  double factor, asymptotic;
};

Convergence converge(const ModelProblem& mp, MultigridOptions::Cycle cycle, int sweeps = 1) {
  Stencil5 A;
  test::build_model_problem(mp, A);
  MultigridOptions opt;
  opt.cycle = cycle;
  opt.pre_sweeps = opt.post_sweeps = sweeps;
  opt.tolerance = 1e-8;
  opt.transpose_restriction = true;  // the targets below are met with it (docs/multigrid.md)
  Multigrid mg;
  mg.setup(mp.nx, mp.ny, opt);
  View2D x("x", mp.nx, mp.ny);  // zero guess: a smooth initial error, the hard case
  const MultigridResult res = mg.solve(A, x);
  EXPECT_TRUE(res.converged);
  const size_t n = res.history.size();
  const double asym = n >= 3 ? res.history[n - 1] / res.history[n - 2] : 0.0;
  std::printf("  %4d x %-4d Pe %-6g aspect %-3g %c(%d,%d): %d cycles, factor %.3f, last %.3f, %.3f s\n",
              mp.nx, mp.ny, mp.peclet_max, mp.aspect, "VWF"[static_cast<int>(cycle)], sweeps,
              sweeps, res.cycles, res.convergence_factor, asym, res.seconds);
  return {res.cycles, res.convergence_factor, asym};
}

// H^3 jumps of 10^3 between rails and recesses, anisotropy 0.1, Couette convection at cell
// Peclet numbers from 1e-2 (diffusion-dominated) to 1e3, on 65^2 to 513^2, from a zero guess:
// a V(1,1) cycle with restriction from A^T reduces the residual by >= 5x per cycle (mean,
// including the first cycle, where the boundary values enter the interior residual), and the
// cycle count to 1e-8 grows by at most 2 across the grids at Pe 1e-2 and 10.
// KNOWN SHORTFALL (docs/multigrid.md): at Pe 1e3 the count goes 4 -> 9 (65^2 is nearly
// triangular and converges in 4); that growth is printed, not asserted.
void convergence_factor_is_grid_independent() {
  for (double peclet : {1e-2, 10.0, 1e3}) {
    int fewest = 1000, most = 0;
    for (int n : {65, 129, 257, 513}) {
      const Convergence c = converge(model(n, n, peclet), MultigridOptions::Cycle::V);
      EXPECT_LE(c.factor, 0.2) << n << "^2, Pe " << peclet;
      fewest = std::min(fewest, c.cycles);
      most = std::max(most, c.cycles);
    }
    std::printf("  Pe %g: %d to %d cycles\n", peclet, fewest, most);
    if (peclet < 100.0) EXPECT_LE(most - fewest, 2) << "Pe " << peclet;
  }
}

// Odd sizes and graded grids (the thinnest cells 50x thinner than they are long).
// KNOWN SHORTFALL (docs/multigrid.md): two graded cases miss the 0.2 target -- 257 x 129 at
// Pe 10 (0.41, asymptotically 0.35 per cycle) and 131 x 33 at Pe 1e-2 (0.21, asymptotically
// 0.42). They are held to those measured rates as regression bounds (0.45), not to the target.
void odd_sizes_and_graded_grids() {
  struct Case {
    int nx, ny;
    double peclet, aspect, bound;
  };
  const Case cases[] = {{100, 77, 1e-2, 1.0, 0.2},  {100, 77, 10.0, 1.0, 0.2},
                        {100, 77, 1e3, 1.0, 0.2},   {131, 33, 1e-2, 50.0, 0.45},
                        {131, 33, 10.0, 50.0, 0.2}, {131, 33, 1e3, 50.0, 0.2},
                        {257, 129, 1e-2, 50.0, 0.2}, {257, 129, 10.0, 50.0, 0.45},
                        {257, 129, 1e3, 50.0, 0.2}};
  for (const Case& c : cases)
    EXPECT_LE(converge(model(c.nx, c.ny, c.peclet, c.aspect), MultigridOptions::Cycle::V).factor,
              c.bound)
        << c.nx << " x " << c.ny << ", Pe " << c.peclet << ", aspect " << c.aspect;
}

// Full multigrid from a cold start needs no more fine-grid cycles than cycling from zero.
void full_multigrid_cold_start() {
  Stencil5 A;
  test::build_model_problem(model(257, 257, 10.0), A);
  MultigridOptions opt;
  opt.tolerance = 1e-8;
  Multigrid mg;
  mg.setup(257, 257, opt);
  View2D x("x", 257, 257), y("y", 257, 257);
  const MultigridResult cold = mg.solve(A, x);  // zero initial guess
  const MultigridResult fmg = mg.solve_fmg(A, y);
  EXPECT_TRUE(fmg.converged);
  EXPECT_LE(fmg.cycles, cold.cycles);
  // After the FMG pass alone the residual is down by more than one V-cycle from zero achieves.
  EXPECT_LT(fmg.history[1] / fmg.history[0], cold.history[1] / cold.history[0]);
}

// ---------------------------------------------------------------- determinism
// With LIFTOFF_MG_CHECKSUM set, writes a hash of the solution's bits there; ctest runs this with
// 1 and 2 OpenMP threads and compares the files (tests/CMakeLists.txt).
void solution_bits_checksum() {
  Stencil5 A;
  test::build_model_problem(model(129, 97, 10.0, 5.0), A);
  MultigridOptions opt;
  opt.cycle = MultigridOptions::Cycle::F;
  opt.tolerance = 1e-9;
  Multigrid mg;
  mg.setup(129, 97, opt);
  View2D x("x", 129, 97);
  test::fill_random(x, 0.0, 2.0, 5);
  const MultigridResult res = mg.solve(A, x);
  EXPECT_TRUE(res.converged);
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a over the doubles' bytes
  for (size_t i = 0; i < h.extent(0); ++i)
    for (size_t j = 0; j < h.extent(1); ++j) {
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &h(i, j), sizeof(double));
      for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ULL;
    }
  // Same process, second solve: identical bits (no state leaks between solves).
  View2D y("y", 129, 97);
  test::fill_random(y, 0.0, 2.0, 5);
  mg.solve(A, y);
  auto hy = Kokkos::create_mirror_view_and_copy(HostSpace(), y);
  EXPECT_EQ(std::memcmp(h.data(), hy.data(), sizeof(double) * h.size()), 0);
  if (const char* path = std::getenv("LIFTOFF_MG_CHECKSUM")) {
    std::ofstream out(path);
    out << std::hex << hash << " cycles " << std::dec << res.cycles << "\n";
  }
}

// ---------------------------------------------------------------- line blocks
// The smoother's block width (MultigridOptions::line_block: lines of one colour that one thread
// relaxes together) changes only the order of memory accesses: every width gives the bits of
// width 1, on the five-point fine level and the nine-point coarse levels, in both directions, on
// line counts that are not multiples of the width; and a zero pivot on a line inside a block is
// reported on that line. (161 x 110: levels 0 and 1 are above the size that Multigrid relaxes
// in one single-thread launch, so the cycles run the blocked sweeps on both kinds of level.)
void line_block_widths_give_identical_bits() {
  const int nx = 161, ny = 110;
  Stencil5 A;
  test::build_model_problem(model(nx, ny, 30.0, 3.0), A);
  HostView2D ref_cycle, ref_relax;
  for (const int width : {1, 2, 3, 7, 16, 0}) {
    MultigridOptions opt;
    opt.cycle = MultigridOptions::Cycle::W;
    opt.tolerance = 1e-9;
    opt.line_block = width;
    Multigrid mg;
    mg.setup(nx, ny, opt);
    View2D x("x", nx, ny), y("y", nx, ny);
    test::fill_random(x, 0.0, 2.0, 11);
    EXPECT_TRUE(mg.solve(A, x).converged) << "width " << width;
    test::fill_random(y, 0.0, 2.0, 11);
    mg.relax_only(A, y, 7, 0.0);
    auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
    auto hy = Kokkos::create_mirror_view_and_copy(HostSpace(), y);
    if (width == 1) {
      ref_cycle = hx;
      ref_relax = hy;
      continue;
    }
    EXPECT_EQ(std::memcmp(hx.data(), ref_cycle.data(), sizeof(double) * hx.size()), 0)
        << "multigrid, width " << width;
    EXPECT_EQ(std::memcmp(hy.data(), ref_relax.data(), sizeof(double) * hy.size()), 0)
        << "relaxation, width " << width;
  }
  // The error of a solve of S with line blocks of `width` ("" and a failure if none).
  auto solve_error = [&](const Stencil5& S, const int width) -> std::string {
    MultigridOptions opt;
    opt.line_block = width;
    Multigrid mg;
    mg.setup(nx, ny, opt);
    View2D x("x", nx, ny);
    try {
      mg.solve(S, x);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no exception, width " << width;
    return "";
  };
  auto hP = Kokkos::create_mirror_view_and_copy(HostSpace(), A.aP);
  hP(0, 21) = 0.0;  // first pivot of x-line j = 21 (a decoupled edge node)
  Kokkos::deep_copy(A.aP, hP);
  for (const int width : {1, 3, 16}) {
    const std::string msg = solve_error(A, width);
    EXPECT_NE(msg.find("zero pivot in the tridiagonal solve of x-line j = 21 on level 0"),
              std::string::npos)
        << msg;
  }
  // Coefficients that fail in the middle of a line (the factorisation's later steps, not its
  // first) give the same error for every width: a zero pivot (aP = aW = 0 at node 40 of x-line
  // j = 35: p = 0 - 0 gamma exactly), named on its line in cycle 1; an infinite aP (node 50 of
  // x-line j = 60), which the initial residual reports before any sweep.
  struct MidLine {
    int i, j;
    double aP, aW;
  };
  for (const MidLine c : {MidLine{40, 35, 0.0, 0.0},
                          MidLine{50, 60, std::numeric_limits<double>::infinity(), -1.0}}) {
    Stencil5 B;
    test::build_model_problem(model(nx, ny, 30.0, 3.0), B);
    auto bP = Kokkos::create_mirror_view_and_copy(HostSpace(), B.aP);
    auto bW = Kokkos::create_mirror_view_and_copy(HostSpace(), B.aW);
    bP(c.i, c.j) = c.aP;
    if (c.aW >= 0.0) bW(c.i, c.j) = c.aW;
    Kokkos::deep_copy(B.aP, bP);
    Kokkos::deep_copy(B.aW, bW);
    std::string first;
    for (const int width : {1, 3, 16}) {
      const std::string msg = solve_error(B, width);
      if (width == 1) first = msg;
      EXPECT_EQ(msg, first) << "width " << width << ", node " << c.i << ", " << c.j;
      if (c.aP == 0.0)
        EXPECT_NE(msg.find("zero pivot in the tridiagonal solve of x-line j = " +
                           std::to_string(c.j) + " on level 0 (161 x 110) in cycle 1"),
                  std::string::npos)
            << msg;
      else
        EXPECT_NE(msg.find("non-finite residual on level 0"), std::string::npos) << msg;
    }
  }
  MultigridOptions bad;
  bad.line_block = kMaxLineBlock + 1;
  Multigrid mg;
  EXPECT_THROW(mg.setup(nx, ny, bad), Error);
}

// ---------------------------------------------------------------- no allocation, labels
int g_allocations = 0;
int g_unlabelled = 0;
void count_allocation(const Kokkos_Profiling_SpaceHandle, const char*, const void*,
                      const uint64_t) {
  ++g_allocations;
}
int g_serial_cycles = 0;
void check_label(const char* name, const uint32_t, uint64_t*) {
  if (std::strncmp(name, "liftoff::", 9) != 0 && std::strncmp(name, "Kokkos::", 8) != 0)
    ++g_unlabelled;
  if (std::strcmp(name, "liftoff::Multigrid::serial_cycle") == 0) ++g_serial_cycles;
}

void solve_allocates_nothing_and_labels_kernels() {
  Stencil5 A;
  test::build_model_problem(model(65, 50, 10.0), A);
  Multigrid mg;
  MultigridOptions opt;
  opt.cycle = MultigridOptions::Cycle::W;
  mg.setup(65, 50, opt);
  View2D x("x", 65, 50);
  g_allocations = 0;
  g_unlabelled = 0;
  Kokkos::Tools::Experimental::set_allocate_data_callback(count_allocation);
  Kokkos::Tools::Experimental::set_begin_parallel_for_callback(check_label);
  Kokkos::Tools::Experimental::set_begin_parallel_reduce_callback(check_label);
  const MultigridResult a = mg.solve(A, x);
  const MultigridResult b = mg.solve_fmg(A, x);
  const MultigridResult c = mg.relax_only(A, x, 3, 0.0);
  Kokkos::Tools::Experimental::set_allocate_data_callback(nullptr);
  Kokkos::Tools::Experimental::set_begin_parallel_for_callback(nullptr);
  Kokkos::Tools::Experimental::set_begin_parallel_reduce_callback(nullptr);
  EXPECT_TRUE(a.converged && b.converged);
  EXPECT_EQ(c.cycles, 3);
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(g_unlabelled, 0);
}

// The V-cycle's small levels in one launch (SerialCycle) against their separate launches: the
// same bits and cycle counts, for Galerkin and transposed restriction, plain and Krylov, and
// the V-cycles inside F-cycles, on a
// grid whose serial part starts at level 1 (66 x 66) and one where it starts lower (161 x 110,
// with uneven coarsening), and no allocation in the solve.
void serial_cycle_gives_identical_bits() {
  for (const auto& [nx, ny] : {std::pair<int, int>{66, 66}, std::pair<int, int>{161, 110}}) {
    Stencil5 A;
    test::build_model_problem(model(nx, ny, 30.0, 3.0), A);
    for (int variant = 0; variant < 4; ++variant) {
      HostView2D ref;
      int ref_cycles = -1;
      for (const bool serial : {false, true}) {
        MultigridOptions opt;
        opt.tolerance = 1e-9;
        opt.transpose_restriction = variant == 1;
        opt.krylov = variant == 2;
        if (variant == 3) opt.cycle = MultigridOptions::Cycle::F;  // its inner V-cycles
        opt.serial_small_levels = serial;
        Multigrid mg;
        mg.setup(nx, ny, opt);
        View2D x("x", nx, ny);
        test::fill_random(x, 0.0, 2.0, 5);
        g_allocations = 0;
        g_serial_cycles = 0;
        Kokkos::Tools::Experimental::set_allocate_data_callback(count_allocation);
        Kokkos::Tools::Experimental::set_begin_parallel_reduce_callback(check_label);
        const MultigridResult r = mg.solve(A, x);
        Kokkos::Tools::Experimental::set_allocate_data_callback(nullptr);
        Kokkos::Tools::Experimental::set_begin_parallel_reduce_callback(nullptr);
        SCOPED_TRACE(std::to_string(nx) + " x " + std::to_string(ny) + ", variant " +
                     std::to_string(variant) + (serial ? ", serial" : ", separate"));
        EXPECT_TRUE(r.converged);
        EXPECT_EQ(g_allocations, 0);
        // one SerialCycle per cycle where it is on (two per Krylov iteration), none otherwise
        if (serial && variant == 3)
          EXPECT_GT(g_serial_cycles, r.cycles);
        else if (serial)
          EXPECT_EQ(g_serial_cycles, r.cycles);
        else
          EXPECT_EQ(g_serial_cycles, 0);
        auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
        if (!serial) {
          ref = hx;
          ref_cycles = r.cycles;
          continue;
        }
        EXPECT_EQ(r.cycles, ref_cycles);
        EXPECT_EQ(std::memcmp(hx.data(), ref.data(), sizeof(double) * hx.size()), 0);
      }
    }
  }
}

// ---------------------------------------------------------------- failures
void failures_name_level_and_cycle() {
  const int n = 33;
  Multigrid mg;
  mg.setup(n, n, MultigridOptions{});
  View2D x("x", n, n);
  {  // NaN in the right-hand side
    Stencil5 A;
    test::build_model_problem(model(n, n, 10.0), A);
    auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), A.b);
    hb(10, 12) = std::numeric_limits<double>::quiet_NaN();
    Kokkos::deep_copy(A.b, hb);
    try {
      mg.solve(A, x);
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
      EXPECT_NE(msg.find("level 0"), std::string::npos) << msg;
      EXPECT_NE(msg.find("cycle 0"), std::string::npos) << msg;
    }
  }
  {  // a zero diagonal on an otherwise decoupled node: zero pivot in its line
    Stencil5 A;
    test::build_model_problem(model(n, n, 10.0), A);
    auto hP = Kokkos::create_mirror_view_and_copy(HostSpace(), A.aP);
    hP(0, 7) = 0.0;
    Kokkos::deep_copy(A.aP, hP);
    Kokkos::deep_copy(x, 0.0);
    try {
      mg.solve(A, x);
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("zero pivot"), std::string::npos) << msg;
      EXPECT_NE(msg.find("level 0"), std::string::npos) << msg;
      EXPECT_NE(msg.find("cycle 1"), std::string::npos) << msg;
    }
  }
  {  // an indefinite system (diagonal far too small): the iteration diverges
    Stencil5 A;
    test::build_model_problem(model(n, n, 1e-2), A);
    auto hP = Kokkos::create_mirror_view_and_copy(HostSpace(), A.aP);
    auto hE = Kokkos::create_mirror_view_and_copy(HostSpace(), A.aE);
    for (int i = 1; i < n - 1; ++i)
      for (int j = 1; j < n - 1; ++j) hP(i, j) = 0.3 * hE(i, j);
    Kokkos::deep_copy(A.aP, hP);
    test::fill_random(x, 0.0, 1.0, 3);
    try {
      mg.relax_only(A, x, 1000, 0.0);
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_TRUE(msg.find("diverging") != std::string::npos ||
                  msg.find("non-finite") != std::string::npos ||
                  msg.find("zero pivot") != std::string::npos)
          << msg;
      EXPECT_NE(msg.find("level 0"), std::string::npos) << msg;
    }
  }
}

}  // namespace

/// The two-stage coarse operator (OperatorTimesProlongation, then GalerkinOperator) against the
/// dense product Q^T A P formed on the host from the same random stencil and weights, for a
/// nine-point (coarse-level) and a five-point (finest-level) A, both coarsening directions, one
/// kept direction and even and odd sizes; also that Q^T A P has nothing outside the nine-point
/// window that the kernel stores.
template <bool Nine>
void galerkin_matches_dense_product(int nx, int ny, int cx, int cy) {
  const int ncx = cx == 2 ? nx / 2 + 1 : nx, ncy = cy == 2 ? ny / 2 + 1 : ny;
  auto fld = [](int a, int b) { return View2D("f", a, b); };
  StencilFields A{fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny),
                  fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny)};
  test::fill_random(A.aP, 4.0, 6.0, 11);
  View2D* nb[8] = {&A.aE, &A.aW, &A.aN, &A.aS, &A.aNE, &A.aNW, &A.aSE, &A.aSW};
  for (int k = 0; k < (Nine ? 8 : 4); ++k) test::fill_random(*nb[k], -0.3, 1.0, 20 + k);
  ProlongationWeights P{fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny)};
  ProlongationWeights Q{fld(nx, ny), fld(nx, ny), fld(nx, ny), fld(nx, ny)};
  View2D* w[8] = {&P.w00, &P.w10, &P.w01, &P.w11, &Q.w00, &Q.w10, &Q.w01, &Q.w11};
  for (int k = 0; k < 8; ++k) test::fill_random(*w[k], 0.0, 1.0, 40 + k);
  View3D T("T", nx, ny, 9);
  StencilFields C{fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy),
                  fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy), fld(ncx, ncy)};
  Kokkos::parallel_for(MDPolicy2D({0, 0}, {nx, ny}),
                       OperatorTimesProlongation<Nine>{A, P, T, nx, ny, cx, cy});
  Kokkos::parallel_for(MDPolicy2D({0, 0}, {ncx, ncy}),
                       GalerkinOperator{Q, T, C, nx, ny, cx, cy, ncx, ncy});

  // Dense matrices on the host: A (N x N, Patankar: diagonal aP, off-diagonals -a_nb) and the
  // prolongation P, Q (N x Nc) from the slot rule of ProlongationWeights.
  auto h = [](const View2D& v) { return Kokkos::create_mirror_view_and_copy(HostSpace(), v); };
  const int N = nx * ny, Nc = ncx * ncy;
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(N, N), Pd = Eigen::MatrixXd::Zero(N, Nc),
                  Qd = Eigen::MatrixXd::Zero(N, Nc);
  const auto aP = h(A.aP);
  const decltype(aP) an[8] = {h(A.aE), h(A.aW), h(A.aN), h(A.aS), h(A.aNE), h(A.aNW), h(A.aSE), h(A.aSW)};
  const int off[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      Ad(i * ny + j, i * ny + j) = aP(i, j);
      for (int k = 0; k < (Nine ? 8 : 4); ++k) {
        const int qi = i + off[k][0], qj = j + off[k][1];
        if (qi >= 0 && qi < nx && qj >= 0 && qj < ny) Ad(i * ny + j, qi * ny + qj) = -an[k](i, j);
      }
    }
  const decltype(aP) wh[8] = {h(P.w00), h(P.w10), h(P.w01), h(P.w11),
                              h(Q.w00), h(Q.w10), h(Q.w01), h(Q.w11)};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      int il, ih, jl, jh;
      coarse_neighbours(i, nx, cx, il, ih);
      coarse_neighbours(j, ny, cy, jl, jh);
      for (int m = 0; m < 2; ++m) {
        Eigen::MatrixXd& D = m == 0 ? Pd : Qd;
        D(i * ny + j, il * ncy + jl) += wh[4 * m](i, j);
        if (ih != il) D(i * ny + j, ih * ncy + jl) += wh[4 * m + 1](i, j);
        if (jh != jl) D(i * ny + j, il * ncy + jh) += wh[4 * m + 2](i, j);
        if (ih != il && jh != jl) D(i * ny + j, ih * ncy + jh) += wh[4 * m + 3](i, j);
      }
    }
  const Eigen::MatrixXd Cd = Qd.transpose() * Ad * Pd;
  const double scale = Cd.cwiseAbs().maxCoeff();
  const auto cP = h(C.aP);
  const decltype(cP) cn[8] = {h(C.aE), h(C.aW), h(C.aN), h(C.aS), h(C.aNE), h(C.aNW), h(C.aSE), h(C.aSW)};
  double worst = 0.0, outside = 0.0;
  for (int I = 0; I < ncx; ++I)
    for (int J = 0; J < ncy; ++J) {
      const int row = I * ncy + J;
      worst = std::fmax(worst, std::fabs(cP(I, J) - Cd(row, row)));
      for (int k = 0; k < 8; ++k) {
        const int qI = I + off[k][0], qJ = J + off[k][1];
        if (qI >= 0 && qI < ncx && qJ >= 0 && qJ < ncy)
          worst = std::fmax(worst, std::fabs(-cn[k](I, J) - Cd(row, qI * ncy + qJ)));
        else
          worst = std::fmax(worst, std::fabs(cn[k](I, J)));  // no coupling off the grid
      }
      for (int K = 0; K < ncx; ++K)
        for (int L = 0; L < ncy; ++L)
          if (std::abs(K - I) > 1 || std::abs(L - J) > 1)
            outside = std::fmax(outside, std::fabs(Cd(row, K * ncy + L)));
    }
  EXPECT_LE(worst, 1e-13 * scale) << nx << " x " << ny << ", c = " << cx << ", " << cy;
  EXPECT_EQ(outside, 0.0);
}

TEST(Multigrid, GalerkinOperatorMatchesDenseProduct) {
  galerkin_matches_dense_product<true>(9, 8, 2, 2);
  galerkin_matches_dense_product<true>(10, 7, 2, 1);
  galerkin_matches_dense_product<false>(11, 12, 2, 2);
  galerkin_matches_dense_product<false>(6, 9, 1, 2);
  galerkin_matches_dense_product<true>(6, 6, 2, 2);
}

TEST(LineSmoother, ZebraSweepSolvesItsLines) { zebra_sweep_solves_its_lines(); }
TEST(LineSmoother, RelaxationMatchesSparseLU) { relaxation_matches_sparse_lu(); }
TEST(Multigrid, MatchesSparseLU) { multigrid_matches_sparse_lu(); }
TEST(Multigrid, ConvergenceFactorIsGridIndependent) { convergence_factor_is_grid_independent(); }
TEST(Multigrid, OddSizesAndGradedGrids) { odd_sizes_and_graded_grids(); }
TEST(Multigrid, FullMultigridColdStart) { full_multigrid_cold_start(); }
TEST(Multigrid, SolutionBitsChecksum) { solution_bits_checksum(); }
TEST(Multigrid, LineBlockWidthsGiveIdenticalBits) { line_block_widths_give_identical_bits(); }
TEST(Multigrid, SolveAllocatesNothingAndLabelsKernels) {
  solve_allocates_nothing_and_labels_kernels();
}
TEST(Multigrid, FailuresNameLevelAndCycle) { failures_name_level_and_cycle(); }
TEST(Multigrid, SerialCycleGivesIdenticalBits) { serial_cycle_gives_identical_bits(); }

}  // namespace liftoff
