// The DEM engine: spheres with translation and rotation, velocity-Verlet integration, contact
// laws from the registries, cell-list + Verlet-skin neighbour search with contact history that
// survives rebuilds, periodic axes, frozen / prescribed / driven-body particles, analytic walls.
//
// Determinism: pair forces are computed once per pair into a per-pair slot, then every particle
// sums its pairs in ascending partner order. No floating-point atomics, so a run is bit-for-bit
// identical for any OpenMP thread count.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "dem/contact_law.hpp"
#include "dem/displacement_bound.hpp"
#include "dem/neighbour.hpp"
#include "dem/phase_profile.hpp"
#include "dem/thread_budget.hpp"
#include "dem/vec3.hpp"

namespace segflow::dem {

// Analytic rigid wall. Plane: `normal` points into the particles' side. Cylinder: `normal` is the
// unit axis through `point`; particles inside (a drum) or outside (a post).
struct Wall {
  enum class Kind { Plane, Cylinder } kind = Kind::Plane;
  Vec3 point, normal{0, 0, 1};
  double radius = 0.0;      // cylinder, m
  bool inside = true;       // cylinder: particles inside
  Vec3 velocity;            // surface translation velocity, m/s (the plane itself does not move)
  double omega = 0.0;       // cylinder surface spin about its axis, rad/s
  int material = 0;
};

// Surface separation of a sphere (centre x, radius r) from a wall, m; n = unit vector from the
// sphere towards the wall.
inline double wall_gap(const Wall& w, const Vec3& x, double r, Vec3& n) {
  const Vec3 rel = x - w.point;
  if (w.kind == Wall::Kind::Plane) {
    n = -w.normal;
    return dot(rel, w.normal) - r;
  }
  const Vec3 radial = rel - dot(rel, w.normal) * w.normal;
  const double rho = norm(radial);
  const Vec3 u = rho > 0.0 ? radial * (1.0 / rho) : Vec3{1, 0, 0};
  n = w.inside ? u : -u;
  return w.inside ? (w.radius - rho) - r : (rho - w.radius) - r;
}
enum class Motion : std::uint8_t {
  Free,        // integrated
  Frozen,      // fixed in space; feels forces (recorded) but never moves
  Prescribed,  // kinematics from a MotionGroup
};

// Rigid kinematics shared by a group of particles: translation plus spin about an axis.
// When `driven` is set, the group instead moves as one rigid body of mass `mass` along the axes
// in `dof` (1 = free, 0 = fixed), under its contact forces plus `applied_force` (e.g. the
// constant-pressure lid of a shear cell).
struct MotionGroup {
  Vec3 velocity;                 // m/s
  Vec3 axis_point, axis{0, 0, 1};
  double omega = 0.0;            // rad/s about `axis` through `axis_point`
  bool driven = false;
  double mass = 0.0;             // kg (driven)
  Vec3 dof{0, 0, 0};             // driven translation mask
  Vec3 applied_force;            // N (driven)
  Vec3 force;                    // summed contact force on the members (+ applied_force if driven), N
};

// Per-contact history; one per pair slot, one per (wall, particle).
struct ContactHistory {
  Vec3 ft;            // tangential force on the first body, N
  NormalHistory nh;
  std::uint32_t flags = 0;  // kTouching | kBridge
  static constexpr std::uint32_t kTouching = 1, kBridge = 2;
};

// The pair slots' contact history, split hot/cold (structure of arrays, aligned with the pair
// list): the force pass reads one flag byte for a pair that does not touch, the tangential spring
// only for one that does, and the normal-law history only if the law keeps one (Thornton).
struct PairHistories {
  std::vector<Vec3> ft;
  std::vector<NormalHistory> nh;
  std::vector<std::uint8_t> flags;
  std::size_t size() const { return flags.size(); }
  void clear() { ft.clear(); nh.clear(); flags.clear(); }
  void reserve(std::size_t n) { ft.reserve(n); nh.reserve(n); flags.reserve(n); }
  std::size_t capacity() const { return flags.capacity(); }
  void assign_zero(std::size_t n) {
    ft.assign(n, Vec3{});
    nh.assign(n, NormalHistory{});
    flags.assign(n, 0);
  }
  ContactHistory get(std::size_t k) const { return {ft[k], nh[k], flags[k]}; }
  void set(std::size_t k, const ContactHistory& h) {
    ft[k] = h.ft;
    nh[k] = h.nh;
    flags[k] = static_cast<std::uint8_t>(h.flags);
  }
  void copy(std::size_t to, const PairHistories& from, std::size_t k) {
    ft[to] = from.ft[k];
    nh[to] = from.nh[k];
    flags[to] = from.flags[k];
  }
};

struct EngineConfig {
  double dt = 0.0;                    // s; 0 = recommended_dt()
  Vec3 gravity{0, 0, -9.81};          // m/s^2
  double skin = 0.0;                  // Verlet skin, m; 0 = adaptive (Engine::adapt_skin)
  std::string normal_law = "thornton";
  std::string tangential_law = "walton_braun";
  std::string bridge_law;             // empty: dry
  ParamValues normal_params, tangential_params, bridge_params;
  double v_char = 1.0;                // characteristic impact speed for the Hertz time, m/s
  // Use one thread while the machine has no idle core (ThreadBudget); results are the same bits
  // for any thread count, so this only changes the speed.
  bool adapt_threads = false;
  // Threaded force pass: each thread owns a contiguous range of particles and the pairs whose
  // first particle it owns, accumulates its own particles directly and sums only the particles
  // with a partner in a lower range from the pair slots (owner_computes = true); or every
  // particle is summed from the slots after a barrier (false, the pass before session 9). The
  // same bits either way, and the same as one thread.
  bool owner_computes = true;
};


// Time-step estimate (documented in the notes): dt = min(0.2 t_Rayleigh, t_Hertz / 50).
//   t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)   (Rayleigh-wave transit of the smallest sphere)
//   t_H = 2.87 (m*^2 / (R* E*^2 v_char))^{1/5}        (Hertz contact time of two equal spheres)
// 0.2 t_R is the usual safe bound for dense packings (energy transfer by Rayleigh waves); 50 steps
// per binary contact keep the Hertz peak force and duration within 0.1 % (tests/dem/test_hertz).
struct TimeStep {
  double rayleigh = 0.0, hertz = 0.0, recommended = 0.0;
  static constexpr double kRayleighSafety = 0.2;
  static constexpr double kStepsPerContact = 50.0;
};
TimeStep estimate_time_step(const Material& m, double r_min, double v_char);

class Engine {
 public:
  Engine(const Domain& domain, std::vector<Material> materials, EngineConfig config);
  ~Engine();

  // --- building (before initialize()) ---
  int add_particle(const Vec3& x, double radius, int material, const Vec3& v = {},
                   const Vec3& w = {});
  int add_motion_group(const MotionGroup& g);
  void set_motion(int particle, Motion m, int group = -1);
  int add_wall(const Wall& w);
  void set_external_force(int particle, const Vec3& f) { f_ext_[particle] = f; }
  // Builds tables, neighbour list and the forces at t = 0. Returns warnings (e.g. unsafe dt).
  std::vector<std::string> initialize();

  // --- running ---
  void step();
  void run(long steps) { for (long s = 0; s < steps; ++s) step(); }

  // --- state ---
  std::size_t size() const { return x_.size(); }
  double time() const { return time_; }
  long step_count() const { return step_; }
  double dt() const { return dt_; }
  double skin() const { return skin_; }
  const TimeStep& time_step_estimate() const { return ts_; }
  const Domain& domain() const { return domain_; }
  const std::vector<Vec3>& positions() const { return x_; }
  const std::vector<Vec3>& velocities() const { return v_; }
  const std::vector<Vec3>& angular_velocities() const { return w_; }
  const std::vector<Vec3>& forces() const { return f_; }     // total force at current state, N
  const std::vector<Vec3>& torques() const { return t_; }
  const std::vector<double>& radii() const { return r_; }
  const std::vector<double>& masses() const { return m_; }
  Vec3& position(int i) { return x_[i]; }
  Vec3& velocity(int i) { return v_[i]; }
  Vec3& angular_velocity(int i) { return w_[i]; }
  Vec3& force(int i) { return f_[i]; }  // a replayed state's (SceneContext::replay)
  MotionGroup& motion_group(int g) { return groups_[g]; }
  const MotionGroup& motion_group(int g) const { return groups_[g]; }
  const std::vector<Vec3>& external_forces() const { return f_ext_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Material>& materials() const { return materials_; }
  Motion motion(int i) const { return static_cast<Motion>(motion_[i]); }
  Vec3 wall_force(int wall) const;        // total force the particles exert on a wall, N
  // Contact history of a pair (empty when the pair is not listed) / a particle-wall contact.
  std::optional<ContactHistory> pair_history(int i, int j) const;
  // Contact force on i from j (i < j: the pair's first body) in the last force pass: zero when
  // they did not interact. Includes damping and bridges. Throws if the pair is not listed.
  Vec3 pair_force(int i, int j) const;
  const ContactHistory& wall_history(int wall, int i) const {
    return wall_hist_[static_cast<std::size_t>(wall) * x_.size() + i];
  }
  int material_of(int i) const { return mat_[i]; }
  double inertia(int i) const { return 0.4 * m_[i] * r_[i] * r_[i]; }

  // Minimum-image separation x_j - x_i.
  Vec3 separation(const Vec3& xi, const Vec3& xj) const;

  // Diagnostics (not used by the integrator).
  double kinetic_energy() const;                 // translational + rotational of free particles, J
  double elastic_energy() const;                 // recoverable energy stored in contacts, J
  Vec3 momentum() const;                         // of free particles, kg m/s
  std::size_t contact_count() const;             // touching particle pairs
  // Touching partners of each particle (pairs and walls), for coordination numbers.
  std::vector<int> coordination() const;
  std::size_t pair_list_size() const { return nl_.size(); }
  long rebuild_count() const { return rebuilds_; }
  int threads() const { return threads_; }  // threads the last force pass used

  struct Timers {
    double neighbour = 0, pair_forces = 0, reduce = 0, integrate = 0;
    double force_passes = 0, force_pass_threads = 0;  // mean threads = ratio
  };
  const Timers& timers() const { return timers_; }
  void reset_timers() {
    timers_ = {};
    prof_.reset();
  }
  // Per-phase work (dem/phase_profile.hpp), collected only with SEGFLOW_DEM_PROFILE set.
  const PhaseProfile& profile() const { return prof_; }

  // --- checkpoint support (see checkpoint.hpp) ---
  struct State;  // everything needed to continue bit-for-bit
  State save_state() const;
  void restore_state(const State& s);

  const NormalContactLaw& normal_law() const { return *normal_; }
  const PairMaterial& pair_material(int ma, int mb) const { return pair_mat_[ma * nmat_ + mb]; }
  const PairMaterial& wall_material(int wall, int mp) const {
    return wall_mat_[wall * nmat_ + mp];
  }

 private:
  void rebuild_neighbours();
  Vec3 displacement_since_build(std::size_t i) const;
  void compute_forces(double hist_dt, double kick_h);
  template <class NL, class TL>
  friend class PairKernel;  // the force pass, compiled per law (dem/pair_kernel.hpp)
  // Reduced mass of a pair; a body that contact forces do not move counts as infinitely heavy.
  double reduced_mass(std::size_t i, std::size_t j) const {
    const double s = inv_mc_[i] + inv_mc_[j];
    return s > 0.0 ? 1.0 / s : m_[i] * m_[j] / (m_[i] + m_[j]);
  }
  double wall_mass(std::size_t i) const { return m_[i]; }
  void set_skin_range(double r_min, double r_max);
  void adapt_skin();
  bool integrate_first_half();  // true when the list must be rebuilt (dem/displacement_bound.hpp)
  void integrate_driven_bodies();
  void update_prescribed();
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (!domain_.periodic[a]) continue;
      const double L = domain_.hi[a] - domain_.lo[a];
      if (x[a] < domain_.lo[a]) x[a] += L;
      else if (x[a] >= domain_.hi[a]) x[a] -= L;
    }
  }

  Domain domain_;
  std::vector<Material> materials_;
  EngineConfig cfg_;
  int nmat_ = 0;
  std::vector<PairMaterial> pair_mat_, wall_mat_;
  std::unique_ptr<NormalContactLaw> normal_;
  std::unique_ptr<TangentialContactLaw> tangential_;
  std::unique_ptr<LiquidBridgeLaw> bridge_;
  std::unique_ptr<ForceKernel> kernel_;  // from normal_->make_kernel(*tangential_)
  double rupture_max_ = 0.0;  // largest bridge rupture distance in the system, m

  // particles (structure of arrays)
  std::vector<Vec3> x_, v_, w_, f_, t_, f_ext_, x_build_;
  std::vector<double> r_, m_, inv_m_, inv_I_;
  std::vector<double> inv_mc_;  // 1/m for free particles, 0 for bodies contacts do not move
  std::vector<std::uint16_t> mat_;
  std::vector<std::uint8_t> motion_;
  std::vector<std::int32_t> group_;
  std::vector<MotionGroup> groups_;
  std::vector<std::vector<int>> group_members_;

  std::vector<Wall> walls_;
  std::vector<ContactHistory> wall_hist_;  // [wall * N + i]
  std::vector<Vec3> wall_force_;           // per particle per wall, [wall * N + i] (on the particle)
  // 1 where the wall may touch the particle before the next rebuild: closer than the list reach
  // at the build, or with contact history. The rebuild test keeps every displacement below the
  // skin while there are walls, so an unmarked particle cannot reach its wall.
  std::vector<std::uint8_t> wall_near_;    // [wall * N + i]
  void mark_wall_neighbours(double reach);

  long pair_slot(int i, int j) const;  // index of pair (min, max) in nl_, -1 if not listed
  void choose_threads();               // threads_ from the policy (at most once a second)

  NeighbourList nl_, spare_;  // spare_: the previous list, whose buffers the next build reuses
  PairHistories hist_;        // aligned with nl_.pairs
  PairHistories hist_spare_;  // the previous history's buffers, reused at the next rebuild
  std::vector<std::int32_t> body_;          // rebuild scratch: rigid-body id of each particle
  // Last force pass per pair slot, zero for a pair that did not interact (a slot is only written
  // when its pair interacts or stops interacting): force on i (j gets -f), N, and c = n x F_t
  // (torque on i is R_i c and on j is R_j c; stored by the threaded path only).
  std::vector<Vec3> pair_f_, pair_c_;
  std::vector<Vec3> acc_f_, acc_c_;     // serial and owner-computes paths
  // Owner-computes partition of the threaded force pass (set at each rebuild): thread t owns
  // particles [own_[t], own_[t+1]) and the pairs whose first particle it owns; its particles with
  // a partner owned by a lower thread are listed in shared_[shared_start_[t] ..] and summed from
  // the pair slots after the barrier (shared_flag_ = 1), the others straight from its own pairs.
  std::vector<std::uint32_t> own_, shared_start_, shared_;
  std::vector<std::uint8_t> shared_flag_;
  void partition_owners(int parts);

  int threads_ = 1;             // threads of the force pass and the neighbour build
  double threads_checked_ = -1.0;  // steady-clock time of the last choose_threads, s
  ThreadBudget budget_;
  double dt_ = 0.0, time_ = 0.0, skin_ = 0.0;
  double skin_min_ = 0.0, skin_max_ = 0.0;  // range of the skin (equal when dem.skin is set)
  bool adapt_skin_ = false;
  bool has_frozen_ = false;  // frozen particles bound the displacement box at 0
  long built_at_step_ = 0;  // step of the last neighbour build
  long step_ = 0, rebuilds_ = 0;
  bool initialized_ = false;
  TimeStep ts_;
  Timers timers_;
  PhaseProfile prof_;
};

struct Engine::State {
  double time = 0.0, dt = 0.0;
  long step = 0;
  std::vector<Vec3> x, v, w, f, t;
  std::vector<Vec3> group_velocity, group_force;
  std::vector<std::uint32_t> pair_i, pair_j;
  std::vector<ContactHistory> pair_hist;
  std::vector<ContactHistory> wall_hist;
  std::vector<Vec3> wall_force;
};

}  // namespace segflow::dem
