// Engine-level properties: conservation in an elastic frictionless gas, bit-for-bit
// reproducibility across thread counts, checkpoint/restart identity, periodic images.
#include <gtest/gtest.h>
#include <unistd.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "dem/checkpoint.hpp"
#include "dem/engine.hpp"

using namespace segflow::dem;

namespace {

// Uniform [0,1) from the standard-specified mt19937_64 bits (the std distributions are
// implementation-defined, these are not).
struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double operator()() { return (g() >> 11) * 0x1.0p-53; }
};

// n spheres on a jittered cubic lattice in a periodic cube at solid fraction phi, random
// velocities with zero mean (and random spins when `spin`).
std::unique_ptr<Engine> gas(int n_side, double phi, double d, const Material& m, EngineConfig cfg,
                            std::uint64_t seed, bool spin, double poly = 0.0) {
  const int n = n_side * n_side * n_side;
  const double L = std::cbrt(n * M_PI * d * d * d / 6.0 / phi);
  Domain dom;
  dom.lo = {0, 0, 0};
  dom.hi = {L, L, L};
  dom.periodic = {true, true, true};
  auto e = std::make_unique<Engine>(dom, std::vector<Material>{m}, cfg);
  Rng rng(seed);
  const double a = L / n_side;
  std::vector<Vec3> v(n);
  Vec3 mean;
  for (auto& vi : v) {
    vi = {rng() - 0.5, rng() - 0.5, rng() - 0.5};
    mean += vi;
  }
  mean *= 1.0 / n;
  int k = 0;
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      for (int l = 0; l < n_side; ++l, ++k) {
        const double di = d * (1.0 - poly * rng());
        const double jit = 0.5 * (a - d);
        Vec3 x{(i + 0.5) * a + jit * (rng() - 0.5), (j + 0.5) * a + jit * (rng() - 0.5),
               (l + 0.5) * a + jit * (rng() - 0.5)};
        Vec3 w = spin ? Vec3{rng() - 0.5, rng() - 0.5, rng() - 0.5} * (2.0 / d) : Vec3{};
        e->add_particle(x, 0.5 * di, 0, (v[k] - mean) * 2.0, w);
      }
  return e;
}

Material soft(double mu) {
  Material m;
  m.name = "soft";
  m.E = 1.0e6;
  m.nu = 0.3;
  m.rho = 1000.0;
  m.mu = mu;
  return m;
}

double total_energy(const Engine& e) { return e.kinetic_energy() + e.elastic_energy(); }

}  // namespace

// Elastic frictionless gas: total energy (kinetic + Hertz elastic) is conserved by velocity
// Verlet up to its O(dt^2) error, here at t_Hertz/50; a head-on Hertz impact at that step keeps
// energy to |1 - e^2| ~ 5e-5 (test_impact), and each particle collides ~10 times, so the bound
// 1e-3 on the relative drift has a factor ~2 of margin. Halving dt must cut the drift ~4x
// (second order; >= 2.5x asserted to allow for the chaotic divergence of the two runs).
// Momentum: every pair force is applied as +f and -f, so it is conserved to round-off.
TEST(Conservation, ElasticFrictionlessGas) {
  double drift[2];
  for (int pass = 0; pass < 2; ++pass) {
    EngineConfig cfg;
    cfg.gravity = {};
    cfg.normal_law = "hertz";
    cfg.v_char = 2.0;
    auto e = gas(8, 0.15, 1e-3, soft(0.0), cfg, 42, true);
    e->initialize();
    if (pass == 1) {
      EngineConfig c2 = cfg;
      c2.dt = 0.5 * e->dt();
      e = gas(8, 0.15, 1e-3, soft(0.0), c2, 42, true);
      e->initialize();
    }
    const double E0 = total_energy(*e);
    const Vec3 P0 = e->momentum();
    double pscale = 0;
    for (std::size_t i = 0; i < e->size(); ++i) pscale += e->masses()[i] * norm(e->velocities()[i]);
    const double T = 4000 * (pass == 0 ? e->dt() : 2 * e->dt());
    double max_dev = 0, max_dp = 0;
    while (e->time() < T) {
      e->run(50);
      max_dev = std::max(max_dev, std::abs(total_energy(*e) / E0 - 1));
      max_dp = std::max(max_dp, norm(e->momentum() - P0) / pscale);
    }
    drift[pass] = max_dev;
    std::printf("gas dt=%.3e: %zu particles, %zu contacts now, max |dE/E| %.3e, max |dP|/sum m|v| %.3e\n",
                e->dt(), e->size(), e->contact_count(), max_dev, max_dp);
    EXPECT_LT(max_dev, 1e-3);
    EXPECT_LT(max_dp, 1e-13);
  }
  EXPECT_GT(drift[0] / drift[1], 2.5);
}

namespace {
// Frictional, plastic, wet, polydisperse spheres falling onto a plane in a box periodic in x and
// y: exercises every force path (Thornton, Walton-Braun, bridges, walls, rebuilds).
// wet = false: the same bed dry (no bridge law); owner: EngineConfig::owner_computes.
std::unique_ptr<Engine> settling_bed(bool wet = true, bool owner = true) {
  Material m = soft(0.4);
  m.E = 5.0e6;
  m.yield_stress = 2.0e5;
  m.wet = wet;
  EngineConfig cfg;
  cfg.gravity = {0.3, 0.0, -9.81};
  cfg.normal_law = "thornton";
  if (wet) {
    cfg.bridge_law = "mikami";
    cfg.bridge_params.set("viscosity", 1e-3);
  }
  cfg.v_char = 1.0;
  cfg.owner_computes = owner;
  auto e = gas(10, 0.2, 1e-3, m, cfg, 7, true, 0.15);
  Wall floor;
  floor.point = {0, 0, 0.0};
  floor.normal = {0, 0, 1};
  e->add_wall(floor);
  return e;
}
}  // namespace

// Same case, 1 and 2 threads: identical to the last bit (pair forces are summed per particle in a
// fixed order, no floating-point atomics).
TEST(Determinism, BitIdenticalAcrossThreadCounts) {
  std::vector<Vec3> x[2], v[2], w[2];
  const int saved = omp_get_max_threads();
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    auto e = settling_bed();
    e->initialize();
    e->run(800);
    x[t] = e->positions();
    v[t] = e->velocities();
    w[t] = e->angular_velocities();
    if (t == 0) std::printf("bed: %zu contacts, %ld rebuilds\n", e->contact_count(), e->rebuild_count());
    EXPECT_GT(e->contact_count(), 50u);
  }
  omp_set_num_threads(saved);
  for (std::size_t i = 0; i < x[0].size(); ++i) {
    ASSERT_TRUE(x[0][i] == x[1][i]) << i;
    ASSERT_TRUE(v[0][i] == v[1][i]) << i;
    ASSERT_TRUE(w[0][i] == w[1][i]) << i;
  }
}

// The threaded force pass in both forms (owner computes, the default, and the slot pass) with 2
// and 3 threads gives the one-thread bits, dry (the blocked pair loop, the incremental spring
// split at the Coulomb cap) and wet (the per-pair loop with bridges). 3 threads make uneven
// particle ranges and shared particles at two range boundaries.
TEST(Determinism, ForcePassesAndThreadCountsGiveTheOneThreadBits) {
  const int saved = omp_get_max_threads();
  for (bool wet : {false, true}) {
    std::vector<Vec3> x0, v0, w0;
    for (int threads : {1, 2, 3})
      for (bool owner : {true, false}) {
        if (threads == 1 && !owner) continue;
        omp_set_num_threads(threads);
        auto e = settling_bed(wet, owner);
        e->initialize();
        e->run(600);
        EXPECT_GT(e->contact_count(), 50u);
        EXPECT_EQ(e->threads(), threads);
        if (threads == 1) {
          x0 = e->positions();
          v0 = e->velocities();
          w0 = e->angular_velocities();
          continue;
        }
        bool same = true;
        for (std::size_t i = 0; i < x0.size() && same; ++i)
          same = x0[i] == e->positions()[i] && v0[i] == e->velocities()[i] &&
                 w0[i] == e->angular_velocities()[i];
        EXPECT_TRUE(same) << (wet ? "wet" : "dry") << ", " << threads << " threads, "
                          << (owner ? "owner" : "slots") << " pass";
      }
  }
  omp_set_num_threads(saved);
}

// Run to 2N straight, or to N, checkpoint to HDF5, rebuild the case, restore and run N more: the
// states at 2N are bit-for-bit equal (contact history, forces and driven state are saved).
TEST(Restart, CheckpointAtNGivesIdenticalStateAt2N) {
  const long N = 800;
  auto a = settling_bed();
  a->initialize();
  a->run(N);
  const auto path = (std::filesystem::temp_directory_path() / ("segflow_dem_restart_test_" + std::to_string(::getpid()) + ".h5")).string();
  write_checkpoint(*a, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  a->run(N);
  auto b = settling_bed();
  b->initialize();
  read_checkpoint(*b, path);
  EXPECT_EQ(b->step_count(), N);
  b->run(N);
  EXPECT_EQ(b->step_count(), 2 * N);
  EXPECT_EQ(a->time(), b->time());
  std::size_t bridged = 0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ASSERT_TRUE(a->positions()[i] == b->positions()[i]) << i;
    ASSERT_TRUE(a->velocities()[i] == b->velocities()[i]) << i;
    ASSERT_TRUE(a->angular_velocities()[i] == b->angular_velocities()[i]) << i;
    if (a->wall_history(0, static_cast<int>(i)).flags) ++bridged;
  }
  std::printf("restart: %zu contacts, %zu wall contacts/bridges at 2N\n", a->contact_count(), bridged);
  EXPECT_GT(a->contact_count(), 50u);
  std::filesystem::remove(path);
}

// A checkpoint from another case is refused with a clear error.
TEST(Restart, MismatchedCheckpointIsRejected) {
  auto a = settling_bed();
  a->initialize();
  const auto path = (std::filesystem::temp_directory_path() / ("segflow_dem_restart_mismatch_" + std::to_string(::getpid()) + ".h5")).string();
  write_checkpoint(*a, path);
  EngineConfig cfg;
  cfg.normal_law = "hertz";
  auto b = gas(4, 0.1, 1e-3, soft(0.0), cfg, 1, false);
  b->initialize();
  EXPECT_THROW(read_checkpoint(*b, path), segflow::InputError);
  std::filesystem::remove(path);
}

// Two spheres touching across the periodic boundary of x interact exactly like an interior pair.
TEST(Periodic, ContactAcrossTheBoundaryEqualsInteriorContact) {
  double f[2];
  for (int across = 0; across < 2; ++across) {
    Domain dom;
    dom.lo = {0, 0, 0};
    dom.hi = {0.02, 0.02, 0.02};
    dom.periodic = {true, true, true};
    EngineConfig cfg;
    cfg.gravity = {};
    cfg.normal_law = "hertz";
    Engine e(dom, {soft(0.0)}, cfg);
    const double r = 1e-3, ov = 1e-5;
    const double x0 = across ? 0.02 - r + 0.5 * ov : 0.01 - r + 0.5 * ov;
    const double x1 = across ? r - 0.5 * ov : 0.01 + r - 0.5 * ov;
    e.add_particle({x0, 0.01, 0.01}, r, 0);
    e.add_particle({x1, 0.01, 0.01}, r, 0);
    e.initialize();
    f[across] = e.forces()[0].x;
  }
  const double Es = 1e6 / (2 * (1 - 0.09));
  const double F = 4.0 / 3.0 * Es * std::sqrt(0.5e-3) * std::pow(1e-5, 1.5);
  EXPECT_NEAR(-f[0] / F, 1.0, 1e-9);  // Hertz, overlap known to round-off
  EXPECT_NEAR(f[1] / f[0], 1.0, 1e-9);
}

// A sphere resting under gravity inside a drum (cylinder wall, axis along y) and on top of a
// post (outside of a cylinder) settles at the static Hertz overlap (3 m g / (4 E* sqrt(R)))^{2/3}
// (the wall contact uses R* = R): checks the cylinder geometry and normal. Friction-free and
// elastic, so the sphere oscillates about equilibrium with amplitude set by its start; it starts
// at the static overlap, so the force stays m g to the O(dt^2) error of one Verlet step.
TEST(Walls, SphereRestsInsideAndOnCylinderAtStaticHertzOverlap) {
  for (bool inside : {true, false}) {
    Material m = soft(0.0);
    Material rigid = m;
    rigid.E = std::numeric_limits<double>::infinity();
    Domain dom;
    dom.lo = {-0.1, -0.1, -0.1};
    dom.hi = {0.1, 0.1, 0.1};
    EngineConfig cfg;
    cfg.normal_law = "hertz";
    cfg.gravity = {0, 0, -9.81};
    Engine e(dom, {m, rigid}, cfg);
    Wall w;
    w.kind = Wall::Kind::Cylinder;
    w.point = {0, 0, 0};
    w.normal = {0, 1, 0};
    w.radius = 0.05;
    w.inside = inside;
    w.material = 1;
    e.add_wall(w);
    const double r = 1e-3, mass = 4.0 / 3.0 * M_PI * r * r * r * m.rho;
    const double Es = m.E / (1 - m.nu * m.nu);
    const double a0 = std::pow(3.0 * mass * 9.81 / (4.0 * Es * std::sqrt(r)), 2.0 / 3.0);
    const double z = inside ? -(0.05 - r + a0) : 0.05 + r - a0;
    e.add_particle({0, 0.01, z}, r, 0);
    e.initialize();
    e.run(200);
    EXPECT_NEAR(e.positions()[0].z, z, 1e-3 * a0) << inside;  // stays at rest
    EXPECT_NEAR(e.wall_force(0).z / (-mass * 9.81), 1.0, 1e-3) << inside;
    EXPECT_EQ(e.coordination()[0], 1);
  }
}

// A driven body (the constant-pressure lid of a shear cell): one particle in a group of mass M,
// free along z only, pushed down by an applied force F onto a rigid plane. It must settle where
// the Hertz force balances F, alpha = (3 F / (4 E* sqrt(R)))^{2/3}, whatever the particle's own
// mass, and must not move along x even under a sideways gravity (dof = 0, gravity is not applied
// to group members). Started 20 % short of alpha with no damping, it oscillates about the balance
// point; with F ~ alpha^{3/2} a zero mean force needs <x> = -<x^2>/4 (x = alpha/alpha_eq - 1),
// i.e. -0.5 % for an amplitude of 0.2: 2 % is asserted on the time average over 50 periods.
TEST(DrivenBody, LidSettlesWhereHertzForceBalancesAppliedForce) {
  Material m = soft(0.3);
  Material rigid = m;
  rigid.E = std::numeric_limits<double>::infinity();
  Domain dom;
  dom.lo = {-0.01, -0.01, -0.01};
  dom.hi = {0.01, 0.01, 0.01};
  EngineConfig cfg;
  cfg.normal_law = "hertz";
  cfg.gravity = {5.0, 0, 0};
  Engine e(dom, {m, rigid}, cfg);
  Wall w;
  w.material = 1;
  e.add_wall(w);
  const double r = 1e-3, F = 0.01, M = 0.01;
  MotionGroup lid;
  lid.driven = true;
  lid.mass = M;
  lid.dof = {0, 0, 1};
  lid.applied_force = {0, 0, -F};
  const int g = e.add_motion_group(lid);
  const double Es = m.E / (1 - m.nu * m.nu);
  const double a = std::pow(3.0 * F / (4.0 * Es * std::sqrt(r)), 2.0 / 3.0);
  e.set_motion(e.add_particle({0, 0, r - 0.8 * a}, r, 0), Motion::Prescribed, g);
  e.initialize();
  // Period of small oscillations 2 pi / sqrt(k/M), k = dF/dalpha = 1.5 F / a.
  const double period = 2 * M_PI / std::sqrt(1.5 * F / a / M);
  const long steps = static_cast<long>(50 * period / e.dt());
  double mean = 0;
  for (long s = 0; s < steps; ++s) {
    e.step();
    mean += r - e.positions()[0].z;
  }
  mean /= steps;
  EXPECT_NEAR(mean / a, 1.0, 0.02);
  EXPECT_EQ(e.positions()[0].x, 0.0);
  EXPECT_EQ(e.motion_group(g).velocity.x, 0.0);
}

// The default step is min(0.2 t_Rayleigh, t_Hertz/50); a user step above it runs but warns.
TEST(TimeStep, DefaultIsSafeAndUnsafeOverrideWarns) {
  const Material m = soft(0.3);
  const double r = 1e-3;
  const TimeStep ts = estimate_time_step(m, r, 1.0);
  const double tR = M_PI * r * std::sqrt(m.rho / m.G()) / (0.1631 * m.nu + 0.8766);
  EXPECT_NEAR(ts.rayleigh / tR, 1.0, 1e-12);
  EXPECT_EQ(ts.recommended, std::min(0.2 * ts.rayleigh, ts.hertz / 50.0));
  for (double factor : {0.5, 3.0}) {
    EngineConfig cfg;
    cfg.dt = factor * ts.recommended;
    cfg.v_char = 1.0;
    Domain dom;
    dom.lo = {-0.01, -0.01, -0.01};
    dom.hi = {0.01, 0.01, 0.01};
    Engine e(dom, {m}, cfg);
    e.add_particle({0, 0, 0}, r, 0);
    const auto w = e.initialize();
    EXPECT_EQ(e.dt(), cfg.dt);
    EXPECT_EQ(w.size(), factor > 1 ? 1u : 0u);
    if (!w.empty()) EXPECT_NE(w[0].find("exceeds the recommended"), std::string::npos);
  }
}

// A sphere dropped head-on onto a frozen sphere: the frozen one never moves, feels exactly minus
// the force on the mover at every step, and the elastic bounce has the Hertz contact time of a
// sphere on an immovable sphere (m* = m, R* = R/2) within 1 % (t_Hertz/50, as in test_impact).
TEST(Frozen, FrozenSphereIsImmovableAndRecordsTheReaction) {
  const Material m = soft(0.0);
  Domain dom;
  dom.lo = {-0.01, -0.01, -0.01};
  dom.hi = {0.01, 0.01, 0.01};
  EngineConfig cfg;
  cfg.normal_law = "hertz";
  cfg.gravity = {};
  cfg.v_char = 1.0;
  Engine e(dom, {m}, cfg);
  const double r = 1e-3, v = 1.0;
  const int f = e.add_particle({0, 0, 0}, r, 0);
  e.set_motion(f, Motion::Frozen);
  e.add_particle({0, 0, 2 * r + 1e-6}, r, 0, {0, 0, -v});
  e.initialize();
  double t_in = -1, t_out = -1;
  while (e.time() < 0.01 && t_out < 0) {
    e.step();
    ASSERT_TRUE(e.positions()[0] == Vec3{}) << "frozen particle moved";
    ASSERT_TRUE(e.forces()[0] == -e.forces()[1]);
    const bool touching = e.forces()[1].z != 0.0;
    if (touching && t_in < 0) t_in = e.time();
    if (!touching && t_in >= 0) t_out = e.time();
  }
  const double mass = 4.0 / 3.0 * M_PI * r * r * r * m.rho;
  const double Es = m.E / (2 * (1 - m.nu * m.nu));
  const double a = std::pow(15.0 * mass * v * v / (16.0 * Es * std::sqrt(0.5 * r)), 0.4);
  const double tc = 2.0 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * a / v;
  // Step-counted duration: +-1 step on top of the Verlet error.
  EXPECT_NEAR((t_out - t_in) / tc, 1.0, 0.01 + 2.0 * e.dt() / tc);
  EXPECT_NEAR(e.velocities()[1].z / v, 1.0, 0.01);
}
