#include "gwflow/coarsegrain/fields.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gwflow::cg {

void FrameStats::add(const FrameStats& o) {
  particles += o.particles;
  flowing += o.flowing;
  frozen += o.frozen;
  outside += o.outside;
  contacts += o.contacts;
  contacts_used += o.contacts_used;
  flowing_mass += o.flowing_mass;
  flowing_volume += o.flowing_volume;
  diameter_sum += o.diameter_sum;
  frozen_top = std::max(frozen_top, o.frozen_top);
}

KernelShape kernel_shape(const std::string& name) {
  if (name == "gauss" || name == "gaussian") return KernelShape::gauss;
  if (name == "lucy") return KernelShape::lucy;
  if (name == "heaviside") return KernelShape::heaviside;
  if (name == "exact") return KernelShape::exact;
  throw std::invalid_argument(fmt::format("unknown kernel '{}' (valid: gauss, lucy, heaviside, exact)", name));
}

std::string kernel_name(KernelShape shape) {
  switch (shape) {
    case KernelShape::gauss: return "gauss";
    case KernelShape::lucy: return "lucy";
    case KernelShape::heaviside: return "heaviside";
    case KernelShape::exact: return "exact";
  }
  return "?";
}

namespace {

using Weight = CellWeight;  // cell average of the kernel [1/m]

// floor(u) clamped to [lo, hi]: a cell index for any u, however far outside the grid (a cast of a
// double beyond int's range is undefined); NaN gives lo.
int clamped_floor(double u, int lo, int hi) {
  if (!(u > lo)) return lo;
  if (u >= hi) return hi;
  return static_cast<int>(std::floor(u));
}

// A particle's id or type as the whole number the dump means; DumpError where it is not one
// (2.5 is no id) or lies beyond 2^53, where a dump's values (doubles, as LIGGGHTS' binary dumps
// write them) no longer hold every whole number and a cast of 4e303 to an integer is undefined.
// LIGGGHTS' ids are 32-bit unless it is built with 64-bit tags, so real dumps stay far below it.
std::int64_t whole_number(double v, const char* what, std::int64_t timestep) {
  constexpr double kExact = 9007199254740992.0;  // 2^53: every integer below it is a double
  if (!(std::abs(v) < kExact))
    throw DumpError(fmt::format("frame at timestep {}: a {} of {} is beyond 2^53 = 9.007e15, the largest "
                                "whole number a dump's value holds exactly", timestep, what, v));
  if (v != std::floor(v))
    throw DumpError(fmt::format("frame at timestep {}: a {} of {} is not a whole number", timestep, what, v));
  return static_cast<std::int64_t>(v);
}

// Φ at the grid's cell boundaries for a kernel centred at `centre`: boundary i is at
// z_lo + i dz. Any kernel's own Φ; GridAlignedCdf (below) has a faster one.
template <class K>
auto boundary_cdf(const K& k, double centre, const Grid& g) {
  return [&k, &g, centre, dz = g.dz()](int i) { return k.cdf(g.z_lo + i * dz - centre); };
}

// Cell averages of a point kernel centred at zp, with the mass beyond either end of the grid
// mirrored back (an image at 2 z_end − zp).
template <class K>
void point_weights(const K& k, double zp, const Grid& g, std::vector<Weight>& out) {
  const double dz = g.dz(), c = k.cutoff();
  auto one = [&](double centre) {
    const int i0 = clamped_floor((centre - c - g.z_lo) / dz, 0, g.cells);
    const int i1 = clamped_floor((centre + c - g.z_lo) / dz, -1, g.cells - 1);
    const auto cdf_at = boundary_cdf(k, centre, g);
    double lower = cdf_at(i0);
    for (int i = i0; i <= i1; ++i) {
      const double upper = cdf_at(i + 1);
      if (upper != lower) out.push_back({i, (upper - lower) / dz});
      lower = upper;
    }
  };
  one(zp);
  if (zp - c < g.z_lo) one(2.0 * g.z_lo - zp);
  if (zp + c > g.z_hi) one(2.0 * g.z_hi - zp);
}

// A tabulated kernel's Φ again, on nodes a whole fraction 1/m of the grid's cell apart (s_j = j h,
// h = dz/m ≤ the plain table's spacing, so its interpolation error is no larger): the boundaries
// of one particle's cells, dz apart, then all lie at one position t between nodes, and one set of
// Hermite weights serves every boundary — most of the coarse-graining's time is these Φ's. The
// nodes stay inside the support [−c, c]; the few boundaries whose interval would straddle a cut
// (where the Gaussian's truncated density jumps) take the plain table's Φ.
template <class K>
struct GridAlignedCdf {
  const Tabulated<K>* plain = nullptr;
  double dz = 0.0, h = 0.0;
  long m = 1, first = 0, last = 0;   // nodes j = first … last (s_j = j h inside [−c, c])
  std::vector<double> F, dF;          // Φ and φ at the nodes
  GridAlignedCdf() = default;
  GridAlignedCdf(const Tabulated<K>& table, const K& kernel, double cell) : plain(&table), dz(cell) {
    const double c = table.cutoff();
    m = std::max(1L, static_cast<long>(std::ceil(dz / table.h)));
    h = dz / static_cast<double>(m);
    first = static_cast<long>(std::ceil(-c / h));
    last = static_cast<long>(std::floor(c / h));
    for (long j = first; j <= last; ++j) {
      const double s = static_cast<double>(j) * h;
      F.push_back(kernel.cdf(s));
      dF.push_back(density_inside(kernel, s));
    }
  }
  double cutoff() const { return plain->cutoff(); }
};

// The boundaries of a kernel centred at `centre` lie at x = x0 + i m nodes from s = 0: one t,
// one set of Hermite weights, for all of them.
template <class K>
auto boundary_cdf(const GridAlignedCdf<K>& k, double centre, const Grid& g) {
  const double x0 = (g.z_lo - centre) / k.h, floor_x0 = std::floor(x0);
  const double t = x0 - floor_x0, t2 = t * t, t3 = t2 * t;
  const double b0 = 2 * t3 - 3 * t2 + 1, b1 = (t3 - 2 * t2 + t) * k.h, b2 = -2 * t3 + 3 * t2, b3 = (t3 - t2) * k.h;
  return [&k, &g, centre, b0, b1, b2, b3, j0 = static_cast<long>(floor_x0)](int i) {
    const long j = j0 + static_cast<long>(i) * k.m;
    if (j >= k.first && j < k.last) {
      const auto n = static_cast<std::size_t>(j - k.first);
      return b0 * k.F[n] + b1 * k.dF[n] + b2 * k.F[n + 1] + b3 * k.dF[n + 1];
    }
    return k.plain->cdf(g.z_lo + i * g.dz() - centre);
  };
}

// ∫₀¹ Φ(x − s Δ) ds: the line integral of the cumulative kernel along a branch.
template <class K>
double line_cdf(const K& k, double x, double delta, double scale) {
  if (std::abs(delta) < 1e-6 * scale) return k.cdf(x - 0.5 * delta);
  return (k.cdf_integral(x) - k.cdf_integral(x - delta)) / delta;
}

// Cell averages of the line kernel from za to zb (weights integrate to 1 over z), mirrored.
template <class K>
void line_weights(const K& k, double za, double zb, const Grid& g, std::vector<Weight>& out) {
  const double dz = g.dz(), c = k.cutoff();
  const double scale = c + dz;
  auto one = [&](double a, double b) {
    const double delta = b - a;  // z(s) = a + s Δ
    const double lo = std::min(a, b) - c, hi = std::max(a, b) + c;
    const int i0 = clamped_floor((lo - g.z_lo) / dz, 0, g.cells);
    const int i1 = clamped_floor((hi - g.z_lo) / dz, -1, g.cells - 1);
    double lower = line_cdf(k, g.z_lo + i0 * dz - a, delta, scale);
    for (int i = i0; i <= i1; ++i) {
      const double upper = line_cdf(k, g.z_lo + (i + 1) * dz - a, delta, scale);
      if (upper != lower) out.push_back({i, (upper - lower) / dz});
      lower = upper;
    }
  };
  one(za, zb);
  if (std::min(za, zb) - c < g.z_lo) one(2.0 * g.z_lo - za, 2.0 * g.z_lo - zb);
  if (std::max(za, zb) + c > g.z_hi) one(2.0 * g.z_hi - za, 2.0 * g.z_hi - zb);
}

int need(const Table& t, const std::string& name, const char* what) {
  const int c = t.column(name);
  if (c < 0)
    throw DumpError(fmt::format("{} frame at timestep {} has no '{}' column (it has: {})", what, t.timestep, name,
                                fmt::join(t.columns, " ")));
  return c;
}

struct Particle {
  double x, y, z, r, m, vol, v[3];
  bool frozen;
};

// A frame's particle ids to their rows, in memory proportional to the particles, not to the largest
// id (a dump's ids may be sparse: LIGGGHTS' tags after deletions, another code's 64-bit ids): a
// dense table where the ids are compact (the usual 1…N), else sorted (id, row) pairs.
class IdIndex {
 public:
  void build(std::vector<std::pair<std::int64_t, std::int64_t>> id_rows, std::int64_t timestep) {
    std::sort(id_rows.begin(), id_rows.end());
    for (std::size_t k = 1; k < id_rows.size(); ++k)
      if (id_rows[k].first == id_rows[k - 1].first)
        throw DumpError(fmt::format("particle frame at timestep {}: particle id {} appears twice", timestep, id_rows[k].first));
    dense_.clear();
    sparse_.clear();
    const std::int64_t largest = id_rows.empty() ? 0 : id_rows.back().first;
    if (!id_rows.empty() && id_rows.front().first >= 0 && largest <= 8 * static_cast<std::int64_t>(id_rows.size()) + 1024) {
      dense_.assign(static_cast<std::size_t>(largest) + 1, -1);
      for (const auto& [id, row] : id_rows) dense_[static_cast<std::size_t>(id)] = row;
    } else {
      sparse_ = std::move(id_rows);
    }
  }
  // The row of `id`, −1 where the frame has no such particle.
  std::int64_t row_of(std::int64_t id) const {
    if (!dense_.empty() || sparse_.empty())
      return id >= 0 && id < static_cast<std::int64_t>(dense_.size()) ? dense_[static_cast<std::size_t>(id)] : -1;
    const auto it = std::lower_bound(sparse_.begin(), sparse_.end(), std::pair<std::int64_t, std::int64_t>{id, INT64_MIN});
    return it != sparse_.end() && it->first == id ? it->second : -1;
  }

 private:
  std::vector<std::int64_t> dense_;
  std::vector<std::pair<std::int64_t, std::int64_t>> sparse_;
};

template <class PointKernelFor, class LineKernel>
std::vector<double> accumulate(const std::vector<Particle>& ps, const IdIndex& id_to_row,
                               const Table* contacts, const CoarseGrainSettings& s, double area, FrameStats& stats,
                               PointKernelFor&& point_kernel, const LineKernel& line_kernel) {
  const Grid& g = s.grid;
  const int n = g.cells;
  std::vector<double> f(static_cast<std::size_t>(kPrimaryCount) * n, 0.0);
  auto F = [&](int field, int cell) -> double& { return f[static_cast<std::size_t>(field) * n + cell]; };

  // a ⊗ b (components xx yy zz xy xz yz from `first`) spread with the weights over the area.
  const double per_area = 1.0 / area;
  auto add_tensor = [&, per_area](int first, const double* a, const double* b, const Weight* w_begin, const Weight* w_end) {
    const double t[6] = {a[0] * b[0], a[1] * b[1], a[2] * b[2], a[0] * b[1], a[0] * b[2], a[1] * b[2]};
    double* field = &F(first, 0);  // the six components are consecutive fields, n apart
    for (const Weight* w = w_begin; w != w_end; ++w) {
      const double share = w->weight * per_area;
      double* cell = field + w->cell;
      cell[0] += t[0] * share;
      cell[n] += t[1] * share;
      cell[2 * n] += t[2] * share;
      cell[3 * n] += t[3] * share;
      cell[4 * n] += t[4] * share;
      cell[5 * n] += t[5] * share;
    }
  };

  // Pass 1: mass, volume, momentum; the weights are kept for pass 2.
  thread_local std::vector<Weight> weights;  // kept between frames: no page faults per frame
  thread_local std::vector<std::size_t> offset;
  weights.clear();
  offset.assign(ps.size() + 1, 0);
  for (std::size_t p = 0; p < ps.size(); ++p) {
    offset[p] = weights.size();
    const Particle& q = ps[p];
    if (q.frozen) continue;
    if (q.z < g.z_lo || q.z > g.z_hi) {
      ++stats.outside;
      continue;
    }
    point_weights(point_kernel(q), q.z, g, weights);
    const double m_per_area = q.m / area, vol_per_area = q.vol / area;  // once a particle, not a cell
    const bool wet = q.z <= s.water_surface;
    for (std::size_t k = offset[p]; k < weights.size(); ++k) {
      const auto [i, w] = weights[k];
      const double mw = m_per_area * w, vw = vol_per_area * w;
      F(kRho, i) += mw;
      F(kVolume, i) += vw;
      if (wet) F(kWetVolume, i) += vw;
      F(kMomX, i) += mw * q.v[0];
      F(kMomY, i) += mw * q.v[1];
      F(kMomZ, i) += mw * q.v[2];
    }
  }
  offset[ps.size()] = weights.size();

  // The mean velocity field at cell centres, then at each particle by linear interpolation.
  std::vector<double> mean[3];
  for (int d = 0; d < 3; ++d) {
    mean[d].assign(n, 0.0);
    for (int i = 0; i < n; ++i)
      if (F(kRho, i) > 0.0) mean[d][i] = F(kMomX + d, i) / F(kRho, i);
  }
  // The three components at once (one cell lookup for them).
  auto mean_at = [&](double z, double out[3]) {
    const double u = (z - g.z_lo) / g.dz() - 0.5;
    const int i = clamped_floor(u, -1, n - 1);
    if (i < 0) {
      for (int d = 0; d < 3; ++d) out[d] = F(kRho, 0) > 0.0 ? mean[d][0] : 0.0;
      return;
    }
    if (i >= n - 1) {
      for (int d = 0; d < 3; ++d) out[d] = mean[d][n - 1];
      return;
    }
    const double t = u - i;
    const bool a = F(kRho, i) > 0.0, b = F(kRho, i + 1) > 0.0;
    for (int d = 0; d < 3; ++d) out[d] = a && b ? (1.0 - t) * mean[d][i] + t * mean[d][i + 1] : a ? mean[d][i] : mean[d][i + 1];
  };

  // Pass 2: kinetic stress about the mean field at the particle.
  for (std::size_t p = 0; p < ps.size(); ++p) {
    if (offset[p] == offset[p + 1]) continue;
    const Particle& q = ps[p];
    double vp[3];
    mean_at(q.z, vp);
    for (int d = 0; d < 3; ++d) vp[d] = q.v[d] - vp[d];
    const double mv[3] = {q.m * vp[0], q.m * vp[1], q.m * vp[2]};
    add_tensor(kKinXX, mv, vp, weights.data() + offset[p], weights.data() + offset[p + 1]);
  }

  // Contacts: force on particle 1 along the branch line (minimum image across periodic sides).
  if (contacts) {
    const Table& c = *contacts;
    const int cx1 = need(c, "x1", "contact"), cy1 = need(c, "y1", "contact"), cz1 = need(c, "z1", "contact");
    const int cx2 = need(c, "x2", "contact"), cy2 = need(c, "y2", "contact"), cz2 = need(c, "z2", "contact");
    const int cid1 = need(c, "id1", "contact"), cid2 = need(c, "id2", "contact");
    const int cfx = need(c, "fx", "contact"), cfy = need(c, "fy", "contact"), cfz = need(c, "fz", "contact");
    const Box& box = c.box;
    thread_local std::vector<Weight> lw;
    for (std::size_t r = 0; r < c.rows(); ++r) {
      ++stats.contacts;
      const std::int64_t id1 = whole_number(c.at(r, cid1), "contact's id1", c.timestep),
                         id2 = whole_number(c.at(r, cid2), "contact's id2", c.timestep);
      const std::int64_t r1 = id_to_row.row_of(id1), r2 = id_to_row.row_of(id2);
      if (r1 < 0 || r2 < 0)
        throw DumpError(fmt::format("contact frame at timestep {}: particle id {} is not in the particle frame", c.timestep,
                                    r1 < 0 ? id1 : id2));
      const Particle& p1 = ps[r1];
      const Particle& p2 = ps[r2];
      if (p1.frozen && p2.frozen) continue;
      double pos1[3] = {c.at(r, cx1), c.at(r, cy1), c.at(r, cz1)};
      double pos2[3] = {c.at(r, cx2), c.at(r, cy2), c.at(r, cz2)};
      double branch[3];  // pos1 − pos2, minimum image
      for (int d = 0; d < 3; ++d) {
        branch[d] = pos1[d] - pos2[d];
        if (box.periodic[d]) {
          const double L = box.length(d);
          branch[d] -= L * std::round(branch[d] / L);
        }
      }
      double force[3] = {c.at(r, cfx), c.at(r, cfy), c.at(r, cfz)};
      double za = pos1[2], zb = pos1[2] - branch[2];
      double arm[3] = {branch[0], branch[1], branch[2]};
      if (p1.frozen || p2.frozen) {
        // From the flowing particle's centre to the contact point.
        const double dist = std::sqrt(branch[0] * branch[0] + branch[1] * branch[1] + branch[2] * branch[2]);
        const double overlap = p1.r + p2.r - dist;
        if (p2.frozen) {
          const double to_contact = (p1.r - 0.5 * overlap) / dist;  // along −branch from particle 1
          for (int d = 0; d < 3; ++d) arm[d] = branch[d] * to_contact;
          za = pos1[2];
          zb = pos1[2] - arm[2];
        } else {
          const double to_contact = (p2.r - 0.5 * overlap) / dist;  // along +branch from particle 2
          for (int d = 0; d < 3; ++d) {
            arm[d] = -branch[d] * to_contact;  // particle 2's centre minus the contact point
            force[d] = -force[d];              // the force on particle 2
          }
          za = pos1[2] - branch[2];
          zb = za - arm[2];
        }
      }
      ++stats.contacts_used;
      lw.clear();
      line_weights(line_kernel, za, zb, g, lw);
      add_tensor(kConXX, force, arm, lw.data(), lw.data() + lw.size());
    }
  }
  return f;
}

const Tabulated<GaussKernel>& gauss_table(double width) {
  thread_local Tabulated<GaussKernel> table;  // built once per width and thread
  if (table.F.empty() || table.c != GaussKernel{width}.cutoff()) table = Tabulated<GaussKernel>(GaussKernel{width});
  return table;
}

// The Gaussian's Φ on nodes aligned with the grid's cells (GridAlignedCdf), built once per width,
// cell size and thread.
const GridAlignedCdf<GaussKernel>& aligned_gauss_table(double width, double dz) {
  thread_local GridAlignedCdf<GaussKernel> table;
  thread_local double built_width = 0.0;
  const Tabulated<GaussKernel>& plain = gauss_table(width);  // one per thread, rebuilt in place for a new width
  if (table.F.empty() || built_width != width || table.dz != dz) {
    table = GridAlignedCdf<GaussKernel>(plain, GaussKernel{width}, dz);
    built_width = width;
  }
  return table;
}

}  // namespace

void particle_weights(KernelShape shape, double width, double radius, double z, const Grid& grid, std::vector<CellWeight>& out) {
  switch (shape) {
    case KernelShape::gauss: point_weights(aligned_gauss_table(width, grid.dz()), z, grid, out); break;
    case KernelShape::lucy: point_weights(LucyKernel{width}, z, grid, out); break;
    case KernelShape::heaviside: point_weights(HeavisideKernel{width}, z, grid, out); break;
    case KernelShape::exact: point_weights(SphereKernel{radius}, z, grid, out); break;
  }
}

std::vector<double> coarse_grain_frame(const Table& t, const Table* contacts, const CoarseGrainSettings& s,
                                       FrameStats& stats) {
  const int cid = need(t, "id", "particle"), cz = need(t, "z", "particle");
  const int cx = need(t, "x", "particle"), cy = need(t, "y", "particle");
  const int cvx = need(t, "vx", "particle"), cvy = need(t, "vy", "particle"), cvz = need(t, "vz", "particle");
  int crad = t.column("radius");
  const int cdia = t.column("diameter");
  if (crad < 0 && cdia < 0) need(t, "radius", "particle");
  const int cmass = t.column("mass"), ctype = t.column("type");
  if (cmass < 0 && !(s.density > 0.0))
    throw DumpError(fmt::format("particle frame at timestep {} has no 'mass' column: give the particle density (--density)",
                                t.timestep));
  if (!s.frozen_types.empty() && ctype < 0)
    throw DumpError(fmt::format("particle frame at timestep {} has no 'type' column, needed to tell frozen particles",
                                t.timestep));
  const double area = t.box.length(0) * t.box.length(1);
  if (!(area > 0.0) || !std::isfinite(area))
    throw DumpError(fmt::format("frame at timestep {}: the box has no finite x–y area", t.timestep));

  std::vector<Particle> ps(t.rows());
  std::vector<std::pair<std::int64_t, std::int64_t>> id_rows;
  id_rows.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Particle& q = ps[r];
    q.x = t.at(r, cx);
    q.y = t.at(r, cy);
    q.z = t.at(r, cz);
    q.r = crad >= 0 ? t.at(r, crad) : 0.5 * t.at(r, cdia);
    q.vol = 4.0 / 3.0 * M_PI * q.r * q.r * q.r;
    q.m = cmass >= 0 ? t.at(r, cmass) : s.density * q.vol;
    q.v[0] = t.at(r, cvx);
    q.v[1] = t.at(r, cvy);
    q.v[2] = t.at(r, cvz);
    if (ctype >= 0) {
      const std::int64_t type = whole_number(t.at(r, ctype), "particle type", t.timestep);
      q.frozen = type >= std::numeric_limits<int>::min() && type <= std::numeric_limits<int>::max() &&
                 s.frozen_types.count(static_cast<int>(type)) > 0;
    }
    // A particle the fields cannot place or weigh is not dropped: its frame is refused (and skipped,
    // counted and said by the caller).
    for (const double v : {q.x, q.y, q.z, q.r, q.m, q.v[0], q.v[1], q.v[2]})
      if (!std::isfinite(v))
        throw DumpError(fmt::format("particle frame at timestep {}: particle id {:.0f} has a position, size, mass or velocity "
                                    "that is not a finite number", t.timestep, t.at(r, cid)));
    if (!(q.r > 0.0) || !(q.m > 0.0))
      throw DumpError(fmt::format("particle frame at timestep {}: particle id {:.0f} has a size or mass that is not positive",
                                  t.timestep, t.at(r, cid)));
    id_rows.emplace_back(whole_number(t.at(r, cid), "particle id", t.timestep), static_cast<std::int64_t>(r));
    ++stats.particles;
    if (q.frozen) {
      ++stats.frozen;
      stats.frozen_top = std::max(stats.frozen_top, q.z + q.r);
    } else {
      ++stats.flowing;
      stats.flowing_mass += q.m;
      stats.flowing_volume += q.vol;
      stats.diameter_sum += 2.0 * q.r;
    }
  }
  IdIndex id_to_row;
  id_to_row.build(std::move(id_rows), t.timestep);
  if (contacts && contacts->timestep != t.timestep)
    throw DumpError(fmt::format("contact frame at timestep {} paired with particle frame at timestep {}", contacts->timestep,
                                t.timestep));

  switch (s.shape) {
    case KernelShape::gauss: {
      const Tabulated<GaussKernel>& k = gauss_table(s.width);
      const GridAlignedCdf<GaussKernel>& aligned = aligned_gauss_table(s.width, s.grid.dz());
      return accumulate(ps, id_to_row, contacts, s, area, stats,
                        [&](const Particle&) -> const GridAlignedCdf<GaussKernel>& { return aligned; }, k);
    }
    case KernelShape::lucy: {
      const LucyKernel k{s.width};
      return accumulate(ps, id_to_row, contacts, s, area, stats, [&](const Particle&) { return k; }, k);
    }
    case KernelShape::heaviside: {
      const HeavisideKernel k{s.width};
      return accumulate(ps, id_to_row, contacts, s, area, stats, [&](const Particle&) { return k; }, k);
    }
    case KernelShape::exact:
      return accumulate(ps, id_to_row, contacts, s, area, stats, [](const Particle& q) { return SphereKernel{q.r}; },
                        DiracKernel{});
  }
  return {};
}

}  // namespace gwflow::cg
