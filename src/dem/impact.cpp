#include "dem/impact.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "dem/engine.hpp"

namespace segflow::dem {

HertzPrediction hertz_prediction(double E_star, double R_star, double m_star, double v) {
  HertzPrediction p{};
  p.max_overlap = std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  p.peak_force = (4.0 / 3.0) * E_star * std::sqrt(R_star) * std::pow(p.max_overlap, 1.5);
  // integral_0^1 (1 - x^{5/2})^{-1/2} dx = (2/5) B(2/5, 1/2)
  const double I = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  p.contact_time = 2.0 * I * p.max_overlap / v;
  return p;
}

double thornton_yield_velocity(double E_star, double p_y, double R_star, double m_star) {
  return std::sqrt(std::pow(M_PI, 5) * std::pow(p_y, 5) * std::pow(R_star, 3) /
                   (30.0 * std::pow(E_star, 4) * m_star));
}

double thornton_restitution(double u) {
  if (u >= 1.0) return 1.0;
  const double s = std::sqrt(1.2 - 0.2 * u * u);
  return std::sqrt(6.0 * std::sqrt(3.0) / 5.0) * std::sqrt(1.0 - u * u / 6.0) *
         std::pow(u / (u + 2.0 * s), 0.25);
}

namespace {
// Vertex of the parabola through three equally spaced samples around a discrete maximum.
double refine_peak(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (!(den < 0.0)) return b;
  const double p = 0.5 * (a - c) / den;
  return b - 0.25 * (a - c) * p;
}
}  // namespace

namespace {

// The engine of one impact: no gravity, the setup's laws, a box of 40 radii around the contact.
Engine impact_engine(const ImpactSetup& s, const Material& wallmat, double R) {
  Domain dom;
  dom.lo = {-20 * R, -20 * R, -20 * R};
  dom.hi = {20 * R, 20 * R, 20 * R};
  EngineConfig cfg;
  cfg.dt = s.dt;
  cfg.gravity = {};
  cfg.normal_law = s.normal_law;
  cfg.tangential_law = s.tangential_law;
  cfg.normal_params = s.normal_params;
  cfg.tangential_params = s.tangential_params;
  cfg.v_char = s.velocity;
  return Engine(dom, {s.material, wallmat}, cfg);
}

// A sphere against the plane z = 0, or two equal spheres head on, `gap` apart.
void place_bodies(Engine& eng, const ImpactSetup& s, double R, double gap, double vn0, double vt0) {
  if (s.wall_target) {
    Wall w;
    w.kind = Wall::Kind::Plane;
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    w.material = 1;
    eng.add_wall(w);
    eng.add_particle({0, 0, R + gap}, R, 0, {vt0, 0, -vn0});
  } else {
    eng.add_particle({0, 0, R + 0.5 * gap}, R, 0, {0.5 * vt0, 0, -0.5 * vn0});
    eng.add_particle({0, 0, -R - 0.5 * gap}, R, 0, {-0.5 * vt0, 0, 0.5 * vn0});
  }
}

// The contact now: geometric overlap alpha, its elastic part delta (alpha less the plastic
// residue while touching), the normal force on sphere 0 and the normal n.
struct ContactState {
  double alpha = 0, delta = 0, fn = 0;
  Vec3 n;
};

ContactState contact_state(const Engine& eng, const ImpactSetup& s, double R) {
  ContactState c;
  const auto& x = eng.positions();
  std::optional<ContactHistory> h;
  if (s.wall_target) {
    c.n = {0, 0, -1};
    c.alpha = R - x[0].z;
    h = eng.wall_history(0, 0);
  } else {
    const Vec3 d = x[1] - x[0];
    c.n = d * (1.0 / norm(d));
    c.alpha = 2 * R - norm(d);
    h = eng.pair_history(0, 1);
  }
  const bool touching = h && (h->flags & ContactHistory::kTouching);
  c.delta = touching ? c.alpha - h->nh.alpha_res : c.alpha;
  c.fn = -dot(eng.forces()[0], c.n);
  return c;
}

// The contact as it was stepped through: overlap, force and time while it lasted, its start and
// end (interpolated inside the step), the normal at peak force, and the steps taken.
struct ContactTrace {
  std::vector<double> A, F, t;
  double t_start = -1, t_end = -1;
  Vec3 n_peak{0, 0, -1};
  long steps = 0;
};

ContactTrace trace_contact(Engine& eng, const ImpactSetup& s, double R, long max_steps) {
  ContactTrace tr;
  double f_peak = -1;
  ContactState prev = contact_state(eng, s, R);
  long k = 0;
  for (; k < max_steps; ++k) {
    eng.step();
    const ContactState now = contact_state(eng, s, R);
    const double a = now.alpha, d = now.delta, f = now.fn;
    if (tr.t_start < 0 && a > 0) tr.t_start = eng.time() - eng.dt() + (0 - prev.alpha) / (a - prev.alpha) * eng.dt();
    if (tr.t_start >= 0 && tr.t_end < 0) {
      tr.A.push_back(a);
      tr.F.push_back(f);
      tr.t.push_back(eng.time());
      if (f > f_peak) {
        f_peak = f;
        tr.n_peak = now.n;
      }
      if (d <= 0) tr.t_end = eng.time() - eng.dt() + prev.delta / (prev.delta - d) * eng.dt();
    }
    prev.alpha = a;
    prev.delta = d;
    if (tr.t_end >= 0 && a < 0) break;  // geometrically apart: free flight from here on
  }
  tr.steps = k + 1;
  return tr;
}

// The maximum of a sampled curve, refined by the parabola through its neighbours.
double peak_of(const std::vector<double>& y) {
  std::size_t m = 0;
  for (std::size_t i = 1; i < y.size(); ++i)
    if (y[i] > y[m]) m = i;
  return (m > 0 && m + 1 < y.size()) ? refine_peak(y[m - 1], y[m], y[m + 1]) : y[m];
}

}  // namespace

ImpactResult run_impact(const ImpactSetup& s) {
  const double R = 0.5 * s.diameter;
  const double th = s.angle_deg * M_PI / 180.0;
  const double V = s.velocity;
  const double vn0 = V * std::cos(th), vt0 = V * std::sin(th);
  if (!(vn0 > 0.0)) throw InputError("impact: the normal approach speed must be > 0 (angle < 90 deg)");

  Material wallmat = s.material;
  wallmat.name = "wall";
  if (s.rigid_wall) wallmat.E = std::numeric_limits<double>::infinity();
  Engine eng = impact_engine(s, wallmat, R);

  ImpactResult res;
  const PairMaterial pm = s.wall_target ? combine(wallmat, s.material) : combine(s.material, s.material);
  const double mass = (4.0 / 3.0) * M_PI * R * R * R * s.material.rho;
  res.E_star = pm.E_star;
  res.R_star = s.wall_target ? R : 0.5 * R;
  res.m_star = s.wall_target ? mass : 0.5 * mass;
  res.yield_velocity = std::isfinite(pm.yield_stress)
                           ? thornton_yield_velocity(pm.E_star, pm.yield_stress, res.R_star, res.m_star)
                           : std::numeric_limits<double>::infinity();

  // Start just apart so that first contact falls inside a step (tests the interpolation).
  const TimeStep ts = estimate_time_step(s.material, R, V);
  const double dt_guess = s.dt > 0 ? s.dt : ts.recommended;
  const double gap = 0.37 * vn0 * dt_guess;
  place_bodies(eng, s, R, gap, vn0, vt0);
  res.warnings = eng.initialize();
  res.dt = eng.dt();

  const double t_expect = hertz_prediction(pm.E_star, res.R_star, res.m_star, vn0).contact_time;
  const long max_steps = static_cast<long>(20.0 * (t_expect + gap / vn0) / eng.dt()) + 1000;
  ContactTrace tr = trace_contact(eng, s, R, max_steps);
  res.steps = tr.steps;
  if (tr.t_start < 0 || tr.t_end < 0)
    throw NumericalError("impact: the contact did not start and end within " +
                         std::to_string(max_steps) + " steps");
  res.contact_time = tr.t_end - tr.t_start;
  res.t = std::move(tr.t);
  res.overlap = tr.A;
  res.force = tr.F;
  res.max_overlap = peak_of(tr.A);
  res.peak_force = peak_of(tr.F);

  const auto& v = eng.velocities();
  const Vec3 vrel = s.wall_target ? v[0] : v[0] - v[1];
  const Vec3 tdir{1, 0, 0};
  // Along the line of centres at peak force: for two spheres it turns a little while they slide
  // past each other, and the peak is the middle of the normal impulse (a plane: fixed normal).
  res.restitution_normal = -dot(vrel, tr.n_peak) / vn0;
  res.restitution_tangential = vt0 > 0 ? dot(vrel, tdir) / vt0 : 0.0;
  res.spin_out = eng.angular_velocities()[0].y;
  return res;
}

}  // namespace segflow::dem
