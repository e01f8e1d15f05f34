// The per-line Thomas solver (kernels/tridiag.hpp) against analytic systems, sizes 1 and 2,
// zero pivots, and a batch of strided systems against an independent dense elimination.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "kernels/tridiag.hpp"

namespace liftoff {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Solves one system stored at stride `stride` in flat Views (lower, diag, upper, rhs), on the
// default execution space, inside a kernel (one thread, like a line of the smoother).
struct SolveOne {
  View1D a, b, c, d, work, x;
  int n;
  long stride;
  Kokkos::View<int, MemSpace> info;
  KOKKOS_INLINE_FUNCTION void operator()(const int) const {
    TridiagLines sys{{a.data(), stride}, {b.data(), stride}, {c.data(), stride}, {d.data(), stride}};
    info() = serial_tridiag_solve(n, sys, StridedLine{work.data(), stride}, StridedLine{x.data(), stride});
  }
};

struct HostSolution {
  std::vector<double> x;
  int info;
};

HostSolution solve_on_device(const std::vector<double>& a, const std::vector<double>& b,
                             const std::vector<double>& c, const std::vector<double>& d,
                             long stride) {
  const int n = static_cast<int>(b.size());
  const size_t len = static_cast<size_t>(n > 0 ? n : 1) * stride;
  SolveOne op{View1D("a", len), View1D("b", len), View1D("c", len), View1D("d", len),
              View1D("work", len), View1D("x", len), n, stride,
              Kokkos::View<int, MemSpace>("info")};
  auto ha = Kokkos::create_mirror_view(op.a), hb = Kokkos::create_mirror_view(op.b);
  auto hc = Kokkos::create_mirror_view(op.c), hd = Kokkos::create_mirror_view(op.d);
  // Fill the gaps between strided entries with garbage the solver must not read.
  Kokkos::deep_copy(ha, 1e300);
  Kokkos::deep_copy(hb, 1e300);
  Kokkos::deep_copy(hc, 1e300);
  Kokkos::deep_copy(hd, 1e300);
  for (int k = 0; k < n; ++k) {
    ha(k * stride) = a[k];
    hb(k * stride) = b[k];
    hc(k * stride) = c[k];
    hd(k * stride) = d[k];
  }
  Kokkos::deep_copy(op.a, ha);
  Kokkos::deep_copy(op.b, hb);
  Kokkos::deep_copy(op.c, hc);
  Kokkos::deep_copy(op.d, hd);
  Kokkos::parallel_for("liftoff::test::tridiag_one", RangePolicy(0, 1), op);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), op.x);
  auto hi = Kokkos::create_mirror_view_and_copy(HostSpace(), op.info);
  HostSolution s;
  s.info = hi();
  for (int k = 0; k < n; ++k) s.x.push_back(hx(k * stride));
  return s;
}

void analytic_3x3_symmetric() {
  // [2 -1 0; -1 2 -1; 0 -1 2] x = [1 0 1]  ->  x = [1 1 1]
  for (long stride : {1L, 3L}) {
    const HostSolution s = solve_on_device({0, -1, -1}, {2, 2, 2}, {-1, -1, 0}, {1, 0, 1}, stride);
    ASSERT_EQ(s.info, 0);
    for (double v : s.x) EXPECT_NEAR(v, 1.0, 4 * kEps);
  }
}

void analytic_3x3_nonsymmetric() {
  // [4 1 0; 2 5 1; 0 3 6] x = [2 -5 12]  ->  x = [1 -2 3]
  const HostSolution s = solve_on_device({0, 2, 3}, {4, 5, 6}, {1, 1, 0}, {2, -5, 12}, 7);
  ASSERT_EQ(s.info, 0);
  EXPECT_NEAR(s.x[0], 1.0, 8 * kEps);
  EXPECT_NEAR(s.x[1], -2.0, 8 * kEps);
  EXPECT_NEAR(s.x[2], 3.0, 8 * kEps);
}

void sizes_one_and_two() {
  const HostSolution one = solve_on_device({0}, {4}, {0}, {2}, 1);
  ASSERT_EQ(one.info, 0);
  EXPECT_DOUBLE_EQ(one.x[0], 0.5);
  // [2 1; 1 3] x = [4 7] -> x = [1 2]
  const HostSolution two = solve_on_device({0, 1}, {2, 3}, {1, 0}, {4, 7}, 2);
  ASSERT_EQ(two.info, 0);
  EXPECT_NEAR(two.x[0], 1.0, 4 * kEps);
  EXPECT_NEAR(two.x[1], 2.0, 4 * kEps);
  const HostSolution none = solve_on_device({}, {}, {}, {}, 1);
  EXPECT_EQ(none.info, 0);
}

void zero_pivot_info() {
  EXPECT_EQ(solve_on_device({0, 1, 1}, {0, 2, 2}, {1, 1, 0}, {1, 1, 1}, 1).info, 1);
  // [1 1; 1 1] is singular: the second pivot 1 - 1 * 1 vanishes.
  EXPECT_EQ(solve_on_device({0, 1}, {1, 1}, {1, 0}, {1, 1}, 1).info, 2);
  // Third pivot: pivots are 2, 2 - 1/2 = 1.5 and b2 - 1/1.5, which is exactly 0 for b2 = 2/3.
  EXPECT_EQ(solve_on_device({0, -1, -1}, {2, 2, 2.0 / 3.0}, {-1, -1, 0}, {1, 1, 1}, 1).info, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_on_device({0, 1}, {nan, 2}, {1, 0}, {1, 1}, 1).info, 1);
}

// Many independent systems interleaved at stride = count (as the x-lines of a LayoutRight
// field), solved in parallel, against Gaussian elimination with partial pivoting on the host.
struct SolveBatch {
  View1D a, b, c, d, work, x;
  int n, count;
  KOKKOS_INLINE_FUNCTION void operator()(const int line, int& bad) const {
    const long s = count;
    TridiagLines sys{{a.data() + line, s}, {b.data() + line, s}, {c.data() + line, s},
                     {d.data() + line, s}};
    if (serial_tridiag_solve(n, sys, StridedLine{work.data() + line, s},
                             StridedLine{x.data() + line, s}) != 0)
      ++bad;
  }
};

std::vector<double> dense_solve(std::vector<std::vector<double>> M, std::vector<double> r) {
  const int n = static_cast<int>(r.size());
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::fabs(M[i][k]) > std::fabs(M[p][k])) p = i;
    std::swap(M[k], M[p]);
    std::swap(r[k], r[p]);
    for (int i = k + 1; i < n; ++i) {
      const double f = M[i][k] / M[k][k];
      for (int j = k; j < n; ++j) M[i][j] -= f * M[k][j];
      r[i] -= f * r[k];
    }
  }
  std::vector<double> x(n);
  for (int i = n - 1; i >= 0; --i) {
    double s = r[i];
    for (int j = i + 1; j < n; ++j) s -= M[i][j] * x[j];
    x[i] = s / M[i][i];
  }
  return x;
}

void strided_batch_matches_dense() {
  const int n = 37, count = 64;
  const size_t len = static_cast<size_t>(n) * count;
  SolveBatch op{View1D("a", len), View1D("b", len), View1D("c", len), View1D("d", len),
                View1D("work", len), View1D("x", len), n, count};
  auto ha = Kokkos::create_mirror_view(op.a), hb = Kokkos::create_mirror_view(op.b);
  auto hc = Kokkos::create_mirror_view(op.c), hd = Kokkos::create_mirror_view(op.d);
  unsigned long long seed = 12345;
  auto rnd = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (size_t p = 0; p < len; ++p) {
    ha(p) = -rnd();
    hc(p) = -3.0 * rnd();            // strongly non-symmetric (upwind-like)
    hb(p) = 0.5 + std::fabs(ha(p)) + std::fabs(hc(p)) * rnd();  // not always dominant
    hd(p) = 2.0 * rnd() - 1.0;
  }
  Kokkos::deep_copy(op.a, ha);
  Kokkos::deep_copy(op.b, hb);
  Kokkos::deep_copy(op.c, hc);
  Kokkos::deep_copy(op.d, hd);
  int bad = 0;
  Kokkos::parallel_reduce("liftoff::test::tridiag_batch", RangePolicy(0, count), op, bad);
  ASSERT_EQ(bad, 0);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), op.x);
  for (int line = 0; line < count; ++line) {
    std::vector<std::vector<double>> M(n, std::vector<double>(n, 0.0));
    std::vector<double> r(n);
    for (int k = 0; k < n; ++k) {
      const size_t p = static_cast<size_t>(k) * count + line;
      if (k > 0) M[k][k - 1] = ha(p);
      M[k][k] = hb(p);
      if (k + 1 < n) M[k][k + 1] = hc(p);
      r[k] = hd(p);
    }
    const std::vector<double> ref = dense_solve(M, r);
    double scale = 0.0;
    for (double v : ref) scale = std::max(scale, std::fabs(v));
    for (int k = 0; k < n; ++k)
      ASSERT_NEAR(hx(static_cast<size_t>(k) * count + line), ref[k], 1e-11 * scale)
          << "line " << line << " row " << k;
  }
}

}  // namespace

TEST(Tridiag, Analytic3x3Symmetric) { analytic_3x3_symmetric(); }
TEST(Tridiag, Analytic3x3NonSymmetric) { analytic_3x3_nonsymmetric(); }
TEST(Tridiag, SizesOneAndTwo) { sizes_one_and_two(); }
TEST(Tridiag, ZeroPivotInfo) { zero_pivot_info(); }
TEST(Tridiag, StridedBatchMatchesDenseElimination) { strided_batch_matches_dense(); }

}  // namespace liftoff
