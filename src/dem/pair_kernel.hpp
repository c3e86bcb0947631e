// The engine's force pass (pairs, walls, gravity, reduction) as a template on the contact laws,
// so that a law can compile it with itself inlined in its own file. A normal law derives from
// InlinedNormalLaw<Self>; the engine calls make_kernel() once and never names a concrete law.
// Numerical kernel: the functions here are long on purpose (one pass over the pairs).
//
// Determinism: pair terms go into per-pair slots (or, on one thread, are accumulated in pair
// order), and every particle sums its terms in ascending partner order, so the bits do not
// depend on the thread count.
#pragma once
#include <chrono>
#include <cmath>
#include <memory>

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
  virtual void compute(Engine& e, double hist_dt) const = 0;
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

}  // namespace kernel_detail

template <class NL, class TL>
class PairKernel final : public ForceKernel {
 public:
  PairKernel(const NL& normal, const TL& tangential) : normal_(normal), tangential_(tangential) {}

  void compute(Engine& e, double hist_dt) const override {
    using namespace kernel_detail;
    auto t0 = Clock::now();
    const std::size_t np = e.nl_.size();
    const std::size_t n = e.x_.size();
    int nthreads = 1;
#ifdef _OPENMP
    if (np >= kParallelMin) nthreads = omp_get_max_threads();
#endif
    const int nw = static_cast<int>(e.walls_.size());
    const Vec3 g = e.cfg_.gravity;
    // Walls, gravity and external forces on top of the summed pair terms F and c (= sum n x F_t).
    auto finish = [&](std::size_t i, Vec3 F, const Vec3& c) {
      Vec3 T = e.r_[i] * c;
      for (int wi = 0; wi < nw; ++wi) {
        Vec3 Fw, Tw;
        wall_contact(e, static_cast<int>(i), wi, hist_dt, Fw, Tw);
        e.wall_force_[static_cast<std::size_t>(wi) * n + i] = Fw;
        F += Fw;
        T += Tw;
      }
      if (e.motion_[i] == static_cast<std::uint8_t>(Motion::Free)) F += e.m_[i] * g + e.f_ext_[i];
      e.f_[i] = F;
      e.t_[i] = T;
    };
    if (nthreads == 1) {
      // One thread: accumulate straight into the particles. Pairs are sorted by (i, j), so every
      // particle receives its terms in ascending partner order: the same additions, in the same
      // order, as the threaded reduction below, hence the same bits.
      e.acc_f_.assign(n, Vec3{});
      e.acc_c_.assign(n, Vec3{});
      for (std::size_t k = 0; k < np; ++k) {
        Engine::PairOut& o = e.out_[k];
        if (!pair(e, k, hist_dt, o.f, o.c)) {
          o = Engine::PairOut{};
          continue;
        }
        const std::uint32_t i = e.nl_.pi[k], j = e.nl_.pj[k];
        e.acc_f_[i] += o.f;
        e.acc_c_[i] += o.c;
        e.acc_f_[j] -= o.f;
        e.acc_c_[j] += o.c;
      }
      e.timers_.pair_forces += seconds_since(t0);
      t0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) finish(i, e.acc_f_[i], e.acc_c_[i]);
    } else {
      // One parallel region: pair terms into per-pair slots, a barrier, then each particle sums
      // its slots in a fixed order (pairs where it is second, ascending partner, then first).
#pragma omp parallel num_threads(nthreads)
      {
#pragma omp for schedule(static)
        for (std::size_t k = 0; k < np; ++k) {
          Engine::PairOut& o = e.out_[k];
          if (!pair(e, k, hist_dt, o.f, o.c)) o = Engine::PairOut{};
        }
#pragma omp master
        {
          e.timers_.pair_forces += seconds_since(t0);
          t0 = Clock::now();
        }
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          Vec3 F, c;
          for (std::uint32_t q = e.nl_.jstart[i]; q < e.nl_.jstart[i + 1]; ++q) {
            const Engine::PairOut& o = e.out_[e.nl_.jpairs[q]];
            F -= o.f;
            c += o.c;
          }
          for (std::uint32_t k = e.nl_.start[i]; k < e.nl_.start[i + 1]; ++k) {
            F += e.out_[k].f;
            c += e.out_[k].c;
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
  void dry_contact(const PairMaterial& pm, bool bridge_law, const NormalInput& in, const Vec3& n,
                   const Vec3& vt, double hist_dt, ContactHistory& h, Vec3& F, Vec3& Ft) const {
    if (in.alpha > 0.0) {
      h.flags |= ContactHistory::kTouching;
      if (bridge_law && pm.wet) h.flags |= ContactHistory::kBridge;
      const NormalForce nf = normal_.force(pm, in, h.nh);
      Vec3 spring = h.ft;
      kernel_detail::rotate_into_plane(spring, n);
      const Vec3 ft = tangential_.update(pm, nf, vt, hist_dt, spring);
      h.ft = spring;
      F = ft - nf.fn * n;
      Ft = ft;
    } else if (h.flags & ContactHistory::kTouching) {
      h.ft = {};
      h.nh = {};
      h.flags &= ~ContactHistory::kTouching;
    }
  }

  // Force on i (j gets -F) and c = n x F_t of pair k; false when the pair does not interact.
  bool pair(Engine& e, std::size_t k, double hist_dt, Vec3& F, Vec3& c) const {
    const std::uint32_t i = e.nl_.pi[k], j = e.nl_.pj[k];
    ContactHistory& h = e.hist_[k];
    const Vec3 d = min_image(e.domain_, e.x_[j] - e.x_[i]);
    const double dist2 = dot(d, d);
    const double rs = e.r_[i] + e.r_[j];
    const bool bridged = e.bridge_ && (h.flags & ContactHistory::kBridge);
    if (dist2 >= rs * rs && !bridged) {
      if (h.flags) h = ContactHistory{};
      return false;
    }
    const PairMaterial& pm = e.pair_mat_[e.mat_[i] * e.nmat_ + e.mat_[j]];
    const double dist = std::sqrt(dist2);
    const Vec3 n = d * (1.0 / dist);
    const double alpha = rs - dist;
    const double R_eff = e.r_[i] * e.r_[j] / rs;
    const Vec3 vrel = e.v_[i] - e.v_[j] + cross(e.r_[i] * e.w_[i] + e.r_[j] * e.w_[j], n);
    const double vn = dot(vrel, n);
    const Vec3 vt = vrel - vn * n;
    Vec3 Ft;
    F = {};
    dry_contact(pm, e.bridge_ != nullptr, {R_eff, alpha, vn, e.reduced_mass(i, j)}, n, vt, hist_dt, h, F, Ft);
    if (e.bridge_ && (h.flags & ContactHistory::kBridge)) {
      const double S = -alpha;
      const double R_cap = 2.0 * R_eff;
      if (S > e.bridge_->rupture_distance(R_cap, false)) {
        h.flags &= ~ContactHistory::kBridge;
      } else {
        const BridgeForce bf = e.bridge_->force({R_cap, R_eff, S, vn, vt, false});
        F += bf.fn * n + bf.ft;
        Ft += bf.ft;
      }
    }
    c = cross(n, Ft);
    return true;
  }

  void wall_contact(Engine& e, int i, int wi, double hist_dt, Vec3& F, Vec3& T) const {
    const Wall& w = e.walls_[wi];
    ContactHistory& h = e.wall_hist_[static_cast<std::size_t>(wi) * e.x_.size() + i];
    F = {};
    T = {};
    Vec3 n;      // from the particle towards the wall
    double gap;  // surface separation, m
    const Vec3 rel = e.x_[i] - w.point;
    if (w.kind == Wall::Kind::Plane) {
      gap = dot(rel, w.normal) - e.r_[i];
      n = -w.normal;
    } else {
      const Vec3 radial = rel - dot(rel, w.normal) * w.normal;
      const double rho = norm(radial);
      const Vec3 u = rho > 0.0 ? radial * (1.0 / rho) : Vec3{1, 0, 0};
      gap = w.inside ? (w.radius - rho) - e.r_[i] : (rho - w.radius) - e.r_[i];
      n = w.inside ? u : -u;
    }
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
    dry_contact(pm, e.bridge_ != nullptr, {e.r_[i], alpha, vn, e.wall_mass(i)}, n, vt, hist_dt, h, F, Ft);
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
