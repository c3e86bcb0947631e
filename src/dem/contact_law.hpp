// Contact laws of the DEM engine: the interfaces that src/dem/contact/*.cpp implement, the
// material data they read, and one name -> factory registry per kind of law (normal,
// tangential, liquid bridge), the same Registry template as the continuum closures.
//
// Fast path: a normal law derived from InlinedNormalLaw<Self> (dem/pair_kernel.hpp) compiles the
// engine's pair loop with itself inlined, in its own file; a tangential law of the incremental
// spring form declares it through as_incremental_spring() and is then inlined too. The engine
// only asks the law for its kernel, so it never names (or includes) a concrete law.
#pragma once
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "core/registry.hpp"
#include "dem/vec3.hpp"

namespace segflow::dem {

// Bulk properties of one material. E = +inf makes a rigid body (walls).
struct Material {
  std::string name;
  double E = 7.0e10;     // Young's modulus, Pa
  double nu = 0.3;       // Poisson's ratio, -
  double rho = 2500.0;   // density, kg/m^3
  double yield_stress = std::numeric_limits<double>::infinity();  // limiting contact pressure p_y, Pa
  double mu = 0.5;       // Coulomb sliding friction, -
  bool wet = false;      // carries liquid: forms bridges on contact
  double G() const { return E / (2.0 * (1.0 + nu)); }
};

// Combined properties of a contact pair (Hertz/Mindlin effective moduli).
struct PairMaterial {
  double E_star = 0.0;  // 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2, Pa
  double G_star = 0.0;  // 1/G* = (2-nu1)/G1 + (2-nu2)/G2, Pa (Mindlin: k_t = 8 G* a)
  double yield_stress = std::numeric_limits<double>::infinity();  // the softer of the two, Pa
  double mu = 0.0;      // the smaller of the two (the slipperier surface limits), -
  bool wet = false;     // either surface wet
};
PairMaterial combine(const Material& a, const Material& b);

// Per-contact history of the normal law (Thornton: the elastic unloading curve in use).
struct NormalHistory {
  double alpha_max = 0.0;  // largest overlap reached, m
  double f_max = 0.0;      // force at alpha_max, N
  double alpha_res = 0.0;  // overlap at which the unloading curve reaches zero force, m
  double r_p = 0.0;        // curvature radius of the unloading curve, m (0: not loaded yet)
};

// What a normal law sees of a contact. m_eff is the reduced mass (kg); a body that does not move
// under contact forces (frozen, prescribed, wall) counts as infinitely heavy.
struct NormalInput {
  double R = 0.0;      // effective radius R* (m); the sphere's radius against a wall
  double alpha = 0.0;  // overlap (m), > 0
  double vn = 0.0;     // approach speed (m/s), > 0 when closing
  double m_eff = 0.0;  // reduced mass (kg)
};
struct NormalForce {
  double fn = 0.0;     // normal force on the bodies (N), > 0 repulsive; may include damping
  double a = 0.0;      // contact radius (m), for the tangential stiffness
  double eta_t = 0.0;  // tangential damping coefficient the law asks for (N s/m); 0 = none
};

class TangentialContactLaw;
class ForceKernel;  // the engine's pair loop with the laws inlined (dem/pair_kernel.hpp)

class NormalContactLaw {
 public:
  virtual ~NormalContactLaw() = default;
  // Normal force at overlap in.alpha > 0; updates the history.
  virtual NormalForce force(const PairMaterial& m, const NormalInput& in, NormalHistory& h) const = 0;
  // Recoverable elastic energy (J) stored at overlap alpha.
  virtual double stored_energy(const PairMaterial& m, double R, double alpha,
                               const NormalHistory& h) const = 0;
  // The pair loop for this law with tangential law `t`. The default calls both laws through
  // their virtual interface; InlinedNormalLaw<Self> overrides it with an inlined loop.
  virtual std::unique_ptr<ForceKernel> make_kernel(const TangentialContactLaw& t) const;
};

// The incremental-spring form of tangential law: F_t^N = F_t^{N-1} - k G* a Ds with a Coulomb
// cap mu F_n, plus an optional viscous term -eta_t v_t inside the cap (the normal law sets
// eta_t). The spring part is the history; the cap rescales the spring so that spring - eta_t v_t
// sits on the cone (as LAMMPS `tangential mindlin` does). A capability, not a law: a tangential
// law of this form returns one from as_incremental_spring() and the engine inlines it.
struct IncrementalSpring {
  double k_factor = 8.0;  // k_t = k_factor G* a (Mindlin no-slip: 8)
  // Returns the tangential force on particle i (N) and advances the stored spring force
  // (already rotated into the current contact plane) over the step dt at tangential velocity vt.
  Vec3 update(const PairMaterial& m, const NormalForce& nf, const Vec3& vt, double dt, Vec3& spring) const {
    advance(m, nf, vt, dt, spring);
    return coulomb_cap(m, nf, vt, spring);
  }
  // The two halves of update(), so that a pair loop can run them in separate passes.
  void advance(const PairMaterial& m, const NormalForce& nf, const Vec3& vt, double dt, Vec3& spring) const {
    spring -= (k_factor * m.G_star * nf.a) * (vt * dt);
  }
  static Vec3 coulomb_cap(const PairMaterial& m, const NormalForce& nf, const Vec3& vt, Vec3& spring) {
    const double cap = m.mu * std::abs(nf.fn);  // damping can make F_n slightly attractive
    if (nf.eta_t == 0.0) {
      const double f2 = dot(spring, spring);
      // Scaled by 1 when it sticks (exact), so there is no branch on the stick/slip pattern.
      const double scale = f2 > cap * cap ? cap / std::sqrt(f2) : 1.0;
      spring *= scale;
      return spring;
    }
    Vec3 f = spring - nf.eta_t * vt;
    const double f2 = dot(f, f);
    if (f2 > cap * cap) {
      f *= f2 > 0.0 && cap > 0.0 ? cap / std::sqrt(f2) : 0.0;
      spring = f + nf.eta_t * vt;
    }
    return f;
  }
};

class TangentialContactLaw {
 public:
  virtual ~TangentialContactLaw() = default;
  // Returns the tangential force on particle i (N) and advances the stored spring force (already
  // rotated into the current contact plane) over the step dt at tangential velocity vt (m/s).
  virtual Vec3 update(const PairMaterial& m, const NormalForce& nf, const Vec3& vt, double dt,
                      Vec3& spring) const = 0;
  // Non-null when the law is of the incremental-spring form (then the engine inlines it).
  virtual const IncrementalSpring* as_incremental_spring() const { return nullptr; }
};

struct BridgeInput {
  double R_cap = 0.0;  // radius entering the capillary law (m): 2R* sphere-sphere, R wall
  double R_eff = 0.0;  // R* = R1 R2/(R1+R2) (m), R for a wall: exact Reynolds lubrication
  double S = 0.0;      // surface separation (m), <= 0 while the solids touch
  double vn = 0.0;     // approach speed (m/s), > 0 when closing
  Vec3 vt;             // tangential velocity of i relative to j at the contact (m/s)
  bool wall = false;   // sphere-plane coefficients
};
struct BridgeForce {
  double fn = 0.0;  // force on i along +n (towards j), N: capillary attraction minus lubrication
  Vec3 ft;          // tangential viscous force on i, N
};

class LiquidBridgeLaw {
 public:
  virtual ~LiquidBridgeLaw() = default;
  virtual double rupture_distance(double R_cap, bool wall) const = 0;  // m
  virtual BridgeForce force(const BridgeInput& in) const = 0;
};

using NormalLawRegistry = Registry<NormalContactLaw>;
using TangentialLawRegistry = Registry<TangentialContactLaw>;
using BridgeLawRegistry = Registry<LiquidBridgeLaw>;

}  // namespace segflow::dem
