// Multigrid set-up: the level hierarchy (sizes and every View, allocated once) and, per solve,
// the prolongation weights and Galerkin coarse operators of the caller's system.
#include <algorithm>
#include <string>

#include "kernels/line_smoother.hpp"
#include "solver/error.hpp"
#include "solver/multigrid.hpp"

namespace liftoff {

namespace {
constexpr int kCoarsestLines = 5;  // a direction with more lines than this is coarsened

View2D field(const std::string& tag, const char* name, int nx, int ny) {
  return View2D(tag + "." + name, nx, ny);
}
}  // namespace

void Multigrid::setup(int nx, int ny, const MultigridOptions& options) {
  hierarchy_built_ = false;
  ProfileRegion region("liftoff::Multigrid::setup");
  LIFTOFF_REQUIRE(nx >= 1 && ny >= 1, "Multigrid::setup: grid " + std::to_string(nx) + " x " +
                                          std::to_string(ny) + " is empty");
  LIFTOFF_REQUIRE(options.max_levels >= 0, "Multigrid::setup: max_levels < 0");
  LIFTOFF_REQUIRE(options.pre_sweeps >= 0 && options.post_sweeps >= 0 &&
                      options.pre_sweeps + options.post_sweeps >= 1,
                  "Multigrid::setup: need at least one pre- or post-smoothing sweep");
  LIFTOFF_REQUIRE(options.coarse_sweeps >= 1, "Multigrid::setup: coarse_sweeps < 1");
  LIFTOFF_REQUIRE(options.max_cycles >= 1, "Multigrid::setup: max_cycles < 1");
  LIFTOFF_REQUIRE(options.tolerance >= 0.0, "Multigrid::setup: tolerance < 0");
  LIFTOFF_REQUIRE(options.correction_scale > 0.0, "Multigrid::setup: correction_scale <= 0");
  LIFTOFF_REQUIRE(options.line_block >= 0 && options.line_block <= kMaxLineBlock,
                  "Multigrid::setup: line_block " + std::to_string(options.line_block) +
                      " is outside 0 .. " + std::to_string(kMaxLineBlock));
  options_ = options;
  levels_.clear();

  int lx = nx, ly = ny;
  for (int l = 0;; ++l) {
    Level lev;
    lev.nx = lx;
    lev.ny = ly;
    const bool last = (options.max_levels > 0 && l + 1 >= options.max_levels) ||
                      (lx <= kCoarsestLines && ly <= kCoarsestLines);
    lev.cx = (!last && lx > kCoarsestLines) ? 2 : 1;
    lev.cy = (!last && ly > kCoarsestLines) ? 2 : 1;
    const std::string tag = "liftoff::Multigrid::level" + std::to_string(l);
    if (l > 0) {  // level 0 uses the caller's system and solution
      lev.A.aP = field(tag, "aP", lx, ly);
      lev.A.aE = field(tag, "aE", lx, ly);
      lev.A.aW = field(tag, "aW", lx, ly);
      lev.A.aN = field(tag, "aN", lx, ly);
      lev.A.aS = field(tag, "aS", lx, ly);
      lev.A.aNE = field(tag, "aNE", lx, ly);
      lev.A.aNW = field(tag, "aNW", lx, ly);
      lev.A.aSE = field(tag, "aSE", lx, ly);
      lev.A.aSW = field(tag, "aSW", lx, ly);
      lev.A.b = field(tag, "b", lx, ly);
      lev.x = field(tag, "x", lx, ly);
    }
    lev.r = field(tag, "r", lx, ly);
    lev.work = field(tag, "work", lx, ly);
    lev.mask = field(tag, "mask", lx, ly);
    if (!last) {
      lev.P.w00 = field(tag, "P.w00", lx, ly);
      lev.P.w10 = field(tag, "P.w10", lx, ly);
      lev.P.w01 = field(tag, "P.w01", lx, ly);
      lev.P.w11 = field(tag, "P.w11", lx, ly);
      lev.Q.w00 = field(tag, "Q.w00", lx, ly);
      lev.Q.w10 = field(tag, "Q.w10", lx, ly);
      lev.Q.w01 = field(tag, "Q.w01", lx, ly);
      lev.Q.w11 = field(tag, "Q.w11", lx, ly);
      lev.AP = View3D(tag + ".AP", lx, ly, 9);
      lev.AT.aE = field(tag, "AT.aE", lx, ly);
      lev.AT.aW = field(tag, "AT.aW", lx, ly);
      lev.AT.aN = field(tag, "AT.aN", lx, ly);
      lev.AT.aS = field(tag, "AT.aS", lx, ly);
      if (l > 0) {
        lev.AT.aNE = field(tag, "AT.aNE", lx, ly);
        lev.AT.aNW = field(tag, "AT.aNW", lx, ly);
        lev.AT.aSE = field(tag, "AT.aSE", lx, ly);
        lev.AT.aSW = field(tag, "AT.aSW", lx, ly);
      }
    }
    // x-lines step along i (stride(0)), y-lines along j (stride(1)); every field of a level
    // shares r's layout (bind_fine checks the caller's). The width keeps >= 4 work items per
    // thread; any width gives the same bits. Strided lines relaxed in blocks read a packed
    // copy of the coefficients (one more copy of the level's stencil and a scratch field).
    for (int d = 0; d < 2; ++d) {
      const int lines = d == 0 ? ly : lx, length = d == 0 ? lx : ly;
      const int colour_lines = zebra_lines_of_colour(lines, 0);
      const bool strided = lev.r.stride(d) != 1;
      const int widest = strided ? kLineBlockStrided : kLineBlockContiguous;
      const int fit = colour_lines / (4 * ExecSpace().concurrency());
      const int block = options.line_block > 0 ? options.line_block
                                               : std::max(1, std::min(widest, fit));
      lev.line_block[d] = block;
      if (block > 1 && lines > 1) {
        const long e0 = line_pack_entries(colour_lines, block, length);
        const long e1 = line_pack_entries(zebra_lines_of_colour(lines, 1), block, length);
        lev.pack[d] = View2D(tag + (d == 0 ? ".pack_x" : ".pack_y"),
                             l == 0 ? kPackFivePointFields : kPackNinePointFields, e0 + e1);
        lev.pack_colour1[d] = e0;
      }
    }
    lev.partial = View1D(tag + ".partial", lx);
    if (l == 0) lev.partial2 = View1D(tag + ".partial2", lx);
    lev.host_partial = Kokkos::create_mirror_view(lev.partial);
    if (l == 0 && options.krylov) {
      kr_ = field(tag, "krylov.r", lx, ly);
      krhat_ = field(tag, "krylov.rhat", lx, ly);
      kp_ = field(tag, "krylov.p", lx, ly);
      kv_ = field(tag, "krylov.v", lx, ly);
      ks_ = field(tag, "krylov.s", lx, ly);
      kt_ = field(tag, "krylov.t", lx, ly);
      kph_ = field(tag, "krylov.phat", lx, ly);
      ksh_ = field(tag, "krylov.shat", lx, ly);
    }
    levels_.push_back(lev);
    if (last) break;
    lx = lev.cx == 2 ? lx / 2 + 1 : lx;
    ly = lev.cy == 2 ? ly / 2 + 1 : ly;
  }
  plan_serial_cycle();
}

void Multigrid::bind_fine(const Stencil5& A, View2D x) {
  LIFTOFF_REQUIRE(!levels_.empty(), "Multigrid: solve before setup");
  Level& f = levels_[0];
  LIFTOFF_REQUIRE(A.nx == f.nx && A.ny == f.ny && static_cast<int>(A.aP.extent(0)) == f.nx &&
                      static_cast<int>(A.aP.extent(1)) == f.ny,
                  "Multigrid: system is " + std::to_string(A.nx) + " x " + std::to_string(A.ny) +
                      " but the solver was set up for " + std::to_string(f.nx) + " x " +
                      std::to_string(f.ny));
  LIFTOFF_REQUIRE(static_cast<int>(x.extent(0)) == f.nx && static_cast<int>(x.extent(1)) == f.ny,
                  "Multigrid: solution view is " + std::to_string(x.extent(0)) + " x " +
                      std::to_string(x.extent(1)) + ", expected " + std::to_string(f.nx) +
                      " x " + std::to_string(f.ny));
  // The line kernels walk all fields with x's strides.
  const View2D* fields[] = {&A.aP, &A.aE, &A.aW, &A.aN, &A.aS, &A.b, &f.work};
  for (const View2D* v : fields)
    LIFTOFF_REQUIRE(v->stride(0) == x.stride(0) && v->stride(1) == x.stride(1),
                    "Multigrid: the system's fields and the solution must share one layout");
  // Shallow copies of the caller's Views; the corners stay empty (five-point).
  f.A.aP = A.aP;
  f.A.aE = A.aE;
  f.A.aW = A.aW;
  f.A.aN = A.aN;
  f.A.aS = A.aS;
  f.A.b = A.b;
  f.x = x;
}

void Multigrid::prepare_hierarchy() {
  if (!(reuse_coarse_ && hierarchy_built_)) {
    build_hierarchy();
    hierarchy_built_ = true;
    return;
  }
  refresh_level(0);
}

void Multigrid::refresh_level(int l) {
  Level& lev = levels_[l];
  pack_lines(l);
  if (l == 0)
    for_nodes("liftoff::Multigrid::mask", lev.nx, lev.ny, CouplingMask<false>{lev.A, lev.mask});
  else
    for_nodes("liftoff::Multigrid::mask", lev.nx, lev.ny, CouplingMask<true>{lev.A, lev.mask});
}

void Multigrid::build_hierarchy() {
  ProfileRegion region("liftoff::Multigrid::coarse_operators");
  hierarchy_built_ = false;  // set again by prepare_hierarchy (the Krylov path) only
  for (int l = 0; l < levels(); ++l) {
    refresh_level(l);  // level l's operator is complete (the caller's, or built for l - 1 below)
    if (l + 1 < levels()) coarse_operator(l);
  }
}

}  // namespace liftoff
