#pragma once
// The one place that names liftoff's execution and memory spaces, its View aliases and the
// math functions kernels may call. No other file in kernels/ may test a backend macro.
#include <Kokkos_Core.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

namespace liftoff {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using HostExecSpace = Kokkos::DefaultHostExecutionSpace;
using HostSpace = Kokkos::HostSpace;

// Fields on the grid are indexed (i, j): i along x (leading edge -> trailing edge),
// j along y (y = 0 edge -> y = W edge).
using View1D = Kokkos::View<double*, MemSpace>;
using View2D = Kokkos::View<double**, MemSpace>;
using View3D = Kokkos::View<double***, MemSpace>;
using IView2D = Kokkos::View<int**, MemSpace>;
using ConstView1D = Kokkos::View<const double*, MemSpace>;
using ConstView2D = Kokkos::View<const double**, MemSpace>;
/// Read-only table (lookup tables for flow factors and contact integrals).
using TableView = Kokkos::View<const double*, MemSpace, Kokkos::MemoryTraits<Kokkos::RandomAccess>>;
// Host mirrors share the device Views' layout (LayoutLeft on CUDA, LayoutRight on host
// backends), so deep_copy between them is always legal.
using HostView1D = View1D::HostMirror;
using HostView2D = View2D::HostMirror;

/// Most lines of one colour that one thread of the zebra line smoother relaxes together
/// (kernels/line_smoother.hpp, ZebraLineSweep; the multigrid's setup picks the width per level):
/// for lines that run across the layout's contiguous index (x-lines under LayoutRight) the lines
/// of a block are 2 doubles apart and share each cache line; for contiguous lines several
/// interleaved recurrences hide the latency of the Thomas chain. Host backends: 16 and 4; a
/// device: 1 (one line per thread, neighbouring threads on neighbouring lines).
constexpr bool kHostMemory = std::is_same<MemSpace, Kokkos::HostSpace>::value;
constexpr int kLineBlockStrided = kHostMemory ? 16 : 1;
constexpr int kLineBlockContiguous = kHostMemory ? 4 : 1;

using RangePolicy = Kokkos::RangePolicy<ExecSpace>;
using MDPolicy2D = Kokkos::MDRangePolicy<ExecSpace, Kokkos::Rank<2>>;

/// Whether F has a member row(i, ny) running f(i, j) for the whole row (in any order).
template <class F, class = void>
struct HasRowMember : std::false_type {};
template <class F>
struct HasRowMember<F, std::void_t<decltype(std::declval<const F&>().row(0, 0))>>
    : std::true_type {};

/// Whether F has a member row(i, ny, v) folding f(i, j, v) for the whole row into v.
template <class F, class T, class = void>
struct HasReduceRowMember : std::false_type {};
template <class F, class T>
struct HasReduceRowMember<
    F, T, std::void_t<decltype(std::declval<const F&>().row(0, 0, std::declval<T&>()))>>
    : std::true_type {};

/// One work item per i running f(i, j) for j = 0 .. ny - 1 (see for_nodes), or f.row(i, ny)
/// where F has one.
template <class F>
struct NodeRows {
  F f;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    // A local copy: the compiler may keep its View pointers and strides in registers across
    // the row (stores through the Views cannot reach it), instead of reloading them per node.
    const F g = f;
    if constexpr (HasRowMember<F>::value)
      g.row(i, ny);
    else
      for (int j = 0; j < ny; ++j) g(i, j);
  }
};

/// parallel_for of f(i, j) over an nx x ny range of nodes or faces, for functors whose (i, j)
/// results do not depend on each other (f.row(i, ny), where F has it, must do the same as
/// f(i, j) for every j). Host backends take one work item per i with j
/// innermost (contiguous in LayoutRight, and the functor's Views are read once per row instead
/// of once per node: MDRange calls the functor through a tile loop); device backends an
/// MDRange over both. Same results either way.
template <class F>
void for_nodes(const std::string& label, int nx, int ny, const F& f) {
  if constexpr (kHostMemory)
    Kokkos::parallel_for(label, RangePolicy(0, nx), NodeRows<F>{f, ny});
  else
    Kokkos::parallel_for(label, MDPolicy2D({0, 0}, {nx, ny}), f);
}

/// One work item per i folding f(i, j, v) for j = 0 .. ny - 1 into v (see reduce_nodes), or
/// f.row(i, ny, v) where F has one.
template <class F, class T>
struct NodeRowsReduce {
  F f;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, T& v) const {
    // local copies of the functor and the value, as in NodeRows (same operations in order)
    const F g = f;
    T w = v;
    if constexpr (HasReduceRowMember<F, T>::value)
      g.row(i, ny, w);
    else
      for (int j = 0; j < ny; ++j) g(i, j, w);
    v = w;
  }
};

/// parallel_reduce of f(i, j, v) over an nx x ny range into result (a reducer such as
/// Kokkos::Max<T>(x), or a T& to sum into), laid out like for_nodes: one work item per i on
/// host backends, an MDRange on devices. For order-independent reductions only (max, min,
/// integer counts): a floating-point sum would depend on the layout.
template <class T, class F, class Result>
void reduce_nodes(const std::string& label, int nx, int ny, const F& f, Result&& result) {
  if constexpr (kHostMemory)
    Kokkos::parallel_reduce(label, RangePolicy(0, nx), NodeRowsReduce<F, T>{f, ny},
                            std::forward<Result>(result));
  else
    Kokkos::parallel_reduce(label, MDPolicy2D({0, 0}, {nx, ny}), f, std::forward<Result>(result));
}

/// Before a loop whose iterations touch disjoint memory (the lines of a line block): lets GCC
/// vectorise it without the run-time overlap checks it would otherwise emit (for a block of 4-16
/// lines those checks cost as much as the work). Nothing for other compilers.
#if defined(__GNUC__) && !defined(__clang__) && !defined(__CUDACC__) && !defined(__INTEL_COMPILER)
#define LIFTOFF_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define LIFTOFF_INDEPENDENT_ITERATIONS
#endif

// Kokkos 3.4 keeps its math functions in Kokkos::Experimental; 3.7+ in Kokkos::.
namespace kmath {
#if KOKKOS_VERSION >= 30700
namespace km = ::Kokkos;
#else
namespace km = ::Kokkos::Experimental;
#endif
KOKKOS_INLINE_FUNCTION double sqrt(double x) { return km::sqrt(x); }
KOKKOS_INLINE_FUNCTION double cbrt(double x) { return km::cbrt(x); }
KOKKOS_INLINE_FUNCTION double exp(double x) { return km::exp(x); }
KOKKOS_INLINE_FUNCTION double log(double x) { return km::log(x); }
KOKKOS_INLINE_FUNCTION double pow(double x, double y) { return km::pow(x, y); }
KOKKOS_INLINE_FUNCTION double fabs(double x) { return km::fabs(x); }
KOKKOS_INLINE_FUNCTION double erfc(double x) { return km::erfc(x); }
KOKKOS_INLINE_FUNCTION double floor(double x) { return km::floor(x); }
KOKKOS_INLINE_FUNCTION bool isfinite(double x) { return km::isfinite(x); }
/// The largest finite double (DBL_MAX): x <= kFiniteMax is false for NaN and +inf.
constexpr double kFiniteMax = 1.7976931348623157e308;
/// 1 where v is not positive and finite (zero, negative, NaN, +-inf), else 0, as a double: a
/// count of bad entries summed in a double (exact for whole numbers below 2^53) lets GCC
/// vectorise the loop, where an int count does not.
KOKKOS_INLINE_FUNCTION double not_positive_finite(double v) {
  return (v > 0.0 && v <= kFiniteMax) ? 0.0 : 1.0;
}
KOKKOS_INLINE_FUNCTION double fmin(double a, double b) { return a < b ? a : b; }
KOKKOS_INLINE_FUNCTION double fmax(double a, double b) { return a > b ? a : b; }
}  // namespace kmath

/// The IEEE-754 bits of x (a bit cast: memcpy is valid in host and device code).
KOKKOS_INLINE_FUNCTION std::uint64_t double_bits(double x) {
  std::uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

/// Two doubles operated on together, lane by lane (the pressure and area cubics of the contact
/// table, two faces of the face-flux kernel, two columns of the air-force rows): one SSE2
/// instruction per operation through GCC/Clang's vector extension on host compilers, a plain
/// pair elsewhere (devices, other compilers). Each lane does the same IEEE operations either
/// way, so the results are the same bits (-DLIFTOFF_NO_VECTOR_PAIR forces the plain pair, to
/// check that).
#if !defined(LIFTOFF_NO_VECTOR_PAIR) && defined(__GNUC__) && !defined(__CUDACC__) && \
    !defined(__HIPCC__) && !defined(__SYCL_DEVICE_ONLY__) && !defined(__INTEL_COMPILER)
#define LIFTOFF_VECTOR_PAIR 1
#endif
struct DoublePair {
#ifdef LIFTOFF_VECTOR_PAIR
  typedef double Vec __attribute__((vector_size(16)));
  Vec v;
#else
  double v[2];
#endif
  static constexpr int lanes = 2;
  KOKKOS_FORCEINLINE_FUNCTION double first() const { return v[0]; }
  KOKKOS_FORCEINLINE_FUNCTION double second() const { return v[1]; }
  KOKKOS_FORCEINLINE_FUNCTION double lane(const int l) const { return v[l]; }
};
/// Fused multiply-add a * b + c, rounded once, where the host target has FMA (x86 with
/// __FMA__, e.g. -march=native on any CPU since 2013) and the vector forms are on: then the
/// scalar, pair and quad forms below all use the instruction, so every path of the contact lookup
/// keeps the same bits. Elsewhere (the compiler's default x86-64 target, other host compilers,
/// device code) it is the multiply and then the add, as written: -ffp-contract=off
/// (CMakeLists.txt) keeps the compiler from fusing anything else. kFusedMultiplyAdd says which.
#if defined(LIFTOFF_VECTOR_PAIR) && defined(__FMA__)
#define LIFTOFF_FUSED_MULTIPLY_ADD 1
#endif
#ifdef LIFTOFF_FUSED_MULTIPLY_ADD
constexpr bool kFusedMultiplyAdd = true;
#else
constexpr bool kFusedMultiplyAdd = false;
#endif
KOKKOS_FORCEINLINE_FUNCTION double fused_mul_add(const double a, const double b, const double c) {
#ifdef LIFTOFF_FUSED_MULTIPLY_ADD
  return __builtin_fma(a, b, c);
#else
  return a * b + c;
#endif
}
/// (a, b).
KOKKOS_FORCEINLINE_FUNCTION DoublePair pair_of(double a, double b) {
  DoublePair r;
#ifdef LIFTOFF_VECTOR_PAIR
  r.v = DoublePair::Vec{a, b};
#else
  r.v[0] = a;
  r.v[1] = b;
#endif
  return r;
}
/// (a, a).
KOKKOS_FORCEINLINE_FUNCTION DoublePair splat(double a) { return pair_of(a, a); }
/// (p[0], p[1]) (any alignment).
KOKKOS_FORCEINLINE_FUNCTION DoublePair load_pair(const double* p) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  __builtin_memcpy(&r.v, p, sizeof(r.v));
  return r;
#else
  return pair_of(p[0], p[1]);
#endif
}
/// (p[0], p[1]) from a 16-byte aligned address (the caller guarantees it): lets the compiler
/// fold the load into the arithmetic that uses it.
KOKKOS_FORCEINLINE_FUNCTION DoublePair load_pair_aligned(const double* p) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = *static_cast<const DoublePair::Vec*>(__builtin_assume_aligned(p, 16));
  return r;
#else
  return pair_of(p[0], p[1]);
#endif
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair operator+(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = a.v + b.v;
  return r;
#else
  return pair_of(a.v[0] + b.v[0], a.v[1] + b.v[1]);
#endif
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair operator*(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = a.v * b.v;
  return r;
#else
  return pair_of(a.v[0] * b.v[0], a.v[1] * b.v[1]);
#endif
}

KOKKOS_FORCEINLINE_FUNCTION DoublePair operator-(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = a.v - b.v;
  return r;
#else
  return pair_of(a.v[0] - b.v[0], a.v[1] - b.v[1]);
#endif
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair operator/(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = a.v / b.v;
  return r;
#else
  return pair_of(a.v[0] / b.v[0], a.v[1] / b.v[1]);
#endif
}
/// Lane by lane a * b + c: fused where kFusedMultiplyAdd (one FMA instruction), else as written.
KOKKOS_FORCEINLINE_FUNCTION DoublePair fused_mul_add(const DoublePair& a, const DoublePair& b,
                                                     const DoublePair& c) {
#ifdef LIFTOFF_FUSED_MULTIPLY_ADD
  DoublePair r;
  r.v = __builtin_ia32_vfmaddpd(a.v, b.v, c.v);
  return r;
#else
  return a * b + c;
#endif
}
/// p[0], p[1] = v (any alignment).
KOKKOS_FORCEINLINE_FUNCTION void store_pair(double* p, const DoublePair& v) {
#ifdef LIFTOFF_VECTOR_PAIR
  __builtin_memcpy(p, &v.v, sizeof(v.v));
#else
  p[0] = v.v[0];
  p[1] = v.v[1];
#endif
}
/// Lane by lane a > b ? x : y (false where a or b is NaN).
KOKKOS_FORCEINLINE_FUNCTION DoublePair select_greater(const DoublePair& a, const DoublePair& b,
                                                      const DoublePair& x, const DoublePair& y) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = a.v > b.v ? x.v : y.v;
  return r;
#else
  return pair_of(a.v[0] > b.v[0] ? x.v[0] : y.v[0], a.v[1] > b.v[1] ? x.v[1] : y.v[1]);
#endif
}
#ifdef LIFTOFF_VECTOR_PAIR
namespace detail {
typedef long long PairMask __attribute__((vector_size(16)));
/// True where both lanes of a compare's mask are set: SSE2's movmskpd, else two lane tests.
KOKKOS_FORCEINLINE_FUNCTION bool both_set(const PairMask m) {
#ifdef __SSE2__
  return __builtin_ia32_movmskpd(reinterpret_cast<DoublePair::Vec>(m)) == 3;
#else
  return (m[0] & m[1]) != 0;
#endif
}
}  // namespace detail
#endif
/// True where a < b in both lanes (false where a lane is NaN).
KOKKOS_FORCEINLINE_FUNCTION bool all_less(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  return detail::both_set(a.v < b.v);
#else
  return a.v[0] < b.v[0] && a.v[1] < b.v[1];
#endif
}
/// True where a <= b in both lanes (false where a lane is NaN).
KOKKOS_FORCEINLINE_FUNCTION bool all_less_equal(const DoublePair& a, const DoublePair& b) {
#ifdef LIFTOFF_VECTOR_PAIR
  return detail::both_set(a.v <= b.v);
#else
  return a.v[0] <= b.v[0] && a.v[1] <= b.v[1];
#endif
}
/// Splits x = u s (0 <= x < 2^31) into a whole number k and a fraction tau = x - k in [0, 1]:
/// floor(x) and x - floor(x), except that where x is a whole number k may be x - 1 with tau = 1.
/// It rounds x - 1/2 to the nearest integer by adding and subtracting 1.5 * 2^52, plain IEEE
/// arithmetic and a bit cast, so every backend gets the same bits; on the host the pair and quad
/// versions do all lanes with packed operations, a shorter dependency chain than float-to-integer
/// conversions and back. Without FMA, x = u s is rounded first, and x - 1/2 and tau = x - k are
/// exact. With FMA (kFusedMultiplyAdd) the product is not rounded on its own: x - 1/2 and
/// tau = u s - k are rounded once each, so where x lies within an ulp of a whole number k may be
/// that number from either side and tau may fall outside [0, 1] by that ulp (the cubics are
/// evaluated there just the same). u >= 0 gives k >= 0; callers clamp k at their upper end.
constexpr double kWholeMagic = 6755399441055744.0;  // 1.5 * 2^52: its ulp is 1
KOKKOS_FORCEINLINE_FUNCTION double split_whole(const double u, const double s, long& k) {
  const double t = fused_mul_add(u, s, -0.5) + kWholeMagic;
  k = static_cast<long>(static_cast<std::uint32_t>(double_bits(t)));  // 1.5 * 2^52 + k
  return fused_mul_add(u, s, kWholeMagic - t);                        // kWholeMagic - t = -k
}
/// The pair version: k[0], k[1] and the fractions.
KOKKOS_FORCEINLINE_FUNCTION DoublePair split_whole(const DoublePair& u, const DoublePair& s,
                                                   long* k) {
#ifdef LIFTOFF_VECTOR_PAIR
  typedef long long Bits __attribute__((vector_size(16)));
  const DoublePair magic = splat(kWholeMagic);
  const DoublePair t = fused_mul_add(u, s, splat(-0.5)) + magic;
  const Bits bits = reinterpret_cast<Bits>(t.v);
  k[0] = static_cast<long>(static_cast<std::uint32_t>(bits[0]));
  k[1] = static_cast<long>(static_cast<std::uint32_t>(bits[1]));
  return fused_mul_add(u, s, magic - t);
#else
  const double tau0 = split_whole(u.v[0], s.v[0], k[0]);
  return pair_of(tau0, split_whole(u.v[1], s.v[1], k[1]));
#endif
}
/// (a.first, b.first) and (a.second, b.second): the 2 x 2 transpose of two pairs.
KOKKOS_FORCEINLINE_FUNCTION DoublePair first_lanes(const DoublePair& a, const DoublePair& b) {
  return pair_of(a.first(), b.first());
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair second_lanes(const DoublePair& a, const DoublePair& b) {
  return pair_of(a.second(), b.second());
}
/// Lane by lane |a| (the sign bit cleared, as fabs).
KOKKOS_FORCEINLINE_FUNCTION DoublePair pair_fabs(const DoublePair& a) {
#ifdef LIFTOFF_VECTOR_PAIR
  typedef long long Bits __attribute__((vector_size(16)));
  const Bits m = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  DoublePair r;
  r.v = reinterpret_cast<DoublePair::Vec>(reinterpret_cast<Bits>(a.v) & m);
  return r;
#else
  return pair_of(kmath::fabs(a.v[0]), kmath::fabs(a.v[1]));
#endif
}
/// Lane by lane kmath::fmax: a > b ? a : b.
KOKKOS_FORCEINLINE_FUNCTION DoublePair pair_fmax(const DoublePair& a, const DoublePair& b) {
  return select_greater(a, b, a, b);
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair operator-(const DoublePair& a) {
#ifdef LIFTOFF_VECTOR_PAIR
  DoublePair r;
  r.v = -a.v;
  return r;
#else
  return pair_of(-a.v[0], -a.v[1]);
#endif
}

/// Four doubles operated on together, lane by lane: the contact reduction's four-cell step
/// (kernels/contact.hpp). One AVX instruction per operation where the host compiler targets
/// 256-bit vectors (LIFTOFF_HOST_ARCH, CMakeLists.txt), a plain array elsewhere; each lane does
/// the same IEEE operations either way. kWideHostVectors says whether the 256-bit form is on:
/// code that has a two-lane form as well picks between them by it.
#if defined(LIFTOFF_VECTOR_PAIR) && defined(__AVX__) && defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define LIFTOFF_VECTOR_QUAD 1
#endif
#endif
#ifdef LIFTOFF_VECTOR_QUAD
constexpr bool kWideHostVectors = true;
#else
constexpr bool kWideHostVectors = false;
#endif
struct DoubleQuad {
#ifdef LIFTOFF_VECTOR_QUAD
  typedef double Vec __attribute__((vector_size(32)));
  Vec v;
#else
  double v[4];
#endif
  static constexpr int lanes = 4;
  KOKKOS_FORCEINLINE_FUNCTION double lane(const int l) const { return v[l]; }
};
/// (a, a, a, a).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad quad_of(const double a) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  r.v = DoubleQuad::Vec{a, a, a, a};
#else
  for (int l = 0; l < 4; ++l) r.v[l] = a;
#endif
  return r;
}
/// (p[0], p[1], p[2], p[3]) (any alignment).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad load_quad(const double* p) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  __builtin_memcpy(&r.v, p, sizeof(r.v));
#else
  for (int l = 0; l < 4; ++l) r.v[l] = p[l];
#endif
  return r;
}
/// p[0..3] = v (any alignment).
KOKKOS_FORCEINLINE_FUNCTION void store_quad(double* p, const DoubleQuad& v) {
#ifdef LIFTOFF_VECTOR_QUAD
  __builtin_memcpy(p, &v.v, sizeof(v.v));
#else
  for (int l = 0; l < 4; ++l) p[l] = v.v[l];
#endif
}
/// (lo[0], lo[1], hi[0], hi[1]) from two 16-byte aligned addresses (the caller guarantees it).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad join_pairs_aligned(const double* lo, const double* hi) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  const DoublePair::Vec a = *static_cast<const DoublePair::Vec*>(__builtin_assume_aligned(lo, 16));
  const DoublePair::Vec b = *static_cast<const DoublePair::Vec*>(__builtin_assume_aligned(hi, 16));
  r.v = __builtin_shufflevector(a, b, 0, 1, 2, 3);
#else
  r.v[0] = lo[0];
  r.v[1] = lo[1];
  r.v[2] = hi[0];
  r.v[3] = hi[1];
#endif
  return r;
}
/// q[m] = (lo[2m], lo[2m + 1], hi[2m], hi[2m + 1]) for m = 0 .. 3, from two blocks of eight
/// doubles at 32-byte aligned addresses (the caller guarantees it): the four join_pairs_aligned(lo
/// + 2m, hi + 2m) from four 32-byte loads and four shuffles across the 128-bit halves instead of
/// eight 16-byte loads. The same values either way; on x86 the vector loads are the scarcer slots
/// (two per cycle), so half as many of them pay for the shuffles.
KOKKOS_FORCEINLINE_FUNCTION void join_blocks_aligned(const double* lo, const double* hi,
                                                     DoubleQuad q[4]) {
#ifdef LIFTOFF_VECTOR_QUAD
  const DoubleQuad::Vec* const a =
      static_cast<const DoubleQuad::Vec*>(__builtin_assume_aligned(lo, 32));
  const DoubleQuad::Vec* const b =
      static_cast<const DoubleQuad::Vec*>(__builtin_assume_aligned(hi, 32));
  const DoubleQuad::Vec a0 = a[0], a1 = a[1], b0 = b[0], b1 = b[1];
  q[0].v = __builtin_shufflevector(a0, b0, 0, 1, 4, 5);
  q[1].v = __builtin_shufflevector(a0, b0, 2, 3, 6, 7);
  q[2].v = __builtin_shufflevector(a1, b1, 0, 1, 4, 5);
  q[3].v = __builtin_shufflevector(a1, b1, 2, 3, 6, 7);
#else
  for (int m = 0; m < 4; ++m) q[m] = join_pairs_aligned(lo + 2 * m, hi + 2 * m);
#endif
}
/// Odd = 0: (a0, b0, a2, b2); Odd = 1: (a1, b1, a3, b3): unpcklpd / unpckhpd in each 128-bit
/// half.
template <int Odd>
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad interleave(const DoubleQuad& a, const DoubleQuad& b) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  r.v = __builtin_shufflevector(a.v, b.v, Odd, 4 + Odd, 2 + Odd, 6 + Odd);
#else
  r.v[0] = a.v[Odd];
  r.v[1] = b.v[Odd];
  r.v[2] = a.v[2 + Odd];
  r.v[3] = b.v[2 + Odd];
#endif
  return r;
}
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad interleave_even(const DoubleQuad& a, const DoubleQuad& b) {
  return interleave<0>(a, b);
}
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad interleave_odd(const DoubleQuad& a, const DoubleQuad& b) {
  return interleave<1>(a, b);
}
/// (a0, a0, a2, a2) and (a1, a1, a3, a3).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad duplicate_even(const DoubleQuad& a) {
  return interleave_even(a, a);
}
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad duplicate_odd(const DoubleQuad& a) {
  return interleave_odd(a, a);
}
#ifdef LIFTOFF_VECTOR_QUAD
#define LIFTOFF_QUAD_OP(op)                                                                      \
  KOKKOS_FORCEINLINE_FUNCTION DoubleQuad operator op(const DoubleQuad& a, const DoubleQuad& b) { \
    DoubleQuad r;                                                                                \
    r.v = a.v op b.v;                                                                            \
    return r;                                                                                    \
  }
#else
#define LIFTOFF_QUAD_OP(op)                                                                      \
  KOKKOS_FORCEINLINE_FUNCTION DoubleQuad operator op(const DoubleQuad& a, const DoubleQuad& b) { \
    DoubleQuad r;                                                                                \
    for (int l = 0; l < 4; ++l) r.v[l] = a.v[l] op b.v[l];                                       \
    return r;                                                                                    \
  }
#endif
LIFTOFF_QUAD_OP(+)
LIFTOFF_QUAD_OP(-)
LIFTOFF_QUAD_OP(*)
#undef LIFTOFF_QUAD_OP
/// Lane by lane a * b + c: fused where kFusedMultiplyAdd (one FMA instruction), else as written.
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad fused_mul_add(const DoubleQuad& a, const DoubleQuad& b,
                                                     const DoubleQuad& c) {
  DoubleQuad r;
#if defined(LIFTOFF_FUSED_MULTIPLY_ADD) && defined(LIFTOFF_VECTOR_QUAD)
  r.v = __builtin_ia32_vfmaddpd256(a.v, b.v, c.v);
#else
  for (int l = 0; l < 4; ++l) r.v[l] = fused_mul_add(a.v[l], b.v[l], c.v[l]);
#endif
  return r;
}
/// Lane by lane a > b ? x : y (false where a or b is NaN).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad select_greater(const DoubleQuad& a, const DoubleQuad& b,
                                                      const DoubleQuad& x, const DoubleQuad& y) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  r.v = a.v > b.v ? x.v : y.v;
#else
  for (int l = 0; l < 4; ++l) r.v[l] = a.v[l] > b.v[l] ? x.v[l] : y.v[l];
#endif
  return r;
}
/// Lane by lane |a| (the sign bit cleared, as fabs).
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad lane_fabs(const DoubleQuad& a) {
  DoubleQuad r;
#ifdef LIFTOFF_VECTOR_QUAD
  typedef long long Bits __attribute__((vector_size(32)));
  const long long m = 0x7fffffffffffffffLL;
  r.v = reinterpret_cast<DoubleQuad::Vec>(reinterpret_cast<Bits>(a.v) & Bits{m, m, m, m});
#else
  for (int l = 0; l < 4; ++l) r.v[l] = kmath::fabs(a.v[l]);
#endif
  return r;
}
/// True where a < b (a <= b) in all four lanes (false where a lane is NaN): vmovmskpd.
KOKKOS_FORCEINLINE_FUNCTION bool all_less(const DoubleQuad& a, const DoubleQuad& b) {
#ifdef LIFTOFF_VECTOR_QUAD
  return __builtin_ia32_movmskpd256(a.v < b.v) == 15;
#else
  return a.v[0] < b.v[0] && a.v[1] < b.v[1] && a.v[2] < b.v[2] && a.v[3] < b.v[3];
#endif
}
KOKKOS_FORCEINLINE_FUNCTION bool all_less_equal(const DoubleQuad& a, const DoubleQuad& b) {
#ifdef LIFTOFF_VECTOR_QUAD
  return __builtin_ia32_movmskpd256(a.v <= b.v) == 15;
#else
  return a.v[0] <= b.v[0] && a.v[1] <= b.v[1] && a.v[2] <= b.v[2] && a.v[3] <= b.v[3];
#endif
}
#ifdef LIFTOFF_VECTOR_QUAD
/// The quad split_whole's arithmetic: the fractions, and the bits of 1.5 * 2^52 + k per lane.
typedef long long QuadBits __attribute__((vector_size(32)));
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad split_whole_bits(const DoubleQuad& u, const DoubleQuad& s,
                                                        QuadBits& bits) {
  const DoubleQuad magic = quad_of(kWholeMagic);
  const DoubleQuad t = fused_mul_add(u, s, quad_of(-0.5)) + magic;
  bits = reinterpret_cast<QuadBits>(t.v);
  return fused_mul_add(u, s, magic - t);
}
#endif
/// The quad version: k[0 .. 3] and the fractions.
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad split_whole(const DoubleQuad& u, const DoubleQuad& s,
                                                   long* k) {
#ifdef LIFTOFF_VECTOR_QUAD
  QuadBits bits;
  const DoubleQuad tau = split_whole_bits(u, s, bits);
  for (int l = 0; l < 4; ++l) k[l] = static_cast<long>(static_cast<std::uint32_t>(bits[l]));
#else
  DoubleQuad tau;
  for (int l = 0; l < 4; ++l) tau.v[l] = split_whole(u.v[l], s.v[l], k[l]);
#endif
  return tau;
}
/// split_whole with the k written to memory by one vector store, for code that reads them back
/// later (ContactReduceFunctor's two-phase chunks), not in the next instructions: a load right
/// after a vector store waits for it (store forwarding), which costs more than moving the lanes
/// to integer registers one by one. The same k and fractions.
KOKKOS_FORCEINLINE_FUNCTION DoubleQuad split_whole_store(const DoubleQuad& u, const DoubleQuad& s,
                                                         long* k) {
#ifdef LIFTOFF_VECTOR_QUAD
  static_assert(sizeof(long) == sizeof(long long), "split_whole_store stores 64-bit lanes");
  QuadBits bits;
  const DoubleQuad tau = split_whole_bits(u, s, bits);
  const long long low = 0xffffffffLL;  // k < 2^31: the low word of the bits
  bits &= QuadBits{low, low, low, low};
  __builtin_memcpy(k, &bits, sizeof bits);
  return tau;
#else
  return split_whole(u, s, k);
#endif
}
KOKKOS_FORCEINLINE_FUNCTION DoublePair split_whole_store(const DoublePair& u, const DoublePair& s,
                                                         long* k) {
  return split_whole(u, s, k);
}

/// Code written once for DoublePair and DoubleQuad (V, V::lanes lanes): loads and stores of
/// V::lanes consecutive doubles, the lanes' sum.
template <class V>
KOKKOS_FORCEINLINE_FUNCTION V load_lanes(const double* p) {
  if constexpr (std::is_same<V, DoublePair>::value)
    return load_pair(p);
  else
    return load_quad(p);
}
KOKKOS_FORCEINLINE_FUNCTION void store_lanes(double* p, const DoublePair& v) { store_pair(p, v); }
KOKKOS_FORCEINLINE_FUNCTION void store_lanes(double* p, const DoubleQuad& v) { store_quad(p, v); }
/// The lanes' sum, pairwise: (v0 + v1) and ((v0 + v1) + (v2 + v3)).
KOKKOS_FORCEINLINE_FUNCTION double lane_sum(const DoublePair& v) { return v.first() + v.second(); }
KOKKOS_FORCEINLINE_FUNCTION double lane_sum(const DoubleQuad& v) {
  return (v.lane(0) + v.lane(1)) + (v.lane(2) + v.lane(3));
}
/// The lane operations for code written once for double, DoublePair and DoubleQuad (T): a constant
/// in every lane, and select_greater, fabs and fmax lane by lane.
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T lanes_of(double a) {
  if constexpr (std::is_same<T, double>::value) {
    return a;
  } else if constexpr (std::is_same<T, DoubleQuad>::value) {
    return quad_of(a);
  } else {
    return splat(a);
  }
}
KOKKOS_FORCEINLINE_FUNCTION double select_greater(double a, double b, double x, double y) {
  return a > b ? x : y;
}
KOKKOS_FORCEINLINE_FUNCTION double lane_fabs(double a) { return kmath::fabs(a); }
KOKKOS_FORCEINLINE_FUNCTION DoublePair lane_fabs(const DoublePair& a) { return pair_fabs(a); }
KOKKOS_FORCEINLINE_FUNCTION double lane_fmax(double a, double b) { return kmath::fmax(a, b); }
KOKKOS_FORCEINLINE_FUNCTION DoublePair lane_fmax(const DoublePair& a, const DoublePair& b) {
  return pair_fmax(a, b);
}

/// RAII profiling region (Kokkos 3.4 has no ScopedRegion).
class ProfileRegion {
 public:
  explicit ProfileRegion(const char* name) { Kokkos::Profiling::pushRegion(name); }
  ~ProfileRegion() { Kokkos::Profiling::popRegion(); }
  ProfileRegion(const ProfileRegion&) = delete;
  ProfileRegion& operator=(const ProfileRegion&) = delete;
};

/// Human-readable name of the execution space and its concurrency, e.g. "OpenMP x2".
std::string execution_space_description();

}  // namespace liftoff
