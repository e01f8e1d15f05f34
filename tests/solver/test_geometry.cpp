// Slider geometry: point recess semantics (rail priority, walls, taper, plane rails, crown,
// camber, twist), rasterisation (equals brute force; areas converge to exact polygon areas),
// spacing kernel.
#include <gtest/gtest.h>

#include <cstring>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"
#include "solver/grid.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

constexpr double mm = 1e-3, um = 1e-6, nm = 1e-9;

Rail polygon(std::vector<Vec2> v, double depth, std::vector<int> walls = {}) {
  Rail r;
  r.type = RailType::Step;
  r.vertices_m = std::move(v);
  r.edge_wall = std::move(walls);
  r.depth_m = depth;
  return r;
}

// Axis-aligned rectangle, counter-clockwise from (x0, y0); flags per side (bottom, right, top,
// left) give the wall index of that side.
Rail rect(double x0, double y0, double x1, double y1, double depth, bool clockwise = false,
          int wb = 0, int wr = 0, int wt = 0, int wl = 0) {
  if (!clockwise) return polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, depth, {wb, wr, wt, wl});
  // Clockwise: (x0,y0) -> (x0,y1) -> (x1,y1) -> (x1,y0): edges left, top, right, bottom.
  return polygon({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}, depth, {wl, wt, wr, wb});
}

Slider plain_slider(double base) {
  Slider s;
  s.length_m = 1.0 * mm;
  s.width_m = 0.8 * mm;
  s.thickness_m = 0.2 * mm;
  s.base_recess_m = base;
  return s;
}

double shoelace(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2& p = v[k];
    const Vec2& q = v[(k + 1) % v.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

double perimeter(const std::vector<Vec2>& v) {
  double p = 0.0;
  for (size_t k = 0; k < v.size(); ++k)
    p += std::hypot(v[(k + 1) % v.size()].x - v[k].x, v[(k + 1) % v.size()].y - v[k].y);
  return p;
}

// ------------------------------------------------------------ crown, camber, twist

void crown_camber_twist_point_values() {
  Slider s = plain_slider(0.0);
  s.crown_m = 20 * nm;
  s.camber_m = 5 * nm;
  s.twist_m = 3 * nm;
  const double L = s.length_m, W = s.width_m, tol = 1e-14 * 30 * nm;
  EXPECT_NEAR(recess_at(s, L / 2, W / 2), -(20 + 5) * nm, tol);  // centre: crown + camber
  EXPECT_NEAR(recess_at(s, L / 2, 0.0), -20 * nm, tol);          // side edge: crown only
  EXPECT_NEAR(recess_at(s, L / 2, W), -20 * nm, tol);
  EXPECT_NEAR(recess_at(s, 0.0, W / 2), -5 * nm, tol);  // leading edge: camber only
  EXPECT_NEAR(recess_at(s, L, W / 2), -5 * nm, tol);
  EXPECT_NEAR(recess_at(s, L, W), -3 * nm,
              tol);  // corners: +twist toward the disk at (L, W), (0, 0)
  EXPECT_NEAR(recess_at(s, 0.0, 0.0), -3 * nm, tol);
  EXPECT_NEAR(recess_at(s, L, 0.0), 3 * nm, tol);
  EXPECT_NEAR(recess_at(s, 0.0, W), 3 * nm, tol);
}

// CV means on a fine grid: for the quadratic f = -(crown + camber + twist terms) the mean of the
// s x s midpoint samples is exactly f(centre) + 4 crown Vx / L^2 + 4 camber Vy / W^2 with
// V = w^2 (s^2 - 1) / (12 s^2) (the samples' variance about the centre; the twist term is
// bilinear and its sample mean is its centre value). The CV mean also differs from the node value
// by at most the second-order Taylor bound (exact for a quadratic):
//   |fx| |dx| + |fy| |dy| + |fxx| (dx^2 + Vx) / 2 + |fyy| (dy^2 + Vy) / 2 + |fxy| |dx dy|.
void crown_camber_twist_cv_means() {
  Slider s = plain_slider(0.0);
  const double c = 20 * nm, k = 5 * nm, t = 3 * nm;
  s.crown_m = c, s.camber_m = k, s.twist_m = t;
  const double L = s.length_m, W = s.width_m;
  GridSpec spec;
  spec.nx = 65, spec.ny = 49;
  const Grid g = make_grid(s, spec);
  const int ns = 4;
  const Clearance cl = build_clearance(s, g, ns);
  auto f = [&](double x, double y) {
    const double xi = x / L, eta = y / W;
    return -(4 * c * xi * (1 - xi) + 4 * k * eta * (1 - eta) + 4 * t * (xi - 0.5) * (eta - 0.5));
  };
  const int nx = g.nx(), ny = g.ny();
  const int is[] = {0, nx / 2, nx - 1}, js[] = {0, ny / 2, ny - 1};
  for (int i : is)
    for (int j : js) {
      const double cx = g.x.cv_centre(i), cy = g.y.cv_centre(j);
      const double wx = g.x.cv_width(i), wy = g.y.cv_width(j);
      const double vx = wx * wx * (ns * ns - 1) / (12.0 * ns * ns);
      const double vy = wy * wy * (ns * ns - 1) / (12.0 * ns * ns);
      const double expected = f(cx, cy) + 4 * c * vx / (L * L) + 4 * k * vy / (W * W);
      const double mean = cl.h_recess_cv(i, j);
      EXPECT_NEAR(mean, expected, 1e-12 * 30 * nm) << "CV (" << i << ", " << j << ")";
      const double xn = g.x.node_m[i], yn = g.y.node_m[j], dx = cx - xn, dy = cy - yn;
      const double xi = xn / L, eta = yn / W;
      const double fx = -(4 * c * (1 - 2 * xi) + 4 * t * (eta - 0.5)) / L;
      const double fy = -(4 * k * (1 - 2 * eta) + 4 * t * (xi - 0.5)) / W;
      const double fxx = 8 * c / (L * L), fyy = 8 * k / (W * W), fxy = 4 * t / (L * W);
      const double bound = std::fabs(fx * dx) + std::fabs(fy * dy) + 0.5 * fxx * (dx * dx + vx) +
                           0.5 * fyy * (dy * dy + vy) + fxy * std::fabs(dx * dy);
      EXPECT_LE(std::fabs(mean - f(xn, yn)), bound * (1 + 1e-9) + 1e-25);
      // ...and the bound is a small discretisation error: edge CVs are half cells whose centres
      // sit a quarter cell inside, so |f'| h / 4 dominates: under 3 % of the crown here.
      EXPECT_LT(bound, 0.03 * c);
    }
  // Centre node: the node value (crown + camber) to within the bound.
  EXPECT_NEAR(cl.h_recess_cv(nx / 2, ny / 2), -(c + k), 1e-3 * c);
}

// ------------------------------------------------------------ rails

void rail_priority_later_wins() {
  for (int orient = 0; orient < 2; ++orient) {
    Slider s = plain_slider(1.0 * um);
    s.rails.push_back(rect(0.2 * mm, 0.2 * mm, 0.6 * mm, 0.6 * mm, 0.1 * um, orient == 1));
    s.rails.push_back(rect(0.4 * mm, 0.3 * mm, 0.8 * mm, 0.5 * mm, 0.3 * um, orient == 0));
    const double tol = 1e-20;
    EXPECT_NEAR(recess_at(s, 0.5 * mm, 0.4 * mm), 0.3 * um, tol);  // both: the later rail
    EXPECT_NEAR(recess_at(s, 0.3 * mm, 0.3 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.7 * mm, 0.4 * mm), 0.3 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.9 * mm, 0.1 * mm), 1.0 * um, tol);  // no rail: base
    // Boundaries are included: vertical edge, horizontal top and bottom edges, a corner.
    EXPECT_NEAR(recess_at(s, 0.6 * mm, 0.25 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.4 * mm, 0.4 * mm), 0.3 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.3 * mm, 0.6 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.3 * mm, 0.2 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.8 * mm, 0.5 * mm), 0.3 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.2 * mm, 0.2 * mm), 0.1 * um, tol);
    // Swapping the order swaps the winner.
    std::swap(s.rails[0], s.rails[1]);
    EXPECT_NEAR(recess_at(s, 0.5 * mm, 0.4 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.7 * mm, 0.4 * mm), 0.3 * um, tol);
  }
}

void plane_rails() {
  Slider s = plain_slider(2.0 * um);
  Rail tri = polygon({{0.2 * mm, 0.2 * mm}, {0.6 * mm, 0.2 * mm}, {0.4 * mm, 0.6 * mm}}, 0.0);
  tri.type = RailType::Plane;
  tri.plane_depth_m = {0.1 * um, 0.3 * um, 0.5 * um};
  s.rails.push_back(tri);
  // A clockwise quadrilateral plane rail: depth rises with x only.
  Rail quad = polygon(
      {{0.7 * mm, 0.1 * mm}, {0.7 * mm, 0.5 * mm}, {0.9 * mm, 0.5 * mm}, {0.9 * mm, 0.1 * mm}},
      0.0);
  quad.type = RailType::Plane;
  quad.plane_depth_m = {0.0, 0.0, 0.4 * um};
  s.rails.push_back(quad);
  const double tol = 1e-12 * um;
  // Barycentric interpolation of the vertex depths (independent of the plane fit).
  auto bary = [&](double x, double y) {
    const Vec2 a = tri.vertices_m[0], b = tri.vertices_m[1], c = tri.vertices_m[2];
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const double l1 = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
    const double l2 = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
    return (1 - l1 - l2) * 0.1 * um + l1 * 0.3 * um + l2 * 0.5 * um;
  };
  EXPECT_NEAR(recess_at(s, 0.2 * mm, 0.2 * mm), 0.1 * um, tol);
  EXPECT_NEAR(recess_at(s, 0.6 * mm, 0.2 * mm), 0.3 * um, tol);
  EXPECT_NEAR(recess_at(s, 0.4 * mm, 0.6 * mm), 0.5 * um, tol);
  EXPECT_NEAR(recess_at(s, 0.4 * mm, (0.2 + 0.2 + 0.6) / 3 * mm), 0.3 * um, tol);  // centroid
  for (auto [x, y] : {std::pair{0.35 * mm, 0.3 * mm}, {0.45 * mm, 0.25 * mm}, {0.4 * mm, 0.5 * mm}})
    EXPECT_NEAR(recess_at(s, x, y), bary(x, y), tol);
  EXPECT_NEAR(recess_at(s, 0.25 * mm, 0.5 * mm), 2.0 * um, tol);  // outside: base
  EXPECT_NEAR(recess_at(s, 0.8 * mm, 0.3 * mm), 0.2 * um, tol);
  EXPECT_NEAR(recess_at(s, 0.9 * mm, 0.15 * mm), 0.4 * um, tol);
}

// Right and top sides flagged with wall 1: 0 -> 0.3 um over 2 um, -> 0.8 um at 5 um.
void wall_profile_values() {
  for (int orient = 0; orient < 2; ++orient) {
    Slider s = plain_slider(1.0 * um);
    s.walls.push_back({{0.0, 2 * um, 5 * um}, {0.0, 0.3 * um, 0.8 * um}});
    s.rails.push_back(rect(0.3 * mm, 0.2 * mm, 0.6 * mm, 0.5 * mm, 0.0, orient == 1, 0, 1, 1, 0));
    const double tol = 1e-9 * um;
    const double xr = 0.6 * mm, yt = 0.5 * mm;
    EXPECT_NEAR(recess_at(s, xr + 1 * um, 0.35 * mm), 0.15 * um, tol);
    EXPECT_NEAR(recess_at(s, xr + 3.5 * um, 0.35 * mm), 0.55 * um, tol);
    EXPECT_NEAR(recess_at(s, xr + 6 * um, 0.35 * mm), 1.0 * um, tol);  // beyond the band
    EXPECT_NEAR(recess_at(s, 0.45 * mm, yt + 2 * um), 0.3 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.45 * mm, 0.2 * mm - 1 * um), 1.0 * um, tol);  // sharp side
    EXPECT_NEAR(recess_at(s, 0.45 * mm, 0.35 * mm), 0.0, tol);               // rail top
    // Convex corner between two flagged sides: rounded, distance to the vertex.
    const double r = 3 * um, d = r / std::sqrt(2.0);
    EXPECT_NEAR(recess_at(s, xr + d, yt + d), 0.3 * um + 0.5 * um / 3, tol);
    // Corner between a flagged and a sharp side: square end of the band.
    EXPECT_NEAR(recess_at(s, xr + 1 * um, 0.2 * mm - 1 * um), 1.0 * um, tol);
    EXPECT_NEAR(recess_at(s, xr + 1 * um, 0.2 * mm), 0.15 * um, tol);

    // Underneath: an earlier rail at 0.1 um keeps the band's value at most 0.1 um; a later rail
    // covers the band completely.
    Slider u = s;
    u.rails.insert(u.rails.begin(), rect(0.55 * mm, 0.25 * mm, 0.7 * mm, 0.3 * mm, 0.1 * um));
    u.rails.push_back(rect(0.6 * mm, 0.4 * mm, 0.7 * mm, 0.45 * mm, 0.05 * um));
    EXPECT_NEAR(recess_at(u, xr + 3.5 * um, 0.27 * mm), 0.1 * um, tol);    // min(0.55, 0.1)
    EXPECT_NEAR(recess_at(u, xr + 0.5 * um, 0.27 * mm), 0.075 * um, tol);  // min(0.075, 0.1)
    EXPECT_NEAR(recess_at(u, xr + 3.5 * um, 0.42 * mm), 0.05 * um, tol);   // later rail
    EXPECT_NEAR(recess_at(u, xr + 3.5 * um, 0.35 * mm), 0.55 * um, tol);   // untouched

    // A step rail deeper than the base recess has no walls.
    Slider deep = s;
    deep.rails[0].depth_m = 2.0 * um;
    EXPECT_NEAR(recess_at(deep, xr + 1 * um, 0.35 * mm), 1.0 * um, tol);
  }
}

// A flagged edge meeting sharp (unflagged) edges at 45 degrees: the band ends on the sharp
// neighbour's line, not on the perpendicular at the vertex (CML Air mitres each band end against
// the neighbour's offset line, at distance 0 for a sharp edge), so no wall profile leaks past a
// sharp edge. Chamfer (0.6, 0.2) -> (0.7, 0.3) flagged; the bottom (y = 0.2 mm) and the right
// side (x = 0.7 mm) are sharp.
void wall_band_ends_on_sharp_neighbours() {
  for (int orient = 0; orient < 2; ++orient) {
    Slider s = plain_slider(1.0 * um);
    s.walls.push_back({{0.0, 2 * um, 5 * um}, {0.0, 0.3 * um, 0.8 * um}});
    std::vector<Vec2> v = {{0.3 * mm, 0.2 * mm}, {0.6 * mm, 0.2 * mm}, {0.7 * mm, 0.3 * mm},
                           {0.7 * mm, 0.5 * mm}, {0.3 * mm, 0.5 * mm}};
    std::vector<int> w = {0, 1, 0, 0, 0};
    if (orient == 1) {  // the same polygon clockwise: edge k runs from vertex k to k + 1
      std::reverse(v.begin(), v.end());
      w = {0, 0, 1, 0, 0};
    }
    s.rails.push_back(polygon(v, 0.0, w));
    const double tol = 1e-9 * um, q = 1.0 / std::sqrt(2.0);
    const Vec2 a{0.6 * mm, 0.2 * mm}, b{0.7 * mm, 0.3 * mm};
    const Vec2 u{q, q}, n{q, -q};  // along the chamfer, outward normal
    auto at = [&](const Vec2& o, double t, double d) {
      return recess_at(s, o.x + t * u.x + d * n.x, o.y + t * u.y + d * n.y);
    };
    EXPECT_NEAR(at(a, 20 * um, 1 * um), 0.15 * um, tol);  // mid-band
    EXPECT_NEAR(at(b, -3 * um, 1 * um), 0.15 * um, tol);  // inside x = 0.7 mm: in the band
    EXPECT_NEAR(at(b, -1 * um, 2 * um), 1.0 * um, tol);   // beyond x = 0.7 mm: base recess
    EXPECT_NEAR(at(a, 3 * um, 1 * um), 0.15 * um, tol);   // above y = 0.2 mm: in the band
    EXPECT_NEAR(at(a, 1 * um, 2 * um), 1.0 * um, tol);    // below y = 0.2 mm: base recess
  }
}

// A wall starting inside the polygon: -2 um (rail depth 0) -> 0 (0.2 um) -> 3 um (0.6 um).
void wall_profile_inside_band() {
  for (int orient = 0; orient < 2; ++orient) {
    Slider s = plain_slider(1.0 * um);
    s.walls.push_back({{-2 * um, 0.0, 3 * um}, {0.0, 0.2 * um, 0.6 * um}});
    s.rails.push_back(rect(0.3 * mm, 0.2 * mm, 0.6 * mm, 0.5 * mm, 0.0, orient == 1, 1, 1, 1, 1));
    const double tol = 1e-9 * um;
    EXPECT_NEAR(recess_at(s, 0.6 * mm - 1 * um, 0.35 * mm), 0.1 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.3 * mm + 0.5 * um, 0.35 * mm), 0.15 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.45 * mm, 0.35 * mm), 0.0, tol);
    EXPECT_NEAR(recess_at(s, 0.6 * mm + 1.5 * um, 0.35 * mm), 0.4 * um, tol);
    EXPECT_NEAR(recess_at(s, 0.45 * mm, 0.2 * mm - 1.5 * um), 0.4 * um, tol);
    // Near a corner inside, the nearer side sets the value: 0.5 um from the right side.
    EXPECT_NEAR(recess_at(s, 0.6 * mm - 0.5 * um, 0.5 * mm - 1.5 * um), 0.15 * um, tol);
  }
}

void taper() {
  Slider s = plain_slider(0.2 * um);
  s.taper_length_m = 100 * um;
  s.taper_angle_rad = 0.01;  // 1 um deep at the leading edge
  const double tol = 1e-9 * um, y = 0.4 * mm;
  EXPECT_NEAR(recess_at(s, 0.0, y), 1.0 * um, tol);
  EXPECT_NEAR(recess_at(s, 50 * um, y), 0.5 * um, tol);
  EXPECT_NEAR(recess_at(s, 90 * um, y), 0.2 * um, tol);  // the deeper of taper and base
  EXPECT_NEAR(recess_at(s, 150 * um, y), 0.2 * um, tol);
  s.rails.push_back(rect(0.0, 0.1 * mm, 0.5 * mm, 0.7 * mm, 0.0));
  EXPECT_NEAR(recess_at(s, 90 * um, y), 0.1 * um, tol);  // the taper cuts into the rail
  EXPECT_NEAR(recess_at(s, 120 * um, y), 0.0, tol);
}

void bad_geometry_throws() {
  Slider s = plain_slider(1.0 * um);
  s.rails.push_back(polygon({{0, 0}, {1e-4, 0}}, 0.0));
  EXPECT_THROW(recess_at(s, 0, 0), InputError);
  s.rails[0] = polygon({{0, 0}, {1e-4, 0}, {2e-4, 1e-4}}, 0.0, {0, 2, 0});
  EXPECT_THROW(recess_at(s, 0, 0), InputError);  // wall 2 of 0
  Rail p = polygon({{0, 0}, {1e-4, 1e-4}, {2e-4, 2e-4}, {0, 2e-4}}, 0.0);
  p.type = RailType::Plane;
  s.rails[0] = p;
  EXPECT_THROW(recess_at(s, 0, 0), InputError);  // colinear plane vertices
  s.rails.clear();
  s.walls.push_back({{0.0, 0.0}, {0.0, 1e-7}});
  EXPECT_THROW(recess_at(s, 0, 0), InputError);  // distances not increasing
  s.walls.clear();
  EXPECT_THROW(build_clearance(s, make_grid(s, GridSpec{}), 0), InputError);
}

// ------------------------------------------------------------ rasterisation

Slider busy_slider() {
  Slider s = plain_slider(1.5 * um);
  s.walls.push_back({{0.0, 3 * um, 8 * um}, {0.0, 0.4 * um, 1.5 * um}});
  s.walls.push_back({{-2 * um, 0.0, 4 * um}, {0.1 * um, 0.2 * um, 0.3 * um}});
  s.rails.push_back(polygon({{0.05 * mm, 0.05 * mm},
                             {0.9 * mm, 0.1 * mm},
                             {0.8 * mm, 0.7 * mm},
                             {0.4 * mm, 0.75 * mm},
                             {0.5 * mm, 0.4 * mm},
                             {0.1 * mm, 0.6 * mm}},
                            0.1 * um, {1, 1, 1, 0, 1, 1}));
  s.rails.push_back(rect(0.3 * mm, 0.2 * mm, 0.6 * mm, 0.35 * mm, 0.0, true, 2, 2, 2, 0));
  Rail pl = polygon({{0.6 * mm, 0.45 * mm}, {0.85 * mm, 0.5 * mm}, {0.7 * mm, 0.65 * mm}}, 0.0);
  pl.type = RailType::Plane;
  pl.plane_depth_m = {0.05 * um, 0.6 * um, 0.2 * um};
  s.rails.push_back(pl);
  s.taper_length_m = 60 * um;
  s.taper_angle_rad = 0.02;
  s.crown_m = 15 * nm;
  s.camber_m = 4 * nm;
  s.twist_m = -2 * nm;
  return s;
}

// Every CV and face mean against a brute-force average of recess_at over the same samples.
void expect_raster_equals_brute_force(const Slider& s, const Grid& g, int ns) {
  const Clearance c = build_clearance(s, g, ns, /*face_extremes=*/true);
  // without being asked for, the face extremes are not built (and the means are the same)
  const Clearance plain = build_clearance(s, g, ns);
  EXPECT_EQ(plain.xface_lo_m.data(), nullptr);
  EXPECT_EQ(plain.yface_hi_m.data(), nullptr);
  {
    auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), c.recess_xface);
    auto b = Kokkos::create_mirror_view_and_copy(HostSpace(), plain.recess_xface);
    for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a.data()[k], b.data()[k]) << k;
  }
  const int nx = g.nx(), ny = g.ny();
  auto sample = [&](const Grid1D& d, int i, int k) {
    return d.face_m[i] + (k + 0.5) * (d.face_m[i + 1] - d.face_m[i]) / ns;
  };
  const double tol = 1e-12 * 2 * um;
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double sum = 0.0;
      for (int l = 0; l < ns; ++l)
        for (int k = 0; k < ns; ++k) sum += recess_at(s, sample(g.x, i, k), sample(g.y, j, l));
      EXPECT_NEAR(c.h_recess_cv(i, j), sum / (ns * ns), tol) << "CV " << i << ", " << j;
      lo = std::min(lo, c.h_recess_cv(i, j));
      hi = std::max(hi, c.h_recess_cv(i, j));
    }
  EXPECT_GT(hi - lo, 1.0 * um);  // the slider really has structure on this grid
  // face extremes about the face mean (CML's face rule): shallowest and deepest sample
  auto xlo = Kokkos::create_mirror_view_and_copy(HostSpace(), c.xface_lo_m);
  auto xhi = Kokkos::create_mirror_view_and_copy(HostSpace(), c.xface_hi_m);
  auto ylo = Kokkos::create_mirror_view_and_copy(HostSpace(), c.yface_lo_m);
  auto yhi = Kokkos::create_mirror_view_and_copy(HostSpace(), c.yface_hi_m);
  int spread_x = 0, spread_y = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double sum = 0.0, mn = 1e300, mx = -1e300;
      for (int l = 0; l < ns; ++l) {
        const double r = recess_at(s, g.x.face_m[i], sample(g.y, j, l));
        sum += r, mn = std::min(mn, r), mx = std::max(mx, r);
      }
      EXPECT_NEAR(c.h_recess_xface(i, j), sum / ns, tol) << "x-face " << i << ", " << j;
      EXPECT_NEAR(c.h_recess_xface(i, j) + xlo(i, j), mn, tol) << "x-face " << i << ", " << j;
      EXPECT_NEAR(c.h_recess_xface(i, j) + xhi(i, j), mx, tol) << "x-face " << i << ", " << j;
      EXPECT_LE(xlo(i, j), 0.0);
      EXPECT_GE(xhi(i, j), 0.0);
      spread_x += mx - mn > 0.1 * um;
    }
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double sum = 0.0, mn = 1e300, mx = -1e300;
      for (int k = 0; k < ns; ++k) {
        const double r = recess_at(s, sample(g.x, i, k), g.y.face_m[j]);
        sum += r, mn = std::min(mn, r), mx = std::max(mx, r);
      }
      EXPECT_NEAR(c.h_recess_yface(i, j), sum / ns, tol) << "y-face " << i << ", " << j;
      EXPECT_NEAR(c.h_recess_yface(i, j) + ylo(i, j), mn, tol) << "y-face " << i << ", " << j;
      EXPECT_NEAR(c.h_recess_yface(i, j) + yhi(i, j), mx, tol) << "y-face " << i << ", " << j;
      EXPECT_LE(ylo(i, j), 0.0);
      EXPECT_GE(yhi(i, j), 0.0);
      spread_y += mx - mn > 0.1 * um;
    }
  if (ns > 1) {  // some faces cross a step (with one sample a face has no spread)
    EXPECT_GT(spread_x, 0);
    EXPECT_GT(spread_y, 0);
  }
  // Painted areas partition the slider.
  double total = 0.0;
  for (double a : c.painted_area_m2) total += a;
  EXPECT_NEAR(total, s.length_m * s.width_m, 1e-12 * s.length_m * s.width_m);
}

void raster_equals_brute_force() {
  const Slider s = busy_slider();
  GridSpec spec;
  spec.nx = 23;
  spec.ny = 19;
  spec.x_sections = {{0.2 * mm, 8, 0.8}, {1.0 * mm, 22, 1.1}};
  spec.y_sections = {{0.5 * mm, 12, 1.0}, {0.8 * mm, 18, 0.9}};
  expect_raster_equals_brute_force(s, make_grid(s, spec), 3);
}

// A polygon of perimeter P with n edges crosses at most P (1/dx + 1/dy) + n boxes of a dx x dy
// lattice, so classifying whole boxes errs by at most P (dx + dy) + n dx dy in area.
double lattice_bound(const std::vector<Vec2>& v, double dx, double dy) {
  return perimeter(v) * (dx + dy) + v.size() * dx * dy;
}

// Rasterised areas converge to the shoelace areas at first order. Counted: control volumes whose
// mean recess equals the rail's level (wholly inside the rail). The deficit is the band of cells
// cut by the boundary, so it shrinks like perimeter x cell size.
void rail_areas_converge() {
  Slider s = plain_slider(2.0 * um);
  std::vector<std::vector<Vec2>> polys = {
      {{0.1 * mm, 0.1 * mm}, {0.4 * mm, 0.15 * mm}, {0.2 * mm, 0.45 * mm}},  // CCW
      {{0.5 * mm, 0.1 * mm},
       {0.55 * mm, 0.5 * mm},
       {0.9 * mm, 0.45 * mm},
       {0.85 * mm, 0.05 * mm}},  // CW
      {{0.15 * mm, 0.55 * mm},
       {0.45 * mm, 0.6 * mm},
       {0.3 * mm, 0.65 * mm},
       {0.45 * mm, 0.75 * mm},
       {0.12 * mm, 0.72 * mm}}};  // non-convex
  const double depth[] = {0.0, 0.2 * um, 0.5 * um};
  ASSERT_GT(shoelace(polys[0]), 0.0);
  ASSERT_LT(shoelace(polys[1]), 0.0);
  for (int k = 0; k < 3; ++k) s.rails.push_back(polygon(polys[k], depth[k]));
  const int sizes[] = {41, 81, 161};
  double err[3][3], h[3];
  for (int m = 0; m < 3; ++m) {
    GridSpec spec;
    spec.nx = sizes[m];
    spec.ny = sizes[m];
    const Grid g = make_grid(s, spec);
    const int ns = 4;
    const Clearance c = build_clearance(s, g, ns);
    const double dx = s.length_m / (sizes[m] - 1), dy = s.width_m / (sizes[m] - 1);
    h[m] = std::hypot(dx, dy);
    for (int k = 0; k < 3; ++k) {
      double area = 0.0;
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i)
          if (std::fabs(c.h_recess_cv(i, j) - depth[k]) <= 1e-9 * s.base_recess_m)
            area += g.x.cv_width(i) * g.y.cv_width(j);
      const double exact = std::fabs(shoelace(polys[k]));
      err[k][m] = std::fabs(area - exact);
      EXPECT_LE(err[k][m], lattice_bound(polys[k], dx, dy)) << "rail " << k << " grid " << sizes[m];
      // The sampled (painted) area classifies sample boxes instead of cells.
      EXPECT_LE(std::fabs(c.painted_area_m2[k + 1] - exact),
                lattice_bound(polys[k], dx / ns, dy / ns));
    }
  }
  for (int k = 0; k < 3; ++k) {
    // Least-squares slope of log(error) against log(h).
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int m = 0; m < 3; ++m) {
      const double lx = std::log(h[m]), ly = std::log(err[k][m]);
      sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    const double order = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
    std::printf("rail %d: area errors %.3e %.3e %.3e m^2, observed order %.2f\n", k, err[k][0],
                err[k][1], err[k][2], order);
    EXPECT_GE(order, 0.9) << "rail " << k << " errors " << err[k][0] << " " << err[k][1] << " "
                          << err[k][2];
    EXPECT_LT(err[k][2], err[k][0]);
  }
}

// ------------------------------------------------------------ spacing and levels

void spacing_kernel_matches_host_formula() {
  const Slider s = busy_slider();
  GridSpec spec;
  spec.nx = 33;
  spec.ny = 25;
  spec.x_sections = {{0.3 * mm, 10, 0.9}, {1.0 * mm, 32, 1.05}};
  const Grid g = make_grid(s, spec);
  const Clearance c = build_clearance(s, g, 2);
  Attitude a;
  a.fly_height_m = 12 * nm;
  a.pitch_rad = 150e-6;
  a.roll_rad = -20e-6;
  const int nx = g.nx(), ny = g.ny();
  View2D h_cv("h_cv", nx, ny), h_xf("h_xf", nx + 1, ny), h_yf("h_yf", nx, ny + 1);
  compute_spacing(c, a, h_cv, h_xf, h_yf);
  auto m_cv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h_cv);
  auto m_xf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h_xf);
  auto m_yf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h_yf);
  const double L = s.length_m, W = s.width_m;
  auto plane = [&](double x, double y) {
    return a.fly_height_m + a.pitch_rad * (L - x) - a.roll_rad * (y - W / 2);
  };
  const double tol = 1e-13 * 200 * nm;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(m_cv(i, j), plane(g.x.cv_centre(i), g.y.cv_centre(j)) + c.h_recess_cv(i, j), tol);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i)
      EXPECT_NEAR(m_xf(i, j), plane(g.x.face_m[i], g.y.cv_centre(j)) + c.h_recess_xface(i, j), tol);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(m_yf(i, j), plane(g.x.cv_centre(i), g.y.face_m[j]) + c.h_recess_yface(i, j), tol);
  // The nominal fly height is the plane at the trailing-edge centre: an x-face at x = L.
  EXPECT_NEAR(plane(L, W / 2), a.fly_height_m, 1e-24);
  // compute_spacing_cv (the take-off's history level) gives compute_spacing's h_cv, bit for bit
  View2D h_cv2("h_cv2", nx, ny);
  Kokkos::deep_copy(h_cv2, -1.0);
  compute_spacing_cv(c, a, h_cv2);
  auto m_cv2 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h_cv2);
  int differ = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) differ += m_cv2(i, j) != m_cv(i, j);
  EXPECT_EQ(differ, 0);
  // compute_spacing_checked: the same fields, and the count of entries that are not positive
  // (none here; with the slider lowered into the disk, as many as a host count finds)
  View2D c_cv("c_cv", nx, ny), c_xf("c_xf", nx + 1, ny), c_yf("c_yf", nx, ny + 1);
  EXPECT_EQ(compute_spacing_checked(c, a, c_cv, c_xf, c_yf), 0);
  auto same = [](const View2D& u, const View2D& v) {
    auto hu = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), u);
    auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return std::memcmp(hu.data(), hv.data(), sizeof(double) * hu.size()) == 0;
  };
  EXPECT_TRUE(same(c_cv, h_cv) && same(c_xf, h_xf) && same(c_yf, h_yf));
  double least = 1e300;  // the least spacing of the three fields at a
  for (const View2D& v : {h_cv, h_xf, h_yf}) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    for (size_t k = 0; k < h.size(); ++k) least = std::min(least, h.data()[k]);
  }
  Attitude deep = a;  // lowered 20 nm past the disk at the least spacing
  deep.fly_height_m = a.fly_height_m - least - 20 * nm;
  const int counted = compute_spacing_checked(c, deep, c_cv, c_xf, c_yf);
  int host_count = 0;
  for (const View2D& v : {c_cv, c_xf, c_yf}) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    for (size_t k = 0; k < h.size(); ++k) host_count += !(h.data()[k] > 0.0);
  }
  EXPECT_GT(host_count, 0);
  EXPECT_EQ(counted, host_count);
}

void recess_levels_group_rails() {
  Slider s = plain_slider(1.0 * um);
  s.rails.push_back(rect(0.1 * mm, 0.1 * mm, 0.3 * mm, 0.3 * mm, 0.2 * um));
  s.rails.push_back(rect(0.5 * mm, 0.1 * mm, 0.7 * mm, 0.3 * mm, 0.0));
  s.rails.push_back(rect(0.5 * mm, 0.5 * mm, 0.9 * mm, 0.7 * mm, 0.2 * um));
  s.rails.push_back(rect(0.6 * mm, 0.55 * mm, 0.7 * mm, 0.65 * mm, 0.0));  // paints over rail 3
  GridSpec spec;
  spec.nx = 81, spec.ny = 65;  // cells 12.5 um: rectangle sides on sample lines are not needed
  const Clearance c = build_clearance(s, make_grid(s, spec), 4);
  const std::vector<RecessLevel> lv = recess_levels(c);
  ASSERT_EQ(lv.size(), 3u);
  const double a1 = 0.04 * mm * mm, a4 = 0.01 * mm * mm, a3 = 0.08 * mm * mm - a4;
  // Sampled areas: classifying 12.5/4 um square sample boxes (see lattice_bound).
  const double dx = 12.5 * um / 4, dy = 12.5 * um / 4;
  auto bound = [&](double p, int n) { return p * (dx + dy) + n * dx * dy; };
  EXPECT_NEAR(lv[0].depth_m, 0.0, 1e-20);
  EXPECT_NEAR(lv[0].area_m2, a4 + a1, bound(0.8 * mm + 0.4 * mm, 8));
  EXPECT_EQ(lv[0].rails, 2);
  EXPECT_NEAR(lv[1].depth_m, 0.2 * um, 1e-20);
  EXPECT_NEAR(lv[1].area_m2, a1 + a3, bound(0.8 * mm + 1.2 * mm + 0.4 * mm, 12));
  EXPECT_EQ(lv[1].rails, 2);
  EXPECT_TRUE(lv[2].base);
  EXPECT_NEAR(lv[0].area_m2 + lv[1].area_m2 + lv[2].area_m2, s.length_m * s.width_m,
              1e-12 * s.length_m * s.width_m);
}

// ------------------------------------------------------------ the pico sample

#ifndef LIFTOFF_HAVE_CML_READER
#define LIFTOFF_HAVE_CML_READER 0
#endif

// Union of polygons, exactly: along x the length of the union's cross-section is linear between
// event abscissae (vertices and pairwise edge intersections), so the midpoint rule on each slab
// is exact. Independent of the rasteriser (vertical cuts instead of horizontal scanlines).
double union_area(const std::vector<std::vector<Vec2>>& polys) {
  std::vector<double> ev;
  std::vector<std::array<double, 4>> edges;
  for (const auto& p : polys)
    for (size_t k = 0; k < p.size(); ++k) {
      const Vec2 a = p[k], b = p[(k + 1) % p.size()];
      ev.push_back(a.x);
      edges.push_back({a.x, a.y, b.x, b.y});
    }
  for (size_t i = 0; i < edges.size(); ++i)
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const auto &e = edges[i], &f = edges[j];
      const double rx = e[2] - e[0], ry = e[3] - e[1], sx = f[2] - f[0], sy = f[3] - f[1];
      const double den = rx * sy - ry * sx;
      if (den == 0.0) continue;
      const double t = ((f[0] - e[0]) * sy - (f[1] - e[1]) * sx) / den;
      const double u = ((f[0] - e[0]) * ry - (f[1] - e[1]) * rx) / den;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) ev.push_back(e[0] + t * rx);
    }
  std::sort(ev.begin(), ev.end());
  double area = 0.0;
  for (size_t k = 0; k + 1 < ev.size(); ++k) {
    const double x = 0.5 * (ev[k] + ev[k + 1]), dx = ev[k + 1] - ev[k];
    if (!(dx > 0)) continue;
    std::vector<std::pair<double, double>> iv;
    for (const auto& p : polys) {
      std::vector<double> cr;
      for (size_t q = 0; q < p.size(); ++q) {
        const Vec2 a = p[q], b = p[(q + 1) % p.size()];
        if ((a.x <= x) != (b.x <= x)) cr.push_back(a.y + (x - a.x) * (b.y - a.y) / (b.x - a.x));
      }
      std::sort(cr.begin(), cr.end());
      for (size_t c = 0; c + 1 < cr.size(); c += 2) iv.push_back({cr[c], cr[c + 1]});
    }
    std::sort(iv.begin(), iv.end());
    double len = 0.0, lo = -1e300, hi = -1e300;
    for (auto [a, b] : iv) {
      if (a > hi) {
        if (hi > lo) len += hi - lo;
        lo = a, hi = b;
      } else {
        hi = std::max(hi, b);
      }
    }
    if (hi > lo) len += hi - lo;
    area += len * dx;
  }
  return area;
}

void pico_sample_areas() {
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/pico/rail.dat");
#if LIFTOFF_HAVE_CML_READER
  Slider s;
  read_cml_rail(rail, s);
  ASSERT_EQ(s.rails.size(), 8u);
  GridSpec spec;
  spec.nx = 257, spec.ny = 257;
  const int ns = 4;
  const Clearance c = build_clearance(s, make_grid(s, spec), ns);
  const double dx = s.length_m / 256 / ns, dy = s.width_m / 256 / ns;
  // Rail 8 is painted last: its area is its shoelace area.
  const auto& v8 = s.rails[7].vertices_m;
  EXPECT_NEAR(c.painted_area_m2[8], std::fabs(shoelace(v8)), lattice_bound(v8, dx, dy));
  // Base recess: the slider minus the union of all rails.
  std::vector<std::vector<Vec2>> polys;
  double bound = 0.0;
  for (const Rail& r : s.rails) {
    polys.push_back(r.vertices_m);
    bound += lattice_bound(r.vertices_m, dx, dy);
  }
  const double base_exact = s.length_m * s.width_m - union_area(polys);
  EXPECT_GT(base_exact, 0.1 * s.length_m * s.width_m);
  EXPECT_NEAR(c.painted_area_m2[0], base_exact, bound);
  // The level summary holds the base recess at 1.6 um with the same area.
  bool found = false;
  for (const RecessLevel& l : recess_levels(c))
    if (l.base) {
      found = true;
      EXPECT_NEAR(l.depth_m, 1.6 * um, 1e-15);
      EXPECT_NEAR(l.area_m2, c.painted_area_m2[0], 1e-9 * l.area_m2);
    }
  EXPECT_TRUE(found);
  // The real geometry (walls with rounded corners, overlapping rails) against brute force.
  GridSpec small;
  small.nx = 29, small.ny = 23;
  expect_raster_equals_brute_force(s, make_grid(s, small), 2);
#else
  (void)rail;
  GTEST_SKIP() << "the CML rail.dat reader (solver/cml_reader.cpp) is not built yet";
#endif
}

}  // namespace

TEST(Geometry, CrownCamberTwistPointValues) { crown_camber_twist_point_values(); }
TEST(Geometry, CrownCamberTwistCvMeans) { crown_camber_twist_cv_means(); }
TEST(Geometry, RailPriorityLaterWins) { rail_priority_later_wins(); }
TEST(Geometry, PlaneRails) { plane_rails(); }
TEST(Geometry, WallProfileValues) { wall_profile_values(); }
TEST(Geometry, WallProfileInsideBand) { wall_profile_inside_band(); }
TEST(Geometry, WallBandEndsOnSharpNeighbours) { wall_band_ends_on_sharp_neighbours(); }
TEST(Geometry, Taper) { taper(); }
TEST(Geometry, BadGeometryThrows) { bad_geometry_throws(); }
TEST(Geometry, RasterEqualsBruteForce) { raster_equals_brute_force(); }
TEST(Geometry, RailAreasConvergeFirstOrder) { rail_areas_converge(); }
TEST(Geometry, SpacingKernelMatchesHostFormula) { spacing_kernel_matches_host_formula(); }
TEST(Geometry, RecessLevelsGroupRails) { recess_levels_group_rails(); }
TEST(Geometry, PicoSampleAreas) { pico_sample_areas(); }

}  // namespace liftoff
