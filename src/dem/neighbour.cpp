#include "dem/neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "dem/phase_profile.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace segflow::dem {

void NeighbourList::index_by_first(std::size_t n) {
  start.assign(n + 1, 0);
  for (auto i : pi) ++start[i + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
}

void NeighbourList::index_by_second(std::size_t n) {
  jstart.assign(n + 1, 0);
  for (auto j : pj) ++jstart[j + 1];
  for (std::size_t j = 0; j < n; ++j) jstart[j + 1] += jstart[j];
  jpairs.resize(pj.size());
  fill_.assign(jstart.begin(), jstart.end() - 1);
  for (std::size_t k = 0; k < pj.size(); ++k) jpairs[fill_[pj[k]]++] = static_cast<std::uint32_t>(k);
}

void NeighbourList::build(const Domain& dom, const std::vector<Vec3>& x,
                          const std::vector<double>& r, const std::vector<std::int32_t>& body,
                          double reach, int threads, PhaseProfile* prof) {
  double c0 = prof ? PhaseProfile::thread_cpu() : 0.0;  // start of the serial stretch
  const std::size_t n = x.size();
  double rmax = 0.0;
  for (double ri : r) rmax = std::max(rmax, ri);
  const double cut = 2.0 * rmax + reach;  // no pair beyond this can be listed
  std::array<int, 3> nc{};
  std::array<double, 3> inv_cs{};
  // Cells no smaller than the interaction range, and no more than ~4 per particle, so that a
  // sparse system in a big box does not pay for empty cells.
  const Vec3 Lb = dom.length();
  const double cell = std::max(cut, std::cbrt(Lb.x * Lb.y * Lb.z / (4.0 * std::max<std::size_t>(n, 1))));
  for (int a = 0; a < 3; ++a) {
    const double L = Lb[a];
    if (dom.periodic[a] && L < 2.0 * cut)
      throw InputError("DEM: periodic box length " + std::to_string(L) + " m on axis " +
                           std::to_string(a) + " is below twice the interaction range " +
                           std::to_string(cut) + " m (minimum image would be ambiguous)");
    nc[a] = std::max(1, std::min(1024, static_cast<int>(std::floor(L / cell))));
    inv_cs[a] = nc[a] / L;
  }
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<std::uint32_t>& cell_of = cell_of_;
  std::vector<std::uint32_t>& cell_start = cell_start_;
  std::vector<std::uint32_t>& cell_list = cell_list_;
  cell_of.resize(n);
  cell_start.assign(ncell + 1, 0);
  cell_list.resize(n);
  auto cell_coord = [&](const Vec3& p, int a) {
    int c = static_cast<int>(std::floor((p[a] - dom.lo[a]) * inv_cs[a]));
    return std::clamp(c, 0, nc[a] - 1);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell_coord(x[i], 0), cy = cell_coord(x[i], 1), cz = cell_coord(x[i], 2);
    cell_of[i] = static_cast<std::uint32_t>((cz * nc[1] + cy) * nc[0] + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  {
    fill_.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_list[fill_[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  packed_.resize(n);
  packed_body_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t j = cell_list[s];
    packed_[s] = {x[j].x, x[j].y, x[j].z, r[j]};
    packed_body_[s] = body[j];
  }
  const Packed* packed = packed_.data();
  const std::int32_t* packed_body = packed_body_.data();
  // Unique neighbour cells of every cell (a periodic axis with < 3 cells would repeat some);
  // kept between builds while the grid stays the same.
  if (nc != grid_ || dom.periodic != grid_periodic_) {
    grid_ = nc;
    grid_periodic_ = dom.periodic;
    bool may_repeat = false;  // only a periodic axis with fewer than 3 cells wraps onto itself
    for (int a = 0; a < 3; ++a) may_repeat = may_repeat || (dom.periodic[a] && nc[a] < 3);
    nb_start_.assign(ncell + 1, 0);
    nb_cells_.clear();
    nb_cells_.reserve(ncell * 27);
    for (int cz = 0; cz < nc[2]; ++cz)
      for (int cy = 0; cy < nc[1]; ++cy)
        for (int cx = 0; cx < nc[0]; ++cx) {
          const std::size_t c = (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
          const std::size_t first = nb_cells_.size();
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                int q[3] = {cx + dx, cy + dy, cz + dz};
                bool ok = true;
                for (int a = 0; a < 3; ++a) {
                  if (q[a] < 0 || q[a] >= nc[a]) {
                    if (!dom.periodic[a]) ok = false;
                    else q[a] = (q[a] + nc[a]) % nc[a];
                  }
                }
                if (!ok) continue;
                const auto id = static_cast<std::uint32_t>((q[2] * nc[1] + q[1]) * nc[0] + q[0]);
                if (!may_repeat ||
                    std::find(nb_cells_.begin() + first, nb_cells_.end(), id) == nb_cells_.end())
                  nb_cells_.push_back(id);
              }
          nb_start_[c + 1] = static_cast<std::uint32_t>(nb_cells_.size());
        }
  }
  const auto& nb_start = nb_start_;
  const auto& nb_cells = nb_cells_;

  const int nthreads = n >= kParallelMin ? std::max(1, threads) : 1;
  if (static_cast<int>(tp_.size()) < nthreads) tp_.resize(nthreads);
  if (prof) {
    prof->serial[PhaseProfile::kBuildSerial] += PhaseProfile::thread_cpu() - c0;
    if (nthreads > 1) {
      ++prof->regions;
      ++prof->barriers;
    }
  }
  // Half stencil: every unordered pair of neighbouring cells {c, cc} is scanned once, from the
  // lower cell (cc > c), and a cell with itself once (t > s); a candidate pair costs one distance
  // test and no index comparison. The pairs come out in cell order and are sorted by (i, j) below.
#pragma omp parallel num_threads(nthreads)
  {
    int tid = 0;
#ifdef _OPENMP
    tid = omp_get_thread_num();
#endif
    auto& lo = tp_[tid].lo;
    auto& hi = tp_[tid].hi;
    lo.clear();
    hi.clear();
    auto test = [&](std::uint32_t s, std::uint32_t t) {
      const Packed& a = packed[s];
      const Packed& b = packed[t];
      if (packed_body[s] != -1 && packed_body[s] == packed_body[t]) return;
      const Vec3 d = min_image(dom, Vec3{b.x - a.x, b.y - a.y, b.z - a.z});
      const double rc = a.r + b.r + reach;
      if (dot(d, d) >= rc * rc) return;
      const std::uint32_t i = cell_list[s], j = cell_list[t];
      lo.push_back(std::min(i, j));
      hi.push_back(std::max(i, j));
    };
    const double w0 = prof ? PhaseProfile::thread_cpu() : 0.0;
    // Dynamic chunks: cells are not equally full (a compressed box leaves its top cells empty;
    // static halves measured 52 against 26 us per step of scan on the benchmark box). The scan
    // order does not reach the list, which sort_pairs orders by (i, j).
#pragma omp for schedule(dynamic, 32) nowait
    for (std::size_t c = 0; c < ncell; ++c) {
      const std::uint32_t s0 = cell_start[c], s1 = cell_start[c + 1];
      if (s0 == s1) continue;
      for (std::uint32_t s = s0; s < s1; ++s)
        for (std::uint32_t t = s + 1; t < s1; ++t) test(s, t);
      for (std::uint32_t q = nb_start[c]; q < nb_start[c + 1]; ++q) {
        const std::uint32_t cc = nb_cells[q];
        if (cc <= c) continue;
        const std::uint32_t t0 = cell_start[cc], t1 = cell_start[cc + 1];
        for (std::uint32_t s = s0; s < s1; ++s)
          for (std::uint32_t t = t0; t < t1; ++t) test(s, t);
      }
    }
    if (prof) prof->add_work(PhaseProfile::kScan, tid, w0);
  }
  sort_pairs(n, nthreads, prof);
}

// Counting sort of the scanned pairs by first particle, then each row by second particle: the
// list order (i, j) is then the same for any thread count and any scan order.
void NeighbourList::sort_pairs(std::size_t n, int nthreads, PhaseProfile* prof) {
  double c0 = prof ? PhaseProfile::thread_cpu() : 0.0;
  start.assign(n + 1, 0);
  std::size_t total = 0;
  for (int t = 0; t < nthreads; ++t) {
    for (auto i : tp_[t].lo) ++start[i + 1];
    total += tp_[t].lo.size();
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  pi.resize(total);
  pj.resize(total);
  fill_.assign(start.begin(), start.end() - 1);
  for (int t = 0; t < nthreads; ++t) {
    const auto& lo = tp_[t].lo;
    const auto& hi = tp_[t].hi;
    for (std::size_t k = 0; k < lo.size(); ++k) pj[fill_[lo[k]]++] = hi[k];
  }
  if (prof) {
    prof->serial[PhaseProfile::kBuildSerial] += PhaseProfile::thread_cpu() - c0;
    if (nthreads > 1) {
      ++prof->regions;
      ++prof->barriers;
    }
  }
#pragma omp parallel num_threads(nthreads) if (nthreads > 1)
  {
  const double w0 = prof ? PhaseProfile::thread_cpu() : 0.0;
#pragma omp for schedule(static) nowait
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = pj.begin() + start[i], e = pj.begin() + start[i + 1];
    for (auto k = b; k != e; ++k) {  // insertion sort: rows hold a few to a few tens of pairs
      const std::uint32_t v = *k;
      auto m = k;
      for (; m != b && *(m - 1) > v; --m) *m = *(m - 1);
      *m = v;
    }
    std::fill(pi.begin() + start[i], pi.begin() + start[i + 1], static_cast<std::uint32_t>(i));
  }
  if (prof) prof->add_work(PhaseProfile::kRowSort, PhaseProfile::thread_id(), w0);
  }
  c0 = prof ? PhaseProfile::thread_cpu() : 0.0;
  index_by_second(n);
  if (prof) prof->serial[PhaseProfile::kBuildSerial] += PhaseProfile::thread_cpu() - c0;
}

}  // namespace segflow::dem
