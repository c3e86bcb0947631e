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
      e.acc_f_.assign(n, Vec3{});
      e.acc_c_.assign(n, Vec3{});
      Vec3* acc_f = e.acc_f_.data();
      Vec3* acc_c = e.acc_c_.data();
      const std::uint32_t* pi = e.nl_.pi.data();
      const std::uint32_t* pj = e.nl_.pj.data();
      if (!e.bridge_) {
        dry_block<true>(view, e, 0, np, hist_dt, acc_f, acc_c);
      } else {
        for (std::size_t k = 0; k < np; ++k) {
          Vec3 f, c;
          if (!pair<false>(view, e, k, hist_dt, f, c)) continue;
          const std::uint32_t i = pi[k], j = pj[k];
          acc_f[i] += f;
          acc_c[i] += c;
          acc_f[j] -= f;
          acc_c[j] += c;
        }
      }
      e.timers_.pair_forces += seconds_since(t0);
      t0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) finish(i, acc_f[i], acc_c[i]);
    } else {
      // One parallel region: pair terms into per-pair slots, a barrier, then each particle sums
      // its slots in a fixed order (pairs where it is second, ascending partner, then first).
      // A slot of a pair that does not interact holds zeros, so every slot can be summed.
#pragma omp parallel num_threads(nthreads)
      {
        if (!e.bridge_) {
          const std::size_t nb = (np + kBlock - 1) / kBlock;
#pragma omp for schedule(static)
          for (std::size_t b = 0; b < nb; ++b)
            dry_block<false>(view, e, b * kBlock, std::min(np, (b + 1) * kBlock), hist_dt, nullptr, nullptr);
        } else {
#pragma omp for schedule(static)
          for (std::size_t k = 0; k < np; ++k) {
            Vec3 f, c;
            pair<true>(view, e, k, hist_dt, f, c);
          }
        }
#pragma omp master
        {
          e.timers_.pair_forces += seconds_since(t0);
          t0 = Clock::now();
        }
        const Vec3* pf = e.pair_f_.data();
        const Vec3* pc = e.pair_c_.data();
#pragma omp for schedule(static)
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
          finish(i, F, c);
        }
      }
    }
    for (std::size_t gi = 0; gi < e.groups_.size(); ++gi) {  // wall forces, and driven bodies
      MotionGroup& G = e.groups_[gi];
      Vec3 sum = G.driven ? G.applied_force : Vec3{};
      for (int p : e.group_members_[gi]) sum += e.f_[p];
      G.force = sum;
    }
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
  // same. kSerial: accumulate into acc_f/acc_c in pair order (pf written, pc not); otherwise
  // write pf and pc.
  template <bool kSerial>
  void dry_block(const kernel_detail::View& v, const Engine& e, std::size_t k0, std::size_t k1,
                 double hist_dt, Vec3* acc_f, Vec3* acc_c) const {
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
        split_forces<kSerial>(v, e, idx, m, dx, dy, dz, alp, reff, hist_dt, acc_f, acc_c);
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
        store_pair<kSerial>(v, k, n, F, Ft, flags, acc_f, acc_c);
      }
    }
  }

  template <bool kSerial>
  static void store_pair(const kernel_detail::View& v, std::uint32_t k, const Vec3& n, const Vec3& F,
                         const Vec3& Ft, std::uint8_t flags, Vec3* acc_f, Vec3* acc_c) {
    const Vec3 c = cross(n, Ft);
    v.pf[k] = F;
    v.flags[k] = flags;
    if constexpr (kSerial) {
      const std::uint32_t i = v.pi[k], j = v.pj[k];
      acc_f[i] += F;
      acc_c[i] += c;
      acc_f[j] -= F;
      acc_c[j] += c;
    } else {
      v.pc[k] = c;
    }
  }

  // The forces of the m touching pairs of a block (pass 3 of dry_block) for the incremental-spring
  // tangential law, in two passes: (3a) kinematics, normal force and the spring rotated and
  // advanced; (3b) the Coulomb cap and the stores. The cap's sqrt and division then overlap
  // across pairs instead of extending one long chain per pair. The arithmetic is that of
  // dry_contact(), in the same order, so the bits are the same.
  template <bool kSerial>
  void split_forces(const kernel_detail::View& v, const Engine& e, const std::uint32_t* idx,
                    std::size_t m, const double* nx, const double* ny, const double* nz,
                    const double* alp, const double* reff, double hist_dt, Vec3* acc_f,
                    Vec3* acc_c) const {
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
      store_pair<kSerial>(v, k, n, F, Ft, flags, acc_f, acc_c);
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
