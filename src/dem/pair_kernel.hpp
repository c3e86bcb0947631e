// The engine's force pass (pairs, walls, gravity, reduction) as a template on the contact laws,
// so that a law can compile it with itself inlined in its own file. A normal law derives from
// InlinedNormalLaw<Self>; the engine calls make_kernel() once and never names a concrete law.
// Numerical kernel: the functions here are long on purpose (one pass over the pairs).
//
// Determinism: pair terms go into per-pair slots (or, on one thread, are accumulated in pair
// order), and every particle sums its terms in ascending partner order, so the bits do not
// depend on the thread count.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace segflow::dem {

class ForceKernel {
 public:
  virtual ~ForceKernel() = default;
  // Forces and torques on every particle at the current state; hist_dt = 0 leaves the
  // tangential springs where they are (the pass at t = 0).
  // Forces and torques of the current positions. kick_h > 0 also applies the closing half kick
  // v += kick_h F/m, w += kick_h T/I to each free particle as soon as its sum is complete: the
  // thread that summed a particle integrates it, with no second pass over the particles.
  virtual void compute(Engine& e, double hist_dt, double kick_h) const = 0;
};

namespace kernel_detail {

// Size v to n elements, growing the capacity with headroom (no allocation in a steady state).
template <class T>
void reserve_with_headroom_n(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
  v.resize(n);
}

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Rotates the stored tangential force into the plane normal to n, keeping its magnitude. The
// plane turns by a tiny angle per step, so the rescale sqrt(|f|^2/|f_t|^2) = (1 - q)^{-1/2},
// q = (f.n)^2/|f|^2, is taken from its series (error < q^3 ~ 1e-18) unless q is large.
inline void rotate_into_plane(Vec3& ft, const Vec3& n) {
  const double m2 = dot(ft, ft);
  if (!(m2 > 0.0)) return;
  const double fn = dot(ft, n);
  ft -= fn * n;
  const double q = fn * fn / m2;
  if (q < 1e-6) ft *= 1.0 + q * (0.5 + 0.375 * q);
  else if (q < 1.0) ft *= 1.0 / std::sqrt(1.0 - q);
  else ft = {};
}

// Per-axis period of the box, hoisted out of the pair loop (the same arithmetic as min_image).
struct Periods {
  double L[3] = {0, 0, 0}, half[3] = {0, 0, 0};
  bool p[3] = {false, false, false};
  explicit Periods(const Domain& d) {
    for (int a = 0; a < 3; ++a) {
      p[a] = d.periodic[a];
      L[a] = d.hi[a] - d.lo[a];
      half[a] = 0.5 * L[a];
    }
  }
  void apply(Vec3& s) const {
    if (p[0]) { if (s.x > half[0]) s.x -= L[0]; else if (s.x < -half[0]) s.x += L[0]; }
    if (p[1]) { if (s.y > half[1]) s.y -= L[1]; else if (s.y < -half[1]) s.y += L[1]; }
    if (p[2]) { if (s.z > half[2]) s.z -= L[2]; else if (s.z < -half[2]) s.z += L[2]; }
  }
};

// A normal law without per-contact history (Hertz, hertz_damped) declares
// `static constexpr bool kNoHistory = true;`: a separating pair then leaves the (always zero)
// normal history alone.
template <class L>
constexpr bool keeps_normal_history() {
  if constexpr (requires { L::kNoHistory; }) return !L::kNoHistory;
  else return true;
}

// Raw pointers of the engine's arrays for the pair loop, taken once per force pass.
struct View {
  Periods per;
  const std::uint32_t *pi, *pj;
  const Vec3 *x, *v, *w;
  const double* r;
  const std::uint16_t* mat;
  const PairMaterial* pair_mat;
  std::size_t nmat;
  const LiquidBridgeLaw* bridge;
  std::uint8_t* flags;
  Vec3* ft;
  NormalHistory* nh;
  Vec3 *pf, *pc;
};

// The pair's material, and the relative motion at its contact along the unit normal n (from i
// towards j): the approach speed vn and the tangential velocity vt of i relative to j.
struct ContactMotion {
  const PairMaterial* pm;
  double vn;
  Vec3 vt;
};
inline ContactMotion contact_motion(const View& v, std::uint32_t i, std::uint32_t j, const Vec3& n) {
  const Vec3 vrel = v.v[i] - v.v[j] + cross(v.r[i] * v.w[i] + v.r[j] * v.w[j], n);
  const double vn = dot(vrel, n);
  return {&v.pair_mat[v.mat[i] * v.nmat + v.mat[j]], vn, vrel - vn * n};
}

}  // namespace kernel_detail

template <class NL, class TL>
class PairKernel final : public ForceKernel {
 public:
  PairKernel(const NL& normal, const TL& tangential) : normal_(normal), tangential_(tangential) {}

  void compute(Engine& e, double hist_dt, double kick_h) const override {
    using namespace kernel_detail;
    auto t0 = Clock::now();
    const std::size_t np = e.nl_.size();
    const std::size_t n = e.x_.size();
    const int nthreads = np >= kParallelMin ? e.threads_ : 1;
    e.timers_.force_passes += 1;
    e.timers_.force_pass_threads += nthreads;
    const int nw = static_cast<int>(e.walls_.size());
    const Vec3 g = e.cfg_.gravity;
    const View view{Periods(e.domain_), e.nl_.pi.data(), e.nl_.pj.data(), e.x_.data(),
                    e.v_.data(), e.w_.data(), e.r_.data(), e.mat_.data(), e.pair_mat_.data(),
                    static_cast<std::size_t>(e.nmat_), e.bridge_.get(), e.hist_.flags.data(),
                    e.hist_.ft.data(), e.hist_.nh.data(), e.pair_f_.data(), e.pair_c_.data()};
    // Walls, gravity and external forces on top of the summed pair terms F and c (= sum n x F_t).
    auto finish = [&](std::size_t i, Vec3 F, const Vec3& c) {
      Vec3 T = e.r_[i] * c;
      for (int wi = 0; wi < nw; ++wi) {
        Vec3 Fw, Tw;  // zero for a particle the wall cannot reach before the next rebuild
        if (e.wall_near_[static_cast<std::size_t>(wi) * n + i])
          wall_contact(e, static_cast<int>(i), wi, hist_dt, Fw, Tw);
        e.wall_force_[static_cast<std::size_t>(wi) * n + i] = Fw;
        F += Fw;
        T += Tw;
      }
      const bool free = e.motion_[i] == static_cast<std::uint8_t>(Motion::Free);
      if (free) F += e.m_[i] * g + e.f_ext_[i];
      e.f_[i] = F;
      e.t_[i] = T;
      if (free && kick_h > 0.0) {
        e.v_[i] += (kick_h * e.inv_m_[i]) * F;
        e.w_[i] += (kick_h * e.inv_I_[i]) * T;
      }
    };
    if (nthreads == 1) {
      // One thread: accumulate straight into the particles. Pairs are sorted by (i, j), so every
      // particle receives its terms in ascending partner order: the same additions, in the same
      // order, as the threaded reduction below, hence the same bits.
      PhaseProfile& prof = e.prof_;
      double w0 = prof.on ? PhaseProfile::thread_cpu() : 0.0;
      e.acc_f_.assign(n, Vec3{});
      e.acc_c_.assign(n, Vec3{});
      Vec3* acc_f = e.acc_f_.data();
      Vec3* acc_c = e.acc_c_.data();
      const std::uint32_t* pi = e.nl_.pi.data();
      const std::uint32_t* pj = e.nl_.pj.data();
      std::size_t touched = 0;
      if (!e.bridge_) {
        touched = dry_block<Acc::kSerial>(view, e, 0, np, hist_dt, Sink{acc_f, acc_c, 0});
      } else {
        for (std::size_t k = 0; k < np; ++k) {
          Vec3 f, c;
          if (!pair<false>(view, e, k, hist_dt, f, c)) continue;
          ++touched;
          const std::uint32_t i = pi[k], j = pj[k];
          acc_f[i] += f;
          acc_c[i] += c;
          acc_f[j] -= f;
          acc_c[j] += c;
        }
      }
      if (prof.on) {
        prof.add_work(PhaseProfile::kPairs, 0, w0);
        prof.pairs[0] += static_cast<long>(np);
        prof.touching[0] += static_cast<long>(touched);
        prof.particles[0] += static_cast<long>(n);
        w0 = PhaseProfile::thread_cpu();
      }
      e.timers_.pair_forces += seconds_since(t0);
      t0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) finish(i, acc_f[i], acc_c[i]);
      if (prof.on) prof.add_work(PhaseProfile::kFinish, 0, w0);
    } else if (e.cfg_.owner_computes && e.own_.size() == static_cast<std::size_t>(nthreads) + 1) {
      // Owner computes (Engine::partition_owners): part t owns particles [own[t], own[t+1]) and
      // the pairs whose first particle it owns, [start[own[t]], start[own[t+1]]). It accumulates
      // its pairs into acc in pair order, as the one-thread path does, except for a second body
      // of a higher part, which has its slot only. A particle whose partners all belong to the
      // same part (not shared) then has its complete sum, in the one-thread order, as soon as the
      // part's pairs are done, and is finished (walls, kick) before the barrier. A shared
      // particle has partners of a lower part: after the barrier its owner sums its slots in the
      // fixed order of the slot path below. Only shared particles are read by another part's
      // pairs, so kicking the others before the barrier changes no pair's input.
      PhaseProfile& prof = e.prof_;
      if (prof.on) {
        ++prof.regions;
        prof.barriers += 2;
      }
      reserve_with_headroom_n(e.acc_f_, n);
      reserve_with_headroom_n(e.acc_c_, n);
      Vec3* acc_f = e.acc_f_.data();
      Vec3* acc_c = e.acc_c_.data();
      const std::uint32_t* own = e.own_.data();
      const std::uint32_t* sh_start = e.shared_start_.data();  // [nthreads]: all shared particles
      const std::uint32_t* shared = e.shared_.data();
      const std::uint8_t* is_shared = e.shared_flag_.data();
      const std::uint32_t* start = e.nl_.start.data();
      const std::uint32_t* jstart = e.nl_.jstart.data();
      const std::uint32_t* jpairs = e.nl_.jpairs.data();
      const Vec3* pf = e.pair_f_.data();
      const Vec3* pc = e.pair_c_.data();
#pragma omp parallel num_threads(nthreads)
      {
        const int tid = PhaseProfile::thread_id();
        int team = 1;
#ifdef _OPENMP
        team = omp_get_num_threads();
#endif
        const int pt = tid % PhaseProfile::kMaxThreads;
        double w0 = prof.on ? PhaseProfile::thread_cpu() : 0.0;
        std::size_t listed = 0, touched = 0, finished = 0, summed = 0;
        for (int part = tid; part < nthreads; part += team) {  // one part per thread normally
          const std::uint32_t p0 = own[part], p1 = own[part + 1];
          std::fill(acc_f + p0, acc_f + p1, Vec3{});
          std::fill(acc_c + p0, acc_c + p1, Vec3{});
          const std::size_t k0 = start[p0], k1 = start[p1];
          const Sink sink{acc_f, acc_c, p1, is_shared};
          if (!e.bridge_) {
            touched += dry_block<Acc::kOwner>(view, e, k0, k1, hist_dt, sink);
          } else {
            for (std::size_t k = k0; k < k1; ++k) {
              Vec3 f, c;
              if (!pair<true>(view, e, k, hist_dt, f, c)) continue;
              ++touched;
              const std::uint32_t i = view.pi[k], j = view.pj[k];
              acc_f[i] += f;
              acc_c[i] += c;
              if (j < p1) {
                acc_f[j] -= f;
                acc_c[j] += c;
              }
            }
          }
          listed += k1 - k0;
          if (prof.on) {
            prof.add_work(PhaseProfile::kPairs, pt, w0);
            w0 = PhaseProfile::thread_cpu();
          }
          for (std::uint32_t i = p0; i < p1; ++i)
            if (!is_shared[i]) {
              finish(i, acc_f[i], acc_c[i]);
              ++finished;
            }
          if (prof.on) {
            prof.add_work(PhaseProfile::kFinish, pt, w0);
            w0 = PhaseProfile::thread_cpu();
          }
        }
#pragma omp barrier
#pragma omp master
        {
          e.timers_.pair_forces += seconds_since(t0);
          t0 = Clock::now();
        }
        if (prof.on) w0 = PhaseProfile::thread_cpu();
        // Every slot is final now, so any thread may finish any shared particle: the shared
        // particles of all parts are split evenly (the part above the first holds most of them).
        const std::size_t ns = sh_start[nthreads];
#pragma omp for schedule(static) nowait
        for (std::size_t q = 0; q < ns; ++q) {
          const std::uint32_t i = shared[q];
          Vec3 F, c;
          for (std::uint32_t r = jstart[i]; r < jstart[i + 1]; ++r) {
            const std::uint32_t k = jpairs[r];
            F -= pf[k];
            c += pc[k];
          }
          for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            F += pf[k];
            c += pc[k];
          }
          summed += jstart[i + 1] - jstart[i] + start[i + 1] - start[i];
          ++finished;
          finish(i, F, c);
        }
        if (prof.on) {
          prof.add_work(PhaseProfile::kSum, pt, w0);
          prof.pairs[pt] += static_cast<long>(listed);
          prof.touching[pt] += static_cast<long>(touched);
          prof.slots[pt] += static_cast<long>(summed);
          prof.particles[pt] += static_cast<long>(finished);
        }
      }
    } else {
      // One parallel region: pair terms into per-pair slots, a barrier, then each particle sums
      // its slots in a fixed order (pairs where it is second, ascending partner, then first).
      // A slot of a pair that does not interact holds zeros, so every slot can be summed.
      PhaseProfile& prof = e.prof_;
      if (prof.on) {
        ++prof.regions;
        prof.barriers += 2;
      }
#pragma omp parallel num_threads(nthreads)
      {
        const int tid = PhaseProfile::thread_id() % PhaseProfile::kMaxThreads;
        double w0 = prof.on ? PhaseProfile::thread_cpu() : 0.0;
        std::size_t listed = 0, touched = 0;
        if (!e.bridge_) {
          const std::size_t nb = (np + kBlock - 1) / kBlock;
#pragma omp for schedule(static) nowait
          for (std::size_t b = 0; b < nb; ++b) {
            const std::size_t k0 = b * kBlock, k1 = std::min(np, (b + 1) * kBlock);
            touched += dry_block<Acc::kSlots>(view, e, k0, k1, hist_dt, Sink{});
            listed += k1 - k0;
          }
        } else {
#pragma omp for schedule(static) nowait
          for (std::size_t k = 0; k < np; ++k) {
            Vec3 f, c;
            touched += pair<true>(view, e, k, hist_dt, f, c);
            ++listed;
          }
        }
        if (prof.on) {
          prof.add_work(PhaseProfile::kPairs, tid, w0);
          prof.pairs[tid] += static_cast<long>(listed);
          prof.touching[tid] += static_cast<long>(touched);
        }
#pragma omp barrier
#pragma omp master
        {
          e.timers_.pair_forces += seconds_since(t0);
          t0 = Clock::now();
        }
        if (prof.on) w0 = PhaseProfile::thread_cpu();
        std::size_t summed = 0, finished = 0;
        const Vec3* pf = e.pair_f_.data();
        const Vec3* pc = e.pair_c_.data();
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < n; ++i) {
          Vec3 F, c;
          for (std::uint32_t q = e.nl_.jstart[i]; q < e.nl_.jstart[i + 1]; ++q) {
            const std::uint32_t k = e.nl_.jpairs[q];
            F -= pf[k];
            c += pc[k];
          }
          for (std::uint32_t k = e.nl_.start[i]; k < e.nl_.start[i + 1]; ++k) {
            F += pf[k];
            c += pc[k];
          }
          summed += e.nl_.jstart[i + 1] - e.nl_.jstart[i] + e.nl_.start[i + 1] - e.nl_.start[i];
          ++finished;
          finish(i, F, c);
        }
        if (prof.on) {
          prof.add_work(PhaseProfile::kSum, tid, w0);
          prof.slots[tid] += static_cast<long>(summed);
          prof.particles[tid] += static_cast<long>(finished);
        }
      }
    }
    const double s0 = e.prof_.on ? PhaseProfile::thread_cpu() : 0.0;
    for (std::size_t gi = 0; gi < e.groups_.size(); ++gi) {  // wall forces, and driven bodies
      MotionGroup& G = e.groups_[gi];
      Vec3 sum = G.driven ? G.applied_force : Vec3{};
      for (int p : e.group_members_[gi]) sum += e.f_[p];
      G.force = sum;
    }
    if (e.prof_.on) e.prof_.serial[PhaseProfile::kForceSerial] += PhaseProfile::thread_cpu() - s0;
    e.timers_.reduce += seconds_since(t0);
  }

 private:
  // The dry part of a contact, shared by particle pairs and particle-wall contacts: normal force
  // from the law (updating its history), incremental tangential force in the rotated contact
  // plane, and the reset of the history when the bodies separate. Returns F (on the first body)
  // and its tangential part Ft; both are left untouched when alpha <= 0.
  template <class Flags>
  void dry_contact(const PairMaterial& pm, bool bridge_law, const NormalInput& in, const Vec3& n,
                   const Vec3& vt, double hist_dt, Vec3& hft, NormalHistory& hnh, Flags& flags,
                   Vec3& F, Vec3& Ft) const {
    if (in.alpha > 0.0) {
      flags |= ContactHistory::kTouching;
      if (bridge_law && pm.wet) flags |= ContactHistory::kBridge;
      const NormalForce nf = normal_.force(pm, in, hnh);
      Vec3 spring = hft;
      kernel_detail::rotate_into_plane(spring, n);
      const Vec3 ft = tangential_.update(pm, nf, vt, hist_dt, spring);
      hft = spring;
      F = ft - nf.fn * n;
      Ft = ft;
    } else if (flags & ContactHistory::kTouching) {
      hft = {};
      hnh = {};
      flags &= ~ContactHistory::kTouching;
    }
  }

  static constexpr std::size_t kBlock = 256;

  // What the pair loop does with a pair's force besides storing pf (and, but for kSerial, pc):
  // kSlots nothing (every particle is summed from the slots later); kSerial accumulate both
  // bodies into acc (one thread, pair order); kOwner accumulate i, and j when j < acc.hi (the
  // owner's range end; a j of a higher range is summed from its slots by its own thread).
  enum class Acc { kSlots, kSerial, kOwner };
  struct Sink {
    Vec3* f = nullptr;
    Vec3* c = nullptr;
    std::uint32_t hi = 0;
    const std::uint8_t* shared = nullptr;  // kOwner: pc is read back only for a shared body
  };

  // A pair that stopped interacting: forget its history, clear its slot.
  static void clear_slot(const kernel_detail::View& v, std::size_t k) {
    v.ft[k] = {};
    if constexpr (kernel_detail::keeps_normal_history<NL>()) v.nh[k] = {};
    v.pf[k] = {};
    v.pc[k] = {};
    v.flags[k] = 0;
  }

  // Pairs [k0, k1) of a dry system (no bridge law), in blocks of kBlock and three passes per
  // block: (1) the distance test, listing the touching pairs without a branch (and clearing the
  // slots of pairs that stopped touching), (2) distance, normal, overlap and R* of the listed
  // pairs, (3) their forces. Iterations of (1) and (2) are short and independent, so the sqrt and
  // division latencies of consecutive pairs overlap instead of chaining through one long
  // iteration. Every pair does the arithmetic of pair(), in the same order, so the bits are the
  // same. kMode: what is done with each force (Acc).
  template <Acc kMode>
  std::size_t dry_block(const kernel_detail::View& v, const Engine& e, std::size_t k0, std::size_t k1,
                        double hist_dt, const Sink& acc) const {
    std::size_t touched = 0;  // pairs that passed the distance test
    // Plain arrays (Vec3's member initialisers would zero the block at every call).
    std::uint32_t idx[kBlock];
    double dx[kBlock], dy[kBlock], dz[kBlock];  // x_j - x_i in pass 1, the unit normal after pass 2
    double d2[kBlock], rsum[kBlock], alp[kBlock], reff[kBlock];
    for (std::size_t b0 = k0; b0 < k1; b0 += kBlock) {
      const std::size_t b1 = std::min(k1, b0 + kBlock);
      std::size_t m = 0;
      for (std::size_t k = b0; k < b1; ++k) {
        const std::uint32_t i = v.pi[k], j = v.pj[k];
        Vec3 d = v.x[j] - v.x[i];
        v.per.apply(d);
        const double dist2 = dot(d, d);
        const double rs = v.r[i] + v.r[j];
        const bool touch = dist2 < rs * rs;
        idx[m] = static_cast<std::uint32_t>(k);
        dx[m] = d.x;
        dy[m] = d.y;
        dz[m] = d.z;
        d2[m] = dist2;
        rsum[m] = rs;
        m += touch;
        // One branch, almost never taken (a pair that just separated); testing `touch` alone
        // would branch on the touching pattern of the list, which is close to random.
        if ((v.flags[k] != 0) & !touch) clear_slot(v, k);
      }
      touched += m;
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t k = idx[q];
        const double ri = v.r[v.pi[k]], rj = v.r[v.pj[k]];
        const double dist = std::sqrt(d2[q]);
        const double inv = 1.0 / dist;
        dx[q] *= inv;
        dy[q] *= inv;
        dz[q] *= inv;
        alp[q] = rsum[q] - dist;
        reff[q] = ri * rj / rsum[q];
      }
      if constexpr (std::is_same_v<TL, IncrementalSpring>) {
        split_forces<kMode>(v, e, idx, m, dx, dy, dz, alp, reff, hist_dt, acc);
        continue;
      }
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t k = idx[q];
        const std::uint32_t i = v.pi[k], j = v.pj[k];
        const Vec3 n{dx[q], dy[q], dz[q]};
        const auto [pm, vn, vt] = kernel_detail::contact_motion(v, i, j, n);
        std::uint8_t flags = v.flags[k];
        Vec3 F, Ft;
        dry_contact(*pm, false, {reff[q], alp[q], vn, e.reduced_mass(i, j)}, n, vt, hist_dt, v.ft[k],
                    v.nh[k], flags, F, Ft);
        store_pair<kMode>(v, k, n, F, Ft, flags, acc);
      }
    }
    return touched;
  }

  template <Acc kMode>
  static void store_pair(const kernel_detail::View& v, std::uint32_t k, const Vec3& n, const Vec3& F,
                         const Vec3& Ft, std::uint8_t flags, const Sink& acc) {
    const Vec3 c = cross(n, Ft);
    v.pf[k] = F;
    v.flags[k] = flags;
    if constexpr (kMode == Acc::kSlots) v.pc[k] = c;
    if constexpr (kMode != Acc::kSlots) {
      const std::uint32_t i = v.pi[k], j = v.pj[k];
      // Owner: only a shared particle is summed from the slots (a j of a higher part is shared);
      // the other pc slots are never read. A pc slot is zeroed at every rebuild and when its pair
      // stops interacting, so a slot that is read holds this pass's value or zero.
      if constexpr (kMode == Acc::kOwner)
        if (acc.shared[i] | acc.shared[j]) v.pc[k] = c;
      acc.f[i] += F;
      acc.c[i] += c;
      if (kMode == Acc::kSerial || j < acc.hi) {  // owner: j of a higher range has its slot only
        acc.f[j] -= F;
        acc.c[j] += c;
      }
    }
  }

  // The forces of the m touching pairs of a block (pass 3 of dry_block) for the incremental-spring
  // tangential law, in two passes: (3a) kinematics, normal force and the spring rotated and
  // advanced; (3b) the Coulomb cap and the stores. The cap's sqrt and division then overlap
  // across pairs instead of extending one long chain per pair. The arithmetic is that of
  // dry_contact(), in the same order, so the bits are the same.
  template <Acc kMode>
  void split_forces(const kernel_detail::View& v, const Engine& e, const std::uint32_t* idx,
                    std::size_t m, const double* nx, const double* ny, const double* nz,
                    const double* alp, const double* reff, double hist_dt, const Sink& acc) const {
    double sx[kBlock], sy[kBlock], sz[kBlock], fn[kBlock], eta[kBlock];
    double tx[kBlock], ty[kBlock], tz[kBlock];
    const PairMaterial* pms[kBlock];
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t k = idx[q];
      const std::uint32_t i = v.pi[k], j = v.pj[k];
      const Vec3 n{nx[q], ny[q], nz[q]};
      const auto [pmp, vn, vt] = kernel_detail::contact_motion(v, i, j, n);
      const PairMaterial& pm = *pmp;
      pms[q] = pmp;
      tx[q] = vt.x;
      ty[q] = vt.y;
      tz[q] = vt.z;
      if (!(alp[q] > 0.0)) {  // listed as touching, but the overlap rounds to zero
        eta[q] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const NormalForce nf = normal_.force(pm, {reff[q], alp[q], vn, e.reduced_mass(i, j)}, v.nh[k]);
      Vec3 spring = v.ft[k];
      kernel_detail::rotate_into_plane(spring, n);
      tangential_.advance(pm, nf, vt, hist_dt, spring);
      sx[q] = spring.x;
      sy[q] = spring.y;
      sz[q] = spring.z;
      fn[q] = nf.fn;
      eta[q] = nf.eta_t;
    }
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t k = idx[q];
      const Vec3 n{nx[q], ny[q], nz[q]};
      std::uint8_t flags = v.flags[k];
      Vec3 F, Ft;
      if (eta[q] == eta[q]) {
        flags |= ContactHistory::kTouching;
        NormalForce nf;
        nf.fn = fn[q];
        nf.eta_t = eta[q];
        Vec3 spring{sx[q], sy[q], sz[q]};
        const Vec3 ft = IncrementalSpring::coulomb_cap(*pms[q], nf, {tx[q], ty[q], tz[q]}, spring);
        v.ft[k] = spring;
        F = ft - nf.fn * n;
        Ft = ft;
      } else if (flags & ContactHistory::kTouching) {  // as dry_contact() at zero overlap
        v.ft[k] = {};
        v.nh[k] = {};
        flags &= ~ContactHistory::kTouching;
      }
      store_pair<kMode>(v, k, n, F, Ft, flags, acc);
    }
  }

  // Force on i (j gets -F) and c = n x F_t of pair k; false when the pair does not interact.
  // The slot's stored force (and, with kStoreC, c) is written when the pair interacts and zeroed
  // when it stops, so a slot of a pair that does not interact always holds zeros.
  template <bool kStoreC>
  bool pair(const kernel_detail::View& v, const Engine& e, std::size_t k, double hist_dt, Vec3& F,
            Vec3& c) const {
    const std::uint32_t i = v.pi[k], j = v.pj[k];
    std::uint8_t flags = v.flags[k];  // a local copy: a store through uint8_t* may alias anything
    Vec3 d = v.x[j] - v.x[i];
    v.per.apply(d);
    const double dist2 = dot(d, d);
    const double ri = v.r[i], rj = v.r[j];
    const double rs = ri + rj;
    const bool bridged = v.bridge && (flags & ContactHistory::kBridge);
    if (dist2 >= rs * rs && !bridged) {
      if (flags) clear_slot(v, k);
      return false;
    }
    const double dist = std::sqrt(dist2);
    const Vec3 n = d * (1.0 / dist);
    const double alpha = rs - dist;
    const double R_eff = ri * rj / rs;
    const auto [pmp, vn, vt] = kernel_detail::contact_motion(v, i, j, n);
    Vec3 Ft;
    F = {};
    dry_contact(*pmp, v.bridge != nullptr, {R_eff, alpha, vn, e.reduced_mass(i, j)}, n, vt, hist_dt,
                v.ft[k], v.nh[k], flags, F, Ft);
    if (v.bridge && (flags & ContactHistory::kBridge)) {
      const double S = -alpha;
      const double R_cap = 2.0 * R_eff;
      if (S > v.bridge->rupture_distance(R_cap, false)) {
        flags &= ~ContactHistory::kBridge;
      } else {
        const BridgeForce bf = v.bridge->force({R_cap, R_eff, S, vn, vt, false});
        F += bf.fn * n + bf.ft;
        Ft += bf.ft;
      }
    }
    c = cross(n, Ft);
    v.pf[k] = F;
    if constexpr (kStoreC) v.pc[k] = c;
    v.flags[k] = flags;
    return true;
  }

  void wall_contact(Engine& e, int i, int wi, double hist_dt, Vec3& F, Vec3& T) const {
    const Wall& w = e.walls_[wi];
    ContactHistory& h = e.wall_hist_[static_cast<std::size_t>(wi) * e.x_.size() + i];
    F = {};
    T = {};
    Vec3 n;                                          // from the particle towards the wall
    const double gap = wall_gap(w, e.x_[i], e.r_[i], n);  // surface separation, m
    const bool bridged = e.bridge_ && (h.flags & ContactHistory::kBridge);
    if (gap >= 0.0 && !bridged) {
      if (h.flags) h = ContactHistory{};
      return;
    }
    const PairMaterial& pm = e.wall_mat_[static_cast<std::size_t>(wi) * e.nmat_ + e.mat_[i]];
    const Vec3 contact = e.x_[i] + e.r_[i] * n;
    Vec3 vwall = w.velocity;
    if (w.kind == Wall::Kind::Cylinder && w.omega != 0.0)
      vwall += w.omega * cross(w.normal, contact - w.point);
    const Vec3 vrel = e.v_[i] - vwall + cross(e.r_[i] * e.w_[i], n);
    const double vn = dot(vrel, n);
    const Vec3 vt = vrel - vn * n;
    const double alpha = -gap;
    Vec3 Ft;
    dry_contact(pm, e.bridge_ != nullptr, {e.r_[i], alpha, vn, e.wall_mass(i)}, n, vt, hist_dt,
                h.ft, h.nh, h.flags, F, Ft);
    if (e.bridge_ && (h.flags & ContactHistory::kBridge)) {
      if (gap > e.bridge_->rupture_distance(e.r_[i], true)) {
        h.flags &= ~ContactHistory::kBridge;
      } else {
        const BridgeForce bf = e.bridge_->force({e.r_[i], e.r_[i], gap, vn, vt, true});
        F += bf.fn * n + bf.ft;
        Ft += bf.ft;
      }
    }
    T = e.r_[i] * cross(n, Ft);
  }

  const NL& normal_;
  const TL& tangential_;
};

// Base of a normal law whose pair loop is compiled with the law inlined (`Self` is the law; it
// defines force() and stored_energy() as `final`). The tangential law is inlined too when it is
// of the incremental-spring form.
template <class Self>
class InlinedNormalLaw : public NormalContactLaw {
 public:
  std::unique_ptr<ForceKernel> make_kernel(const TangentialContactLaw& t) const override {
    const Self& self = static_cast<const Self&>(*this);
    if (const IncrementalSpring* s = t.as_incremental_spring())
      return std::make_unique<PairKernel<Self, IncrementalSpring>>(self, *s);
    return std::make_unique<PairKernel<Self, TangentialContactLaw>>(self, t);
  }
};

}  // namespace segflow::dem
