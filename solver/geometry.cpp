// Slider geometry to clearance: point recess (CML rail.dat semantics, docs/geometry.md), fast
// scanline rasterisation of control-volume and face averages, the recess-level summary.
#include "solver/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "kernels/spacing.hpp"
#include "solver/error.hpp"

namespace liftoff {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string rail_field(const Slider& s, size_t k) {
  std::string f = "rail " + std::to_string(k + 1);
  if (!s.rails[k].name.empty()) f += " ('" + s.rails[k].name + "')";
  return f;
}

}  // namespace

// ------------------------------------------------------------------ preparation

void SliderShape::RowScratch::reserve(int n_points, int max_vertices) {
  if (static_cast<int>(crossings.size()) < max_vertices + 2) crossings.resize(max_vertices + 2);
  if (static_cast<int>(owner.size()) < n_points) {
    owner.resize(n_points);
    in_s.resize(n_points);
    in_v.resize(n_points);
  }
}

SliderShape::SliderShape(const Slider& s) : slider_(s) {
  const std::string file = "";
  if (!(s.length_m > 0.0) || !std::isfinite(s.length_m))
    throw InputError(file, 0, "slider length", "must be positive, got " + num(s.length_m));
  if (!(s.width_m > 0.0) || !std::isfinite(s.width_m))
    throw InputError(file, 0, "slider width", "must be positive, got " + num(s.width_m));
  for (double v :
       {s.base_recess_m, s.taper_length_m, s.taper_angle_rad, s.crown_m, s.camber_m, s.twist_m})
    if (!std::isfinite(v))
      throw InputError(file, 0, "slider geometry",
                       "base recess, taper, crown, camber and twist "
                       "must be finite");
  if (s.taper_length_m < 0.0)
    throw InputError(file, 0, "taper length", "must be >= 0, got " + num(s.taper_length_m));

  for (size_t w = 0; w < s.walls.size(); ++w) {
    const WallProfile& wp = s.walls[w];
    const std::string f = "wall profile " + std::to_string(w + 1);
    if (wp.distance_m.size() != wp.depth_m.size() || wp.distance_m.empty())
      throw InputError(file, 0, f,
                       "needs as many distances as depths, at least one (got " +
                           std::to_string(wp.distance_m.size()) + " and " +
                           std::to_string(wp.depth_m.size()) + ")");
    for (size_t k = 0; k < wp.distance_m.size(); ++k) {
      if (!std::isfinite(wp.distance_m[k]) || !std::isfinite(wp.depth_m[k]))
        throw InputError(file, 0, f, "point " + std::to_string(k + 1) + " is not finite");
      if (k > 0 && !(wp.distance_m[k] > wp.distance_m[k - 1]))
        throw InputError(file, 0, f,
                         "distances must increase strictly: " + num(wp.distance_m[k]) + " after " +
                             num(wp.distance_m[k - 1]));
    }
  }

  rails_.resize(s.rails.size());
  for (size_t k = 0; k < s.rails.size(); ++k) {
    const Rail& r = s.rails[k];
    const std::string f = rail_field(s, k);
    const int nv = static_cast<int>(r.vertices_m.size());
    if (nv < 3)
      throw InputError(file, 0, f, "needs at least 3 vertices, got " + std::to_string(nv));
    if (!r.edge_wall.empty() && static_cast<int>(r.edge_wall.size()) != nv)
      throw InputError(file, 0, f + " wall indices",
                       "needs one per vertex (" + std::to_string(nv) + "), got " +
                           std::to_string(r.edge_wall.size()));
    for (int v = 0; v < nv; ++v) {
      if (!std::isfinite(r.vertices_m[v].x) || !std::isfinite(r.vertices_m[v].y))
        throw InputError(file, 0, f + " vertex " + std::to_string(v + 1), "is not finite");
      if (!r.edge_wall.empty() &&
          (r.edge_wall[v] < 0 || r.edge_wall[v] > static_cast<int>(s.walls.size())))
        throw InputError(file, 0, f + " vertex " + std::to_string(v + 1) + " wall index",
                         "must be 0 (sharp edge) or 1.." + std::to_string(s.walls.size()) +
                             ", got " + std::to_string(r.edge_wall[v]));
    }
    max_vertices_ = std::max(max_vertices_, nv);
    PreparedRail& p = rails_[k];
    p.plane = r.type == RailType::Plane;
    p.depth = r.depth_m;
    p.pa = p.pb = p.pc = 0.0;
    if (!p.plane && !std::isfinite(r.depth_m))
      throw InputError(file, 0, f + " depth", "is not finite");
    if (p.plane) {
      const Vec2 &v0 = r.vertices_m[0], &v1 = r.vertices_m[1], &v2 = r.vertices_m[2];
      const double d0 = r.plane_depth_m[0], d1 = r.plane_depth_m[1], d2 = r.plane_depth_m[2];
      if (!std::isfinite(d0) || !std::isfinite(d1) || !std::isfinite(d2))
        throw InputError(file, 0, f + " plane depths", "are not finite");
      const double ex1 = v1.x - v0.x, ey1 = v1.y - v0.y, ex2 = v2.x - v0.x, ey2 = v2.y - v0.y;
      const double det = ex1 * ey2 - ex2 * ey1;
      const double scale = (ex1 * ex1 + ey1 * ey1) + (ex2 * ex2 + ey2 * ey2);
      if (!(std::fabs(det) > 1e-12 * scale))
        throw InputError(file, 0, f + " vertices 1-3",
                         "are colinear: a plane rail takes its plane through them");
      // Solve d = pa x + pb y + pc through the three points (Cramer on the differences).
      p.pa = ((d1 - d0) * ey2 - (d2 - d0) * ey1) / det;
      p.pb = (ex1 * (d2 - d0) - ex2 * (d1 - d0)) / det;
      p.pc = d0 - p.pa * v0.x - p.pb * v0.y;
    }
    p.ymin = kInf;
    p.ymax = -kInf;
    double area2 = 0.0;
    for (int v = 0; v < nv; ++v) {
      const Vec2& a = r.vertices_m[v];
      const Vec2& b = r.vertices_m[(v + 1) % nv];
      p.edges.push_back({a.x, a.y, b.x, b.y});
      p.ymin = std::min(p.ymin, a.y);
      p.ymax = std::max(p.ymax, a.y);
      area2 += a.x * b.y - b.x * a.y;
    }
    // Wall profiles: only step rails shallower than the base recess (CML rule).
    if (p.plane || r.edge_wall.empty() || !(r.depth_m < s.base_recess_m)) continue;
    const double orient = area2 >= 0.0 ? 1.0 : -1.0;  // +1 counter-clockwise
    std::vector<int> edge_index(nv, -1);              // wall_edges_ index of each flagged edge
    for (int v = 0; v < nv; ++v) {
      if (r.edge_wall[v] == 0) continue;
      const Vec2& a = r.vertices_m[v];
      const Vec2& b = r.vertices_m[(v + 1) % nv];
      const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
      if (!(len > 0.0)) continue;  // repeated vertex: no edge
      WallEdge e{};
      e.rail = static_cast<int>(k);
      e.wall = r.edge_wall[v] - 1;
      e.ax = a.x, e.ay = a.y, e.bx = b.x, e.by = b.y;
      e.ux = dx / len, e.uy = dy / len, e.len = len;
      // Counter-clockwise polygon: the outward normal is the direction turned clockwise.
      e.nx = orient * e.uy, e.ny = -orient * e.ux;
      const WallProfile& wp = s.walls[e.wall];
      const double reach = std::max({wp.distance_m.back(), -wp.distance_m.front(), 0.0});
      e.x0 = std::min(a.x, b.x) - reach, e.x1 = std::max(a.x, b.x) + reach;
      e.y0 = std::min(a.y, b.y) - reach, e.y1 = std::max(a.y, b.y) + reach;
      edge_index[v] = static_cast<int>(wall_edges_.size());
      if (wp.distance_m.front() < 0.0) has_inner_bands_ = true;
      wall_edges_.push_back(e);
    }
    // Rounded convex corners between two flagged edges (neighbours found over repeated vertices).
    for (int v = 0; v < nv; ++v) {
      if (edge_index[v] < 0) continue;
      WallEdge& e = wall_edges_[edge_index[v]];
      int nxt = -1, prv = -1;
      for (int d = 1; d < nv; ++d) {  // next edge of non-zero length
        const int w = (v + d) % nv;
        const Vec2& a = r.vertices_m[w];
        const Vec2& b = r.vertices_m[(w + 1) % nv];
        if (a.x != b.x || a.y != b.y) {
          nxt = w;
          break;
        }
      }
      for (int d = 1; d < nv; ++d) {  // previous edge of non-zero length
        const int w = (v - d + nv) % nv;
        const Vec2& a = r.vertices_m[w];
        const Vec2& b = r.vertices_m[(w + 1) % nv];
        if (a.x != b.x || a.y != b.y) {
          prv = w;
          break;
        }
      }
      // A sharp (unwalled) neighbour edge k clips the band on its line: unit direction (ux, uy)
      // and the side (sign) on which this edge's far end (fx, fy) lies, seen from (ox, oy).
      auto clip_line = [&](int k, double fx, double fy, double ox, double oy, double& ux,
                           double& uy, double& sign) {
        const Vec2& a = r.vertices_m[k];
        const Vec2& b = r.vertices_m[(k + 1) % nv];
        const double l = std::hypot(b.x - a.x, b.y - a.y);
        ux = (b.x - a.x) / l;
        uy = (b.y - a.y) / l;
        sign = ux * (fy - oy) - uy * (fx - ox) >= 0.0 ? 1.0 : -1.0;
      };
      if (nxt >= 0 && edge_index[nxt] < 0) {
        e.clip_end = true;
        clip_line(nxt, e.ax, e.ay, e.bx, e.by, e.clip_next_ux, e.clip_next_uy, e.clip_end_sign);
      }
      if (prv >= 0 && edge_index[prv] < 0) {
        e.clip_start = true;
        clip_line(prv, e.bx, e.by, e.ax, e.ay, e.clip_prev_ux, e.clip_prev_uy, e.clip_start_sign);
      }
      if (nxt >= 0 && edge_index[nxt] >= 0) {
        const WallEdge& n = wall_edges_[edge_index[nxt]];
        e.next_ux = n.ux, e.next_uy = n.uy;
        const double turn = orient * (e.ux * n.uy - e.uy * n.ux);
        e.round_end = turn > 0.0;
      }
      if (prv >= 0 && edge_index[prv] >= 0) {
        const WallEdge& p2 = wall_edges_[edge_index[prv]];
        e.prev_ux = p2.ux, e.prev_uy = p2.uy;
        const double turn = orient * (p2.ux * e.uy - p2.uy * e.ux);
        e.round_start = turn > 0.0;
      }
    }
  }
}

inline double SliderShape::wall_value(int wall, double d) const {
  const WallProfile& wp = slider_.walls[wall];
  const std::vector<double>& dist = wp.distance_m;
  const std::vector<double>& dep = wp.depth_m;
  const size_t n = dist.size();
  if (n == 1 || d <= dist[0]) return dep[0];
  if (d >= dist[n - 1]) return dep[n - 1];
  size_t k = 1;
  while (dist[k] < d) ++k;
  const double t = (d - dist[k - 1]) / (dist[k] - dist[k - 1]);
  return dep[k - 1] + t * (dep[k] - dep[k - 1]);
}

// ------------------------------------------------------------------ evaluation

namespace {

// Paints the samples with a <= x <= b: owner k and its level (a step depth, or a plane).
inline void paint(const double* xs, int n, double a, double b, int k,
                  const SliderShape::PreparedRail& r, double y, int* owner, double* out) {
  const int lo = static_cast<int>(std::lower_bound(xs, xs + n, a) - xs);
  const int hi = static_cast<int>(std::upper_bound(xs, xs + n, b) - xs);
  for (int i = lo; i < hi; ++i) owner[i] = k;
  if (r.plane) {
    const double py = r.pb * y + r.pc;
    for (int i = lo; i < hi; ++i) out[i] = r.pa * xs[i] + py;
  } else {
    for (int i = lo; i < hi; ++i) out[i] = r.depth;
  }
}

}  // namespace

void SliderShape::recess_row(double y, const double* xs, int n, double* out, int* owner_out,
                             RowScratch& scr) const {
  scr.reserve(n, max_vertices_);
  int* owner = owner_out ? owner_out : scr.owner.data();
  std::fill(owner, owner + n, -1);
  std::fill(out, out + n, slider_.base_recess_m);
  // 1. Ownership and levels: rails painted in order along the scanline (boundary included).
  double* cr = scr.crossings.data();
  for (size_t k = 0; k < rails_.size(); ++k) {
    const PreparedRail& r = rails_[k];
    if (y < r.ymin || y > r.ymax) continue;
    const int ki = static_cast<int>(k);
    int nc = 0;
    for (const PolyEdge& e : r.edges) {
      if ((e.ay <= y) != (e.by <= y)) cr[nc++] = e.ax + (y - e.ay) * (e.bx - e.ax) / (e.by - e.ay);
      if (e.ay == y) {
        if (e.by == y)
          paint(xs, n, std::min(e.ax, e.bx), std::max(e.ax, e.bx), ki, r, y, owner, out);
        else
          paint(xs, n, e.ax, e.ax, ki, r, y, owner, out);
      }
    }
    std::sort(cr, cr + nc);
    for (int c = 0; c + 1 < nc; c += 2) paint(xs, n, cr[c], cr[c + 1], ki, r, y, owner, out);
  }
  // 2. Wall profiles, restricted to the bounding boxes of the edge bands. First the bands inside
  // the owning rail (walls whose first distance is negative) replace the rail's level, nearest
  // edge first; then the bands outside their rail keep the shallower of profile and underlying.
  if (has_inner_bands_) {
    bool touched = false;
    for (const WallEdge& e : wall_edges_) {
      const WallProfile& wp = slider_.walls[e.wall];
      const double dmin = wp.distance_m.front();
      if (dmin >= 0.0 || y < e.y0 || y > e.y1) continue;
      const int lo = static_cast<int>(std::lower_bound(xs, xs + n, e.x0) - xs);
      const int hi = static_cast<int>(std::upper_bound(xs, xs + n, e.x1) - xs);
      if (lo >= hi) continue;
      if (!touched) {
        touched = true;
        std::fill(scr.in_s.begin(), scr.in_s.begin() + n, -kInf);
      }
      const double py = y - e.ay;
      for (int i = lo; i < hi; ++i) {
        if (owner[i] != e.rail) continue;
        const double px = xs[i] - e.ax;
        const double t = px * e.ux + py * e.uy;
        const double sd = px * e.nx + py * e.ny;
        if (t < 0.0 || t > e.len || sd > 0.0 || sd < dmin) continue;
        if (sd > scr.in_s[i]) {
          scr.in_s[i] = sd;
          scr.in_v[i] = wall_value(e.wall, sd);
        }
      }
    }
    if (touched)
      for (int i = 0; i < n; ++i)
        if (scr.in_s[i] > -kInf) out[i] = scr.in_v[i];
  }
  for (const WallEdge& e : wall_edges_) {
    if (y < e.y0 || y > e.y1) continue;
    const int lo = static_cast<int>(std::lower_bound(xs, xs + n, e.x0) - xs);
    const int hi = static_cast<int>(std::upper_bound(xs, xs + n, e.x1) - xs);
    const double dmax = slider_.walls[e.wall].distance_m.back();
    const double py = y - e.ay;
    for (int i = lo; i < hi; ++i) {
      if (owner[i] >= e.rail) continue;  // inside this rail, or a later rail covers the point
      const double px = xs[i] - e.ax;
      const double t = px * e.ux + py * e.uy;
      const double sd = px * e.nx + py * e.ny;
      // Perpendicular distance in the edge's strip; distance to the vertex in the wedge of a
      // rounded convex corner.
      const double qx = xs[i] - e.bx, qy = y - e.by;
      if (e.clip_end && (e.clip_next_ux * qy - e.clip_next_uy * qx) * e.clip_end_sign < 0.0) continue;
      if (e.clip_start && (e.clip_prev_ux * py - e.clip_prev_uy * px) * e.clip_start_sign < 0.0)
        continue;
      double d;
      if (t >= 0.0 && t <= e.len) {
        if (sd < 0.0) continue;
        d = sd;
      } else if (t > e.len) {
        if (e.clip_end) {
          if (sd < 0.0) continue;
        } else {
          if (!e.round_end) continue;
          if (qx * e.next_ux + qy * e.next_uy >= 0.0) continue;
        }
        d = std::sqrt(qx * qx + qy * qy);
      } else {
        if (e.clip_start) {
          if (sd < 0.0) continue;
        } else {
          if (!e.round_start) continue;
          if (px * e.prev_ux + py * e.prev_uy <= 0.0) continue;
        }
        d = std::sqrt(px * px + py * py);
      }
      if (d > dmax) continue;
      const double v = wall_value(e.wall, d);
      if (v < out[i]) out[i] = v;
    }
  }
  // 3. Taper (only deepens), then crown, camber and twist (move the surface toward the disk).
  const Slider& sl = slider_;
  const double xt = sl.taper_length_m, ht = sl.taper_angle_rad;
  const double eta = y / sl.width_m;
  const double camber = 4.0 * sl.camber_m * eta * (1.0 - eta);
  const double twist_y = 4.0 * sl.twist_m * (eta - 0.5);
  const double c4 = 4.0 * sl.crown_m;
  const double inv_l = 1.0 / sl.length_m;
  const int n_taper = static_cast<int>(std::lower_bound(xs, xs + n, xt) - xs);  // x < xt
  for (int i = 0; i < n_taper; ++i) out[i] = std::max(out[i], ht * xt * (1.0 - xs[i] / xt));
  for (int i = 0; i < n; ++i) {
    const double xi = xs[i] * inv_l;
    out[i] = out[i] - (c4 * xi * (1.0 - xi) + camber + twist_y * (xi - 0.5));
  }
}

double SliderShape::recess(double x, double y) const {
  RowScratch scr;
  double out;
  recess_row(y, &x, 1, &out, nullptr, scr);
  return out;
}

double recess_at(const Slider& slider, double x_m, double y_m) {
  return SliderShape(slider).recess(x_m, y_m);
}

// ------------------------------------------------------------------ rasterisation

namespace {

std::vector<double> sample_positions(const Grid1D& g, int s) {
  const int n = g.size();
  std::vector<double> p(static_cast<size_t>(n) * s);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < s; ++k)
      p[static_cast<size_t>(i) * s + k] =
          g.face_m[i] + (k + 0.5) * (g.face_m[i + 1] - g.face_m[i]) / s;
  return p;
}

// Rows of control volumes, [j0, j1) of the (ny + 1) work items: item j < ny rasterises the s
// sample rows of CV row j (CV means, x-face means) and every item the y-face row yf[j].
struct RasterRows {
  const SliderShape* shape;
  const Grid* grid;
  int s;
  const std::vector<double>* xs;  // CV sample positions along x (nx s)
  const std::vector<double>* ys;  // CV sample positions along y (ny s)
  std::vector<SliderShape::RowScratch>* scratch;
  std::vector<std::vector<double>>* row_buf;  // per chunk: values (nx s) + faces (nx + 1)
  std::vector<std::vector<int>>* own_buf;
  // per chunk: CV row sums (nx) + x-face sums, minima and maxima (3 (nx + 1))
  std::vector<std::vector<double>>* acc_buf;
  std::vector<double>* painted;               // (ny) x (nrails + 1) per CV row
  int chunk_rows;
  int n_items;
  HostView2D cv, xface, yface;
  HostView2D xface_lo, xface_hi, yface_lo, yface_hi;  // extremes about the face mean

  void operator()(int c) const {
    const int nx = grid->nx(), ny = grid->ny(), nxs = nx * s;
    const bool extremes = xface_lo.data() != nullptr;
    const int nown = shape->rail_count() + 1;
    SliderShape::RowScratch& scr = (*scratch)[c];
    double* val = (*row_buf)[c].data();
    double* fval = val + nxs;
    int* own = (*own_buf)[c].data();
    const double* xsp = xs->data();
    const double* xf = grid->x.face_m.data();
    const double inv_s = 1.0 / s, inv_s2 = 1.0 / (static_cast<double>(s) * s);
    const int j0 = c * chunk_rows, j1 = std::min(n_items, j0 + chunk_rows);
    for (int j = j0; j < j1; ++j) {
      if (j < ny) {
        // Row accumulators (contiguous; the LayoutRight views are strided along i).
        double* cv_row = (*acc_buf)[c].data();
        double* xf_row = cv_row + nx;
        double* xf_min = xf_row + nx + 1;
        double* xf_max = xf_min + nx + 1;
        std::fill(cv_row, cv_row + 2 * nx + 1, 0.0);
        std::fill(xf_min, xf_min + nx + 1, std::numeric_limits<double>::infinity());
        std::fill(xf_max, xf_max + nx + 1, -std::numeric_limits<double>::infinity());
        double* area = painted->data() + static_cast<size_t>(j) * nown;
        const double wy = grid->y.cv_width(j) * inv_s;
        for (int l = 0; l < s; ++l) {
          const double y = (*ys)[static_cast<size_t>(j) * s + l];
          shape->recess_row(y, xsp, nxs, val, own, scr);
          for (int i = 0; i < nx; ++i) {
            const double* v = val + i * s;
            const int* o = own + i * s;
            double sum = 0.0;
            bool one_owner = true;
            for (int k = 0; k < s; ++k) {
              sum += v[k];
              one_owner = one_owner && o[k] == o[0];
            }
            cv_row[i] += sum;
            // Painted areas: most CVs lie under one polygon.
            const double w = grid->x.cv_width(i) * inv_s * wy;
            if (one_owner) {
              area[o[0] + 1] += w * s;
            } else {
              for (int k = 0; k < s; ++k) area[o[k] + 1] += w;
            }
          }
          shape->recess_row(y, xf, nx + 1, fval, nullptr, scr);
          for (int i = 0; i <= nx; ++i) {
            xf_row[i] += fval[i];
            xf_min[i] = std::min(xf_min[i], fval[i]);
            xf_max[i] = std::max(xf_max[i], fval[i]);
          }
        }
        for (int i = 0; i < nx; ++i) cv(i, j) = cv_row[i] * inv_s2;
        for (int i = 0; i <= nx; ++i) {
          const double m = xf_row[i] * inv_s;
          xface(i, j) = m;
          if (extremes) {
            xface_lo(i, j) = std::min(0.0, xf_min[i] - m);
            xface_hi(i, j) = std::max(0.0, xf_max[i] - m);
          }
        }
      }
      shape->recess_row(grid->y.face_m[j], xsp, nxs, val, nullptr, scr);
      for (int i = 0; i < nx; ++i) {
        double sum = 0.0, lo = val[i * s], hi = val[i * s];
        for (int k = 0; k < s; ++k) {
          const double v = val[i * s + k];
          sum += v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        const double m = sum * inv_s;
        yface(i, j) = m;
        if (extremes) {
          yface_lo(i, j) = std::min(0.0, lo - m);
          yface_hi(i, j) = std::max(0.0, hi - m);
        }
      }
    }
  }
};

template <class DeviceView, class HostView>
void to_device(DeviceView& d, const HostView& h, const std::string& label) {
  if constexpr (std::is_same_v<DeviceView, HostView>) {
    d = h;
    (void)label;
  } else {
    d = DeviceView(label, h.extent(0), h.extent(1));
    auto m = Kokkos::create_mirror_view(d);
    Kokkos::deep_copy(m, h);
    Kokkos::deep_copy(d, m);
  }
}

View1D to_device_1d(const std::vector<double>& v, const std::string& label) {
  View1D d(label, v.size());
  auto h = Kokkos::create_mirror_view(d);
  for (size_t i = 0; i < v.size(); ++i) h(i) = v[i];
  Kokkos::deep_copy(d, h);
  return d;
}

std::vector<RecessLevel> group_levels(const Slider& sl, const std::vector<double>& painted) {
  std::vector<RecessLevel> levels;
  const double tol = 1e-12;  // m: depths closer than a picometre are one level
  auto add = [&](double depth, double area, bool plane, bool base) {
    if (!plane)
      for (RecessLevel& l : levels)
        if (!l.plane && std::fabs(l.depth_m - depth) <= tol) {
          l.area_m2 += area;
          l.rails += base ? 0 : 1;
          l.base = l.base || base;
          return;
        }
    RecessLevel l{depth, area};
    l.rails = base ? 0 : 1;
    l.plane = plane;
    l.base = base;
    levels.push_back(l);
  };
  add(sl.base_recess_m, painted[0], false, true);
  for (size_t k = 0; k < sl.rails.size(); ++k) {
    const Rail& r = sl.rails[k];
    if (r.type == RailType::Plane) {
      double d = 0.0;
      for (double v : r.plane_depth_m) d += v / 3.0;
      add(d, painted[k + 1], true, false);
    } else {
      add(r.depth_m, painted[k + 1], false, false);
    }
  }
  std::sort(levels.begin(), levels.end(),
            [](const RecessLevel& a, const RecessLevel& b) { return a.depth_m < b.depth_m; });
  return levels;
}

}  // namespace

Clearance build_clearance(const Slider& slider, const Grid& grid, int subsamples,
                          bool face_extremes) {
  ProfileRegion region("liftoff::build_clearance");
  if (subsamples < 1)
    throw InputError("", 0, "geometry_subsamples",
                     "must be >= 1, got " + std::to_string(subsamples));
  const SliderShape shape(slider);
  const int nx = grid.nx(), ny = grid.ny(), s = subsamples;
  LIFTOFF_REQUIRE(nx >= 2 && ny >= 2, "grid too small");
  LIFTOFF_REQUIRE(std::fabs(grid.x.face_m.back() - slider.length_m) <= 1e-9 * slider.length_m &&
                      std::fabs(grid.y.face_m.back() - slider.width_m) <= 1e-9 * slider.width_m,
                  "grid extent differs from the slider size");
  Clearance c;
  c.grid = grid;
  c.subsamples = s;
  // Every entry is written by the rasteriser: no zero fill.
  c.h_recess_cv =
      HostView2D(Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::recess_cv"), nx, ny);
  c.h_recess_xface = HostView2D(
      Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::recess_xface"), nx + 1, ny);
  c.h_recess_yface = HostView2D(
      Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::recess_yface"), nx, ny + 1);
  HostView2D h_xlo, h_xhi, h_ylo, h_yhi;  // empty unless face_extremes
  if (face_extremes) {
    h_xlo = HostView2D(Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::xface_lo"), nx + 1, ny);
    h_xhi = HostView2D(Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::xface_hi"), nx + 1, ny);
    h_ylo = HostView2D(Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::yface_lo"), nx, ny + 1);
    h_yhi = HostView2D(Kokkos::ViewAllocateWithoutInitializing("liftoff::Clearance::yface_hi"), nx, ny + 1);
  }

  const std::vector<double> xs = sample_positions(grid.x, s);
  const std::vector<double> ys = sample_positions(grid.y, s);
  const int n_items = ny + 1;
  const int conc = std::max(1, HostExecSpace().concurrency());
  const int n_chunks = std::min(n_items, 8 * conc);
  const int chunk_rows = (n_items + n_chunks - 1) / n_chunks;
  const int nown = shape.rail_count() + 1;
  // Every buffer is sized here, before the parallel region.
  std::vector<SliderShape::RowScratch> scratch(n_chunks);
  std::vector<std::vector<double>> row_buf(n_chunks, std::vector<double>(nx * s + nx + 1));
  std::vector<std::vector<int>> own_buf(n_chunks, std::vector<int>(nx * s));
  std::vector<std::vector<double>> acc_buf(n_chunks, std::vector<double>(4 * nx + 3));
  for (auto& sc : scratch) sc.reserve(nx * s + nx + 1, shape.max_vertices());
  std::vector<double> painted(static_cast<size_t>(ny) * nown, 0.0);

  RasterRows f{
      &shape,          &grid,    s,        &xs,        &ys,     &scratch,      &row_buf,
      &own_buf,        &acc_buf, &painted, chunk_rows, n_items, c.h_recess_cv, c.h_recess_xface,
      c.h_recess_yface, h_xlo,   h_xhi,    h_ylo,      h_yhi};
  Kokkos::parallel_for(
      "liftoff::build_clearance::rows",
      Kokkos::RangePolicy<HostExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>(0, n_chunks), f);
  Kokkos::fence();

  c.painted_area_m2.assign(nown, 0.0);
  for (int j = 0; j < ny; ++j)
    for (int o = 0; o < nown; ++o)
      c.painted_area_m2[o] += painted[static_cast<size_t>(j) * nown + o];
  c.levels = group_levels(slider, c.painted_area_m2);

  to_device(c.recess_cv, c.h_recess_cv, "liftoff::Clearance::recess_cv");
  to_device(c.recess_xface, c.h_recess_xface, "liftoff::Clearance::recess_xface");
  to_device(c.recess_yface, c.h_recess_yface, "liftoff::Clearance::recess_yface");
  if (face_extremes) {
    to_device(c.xface_lo_m, h_xlo, "liftoff::Clearance::xface_lo");
    to_device(c.xface_hi_m, h_xhi, "liftoff::Clearance::xface_hi");
    to_device(c.yface_lo_m, h_ylo, "liftoff::Clearance::yface_lo");
    to_device(c.yface_hi_m, h_yhi, "liftoff::Clearance::yface_hi");
  }
  std::vector<double> cx(nx), wx(nx), cy(ny), wy(ny);
  for (int i = 0; i < nx; ++i) cx[i] = grid.x.cv_centre(i), wx[i] = grid.x.cv_width(i);
  for (int j = 0; j < ny; ++j) cy[j] = grid.y.cv_centre(j), wy[j] = grid.y.cv_width(j);
  c.cv_centre_x_m = to_device_1d(cx, "liftoff::Clearance::cv_centre_x");
  c.cv_centre_y_m = to_device_1d(cy, "liftoff::Clearance::cv_centre_y");
  c.cv_width_x_m = to_device_1d(wx, "liftoff::Clearance::cv_width_x");
  c.cv_width_y_m = to_device_1d(wy, "liftoff::Clearance::cv_width_y");
  c.face_x_m = to_device_1d(grid.x.face_m, "liftoff::Clearance::face_x");
  c.face_y_m = to_device_1d(grid.y.face_m, "liftoff::Clearance::face_y");
  return c;
}

namespace {
SpacingFunctor spacing_functor(const Clearance& c, const Attitude& a) {
  SpacingFunctor f;
  f.recess_cv = c.recess_cv;
  f.recess_xface = c.recess_xface;
  f.recess_yface = c.recess_yface;
  f.centre_x = c.cv_centre_x_m;
  f.centre_y = c.cv_centre_y_m;
  f.face_x = c.face_x_m;
  f.face_y = c.face_y_m;
  f.plane = ReferencePlane{a.fly_height_m, a.pitch_rad, a.roll_rad, c.grid.length_m,
                           0.5 * c.grid.width_m};
  f.nx = c.grid.nx();
  f.ny = c.grid.ny();
  return f;
}

SpacingFunctor spacing_fields_functor(const Clearance& c, const Attitude& a, View2D h_cv,
                                      View2D h_xface, View2D h_yface) {
  const int nx = c.grid.nx(), ny = c.grid.ny();
  LIFTOFF_REQUIRE(static_cast<int>(h_cv.extent(0)) == nx && static_cast<int>(h_cv.extent(1)) == ny,
                  "h_cv must be (nx, ny)");
  LIFTOFF_REQUIRE(
      static_cast<int>(h_xface.extent(0)) == nx + 1 && static_cast<int>(h_xface.extent(1)) == ny,
      "h_xface must be (nx+1, ny)");
  LIFTOFF_REQUIRE(
      static_cast<int>(h_yface.extent(0)) == nx && static_cast<int>(h_yface.extent(1)) == ny + 1,
      "h_yface must be (nx, ny+1)");
  SpacingFunctor f = spacing_functor(c, a);
  f.h_cv = h_cv;
  f.h_xface = h_xface;
  f.h_yface = h_yface;
  return f;
}
}  // namespace

int compute_spacing_checked(const Clearance& c, const Attitude& a, View2D h_cv, View2D h_xface,
                            View2D h_yface) {
  int bad = 0;
  reduce_nodes<int>("liftoff::Spacing::compute_checked", c.grid.nx() + 1, c.grid.ny() + 1,
                    spacing_fields_functor(c, a, h_cv, h_xface, h_yface), bad);
  return bad;
}

void compute_spacing(const Clearance& c, const Attitude& a, View2D h_cv, View2D h_xface,
                     View2D h_yface) {
  for_nodes("liftoff::Spacing::compute", c.grid.nx() + 1, c.grid.ny() + 1,
            spacing_fields_functor(c, a, h_cv, h_xface, h_yface));
}

void compute_spacing_cv(const Clearance& c, const Attitude& a, View2D h_cv) {
  const int nx = c.grid.nx(), ny = c.grid.ny();
  LIFTOFF_REQUIRE(static_cast<int>(h_cv.extent(0)) == nx && static_cast<int>(h_cv.extent(1)) == ny,
                  "h_cv must be (nx, ny)");
  SpacingFunctor f = spacing_functor(c, a);
  f.h_cv = h_cv;
  f.cv_only = true;
  for_nodes("liftoff::Spacing::compute_cv", nx, ny, f);
}

std::vector<RecessLevel> recess_levels(const Clearance& c) { return c.levels; }

}  // namespace liftoff
