#include "dem/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "dem/pair_kernel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace segflow::dem {
namespace {

using kernel_detail::Clock;
using kernel_detail::seconds_since;

// Grows capacity to 1.25 n when n no longer fits: pair counts fluctuate around a steady value, and
// an exact fit would reallocate at every new maximum.
template <class T>
void reserve_with_headroom(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

void Engine::choose_threads() {
  int requested = 1;
#ifdef _OPENMP
  requested = omp_get_max_threads();
#endif
  if (!cfg_.adapt_threads) {
    threads_ = requested;
    return;
  }
  const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  if (threads_checked_ >= 0.0 && now - threads_checked_ < 1.0) return;
  threads_checked_ = now;
  threads_ = budget_.usable(requested);
}

TimeStep estimate_time_step(const Material& m, double r_min, double v_char) {
  TimeStep ts;
  const double G = m.G();
  ts.rayleigh = M_PI * r_min * std::sqrt(m.rho / G) / (0.1631 * m.nu + 0.8766);
  const double mass = (4.0 / 3.0) * M_PI * r_min * r_min * r_min * m.rho;
  const double m_eff = 0.5 * mass, R_eff = 0.5 * r_min;
  const double E_eff = m.E / (2.0 * (1.0 - m.nu * m.nu));
  ts.hertz = 2.87 * std::pow(m_eff * m_eff / (R_eff * E_eff * E_eff * std::max(v_char, 1e-12)), 0.2);
  ts.recommended = std::min(TimeStep::kRayleighSafety * ts.rayleigh, ts.hertz / TimeStep::kStepsPerContact);
  return ts;
}

Engine::Engine(const Domain& domain, std::vector<Material> materials, EngineConfig config)
    : domain_(domain), materials_(std::move(materials)), cfg_(std::move(config)) {
  if (materials_.empty()) throw InputError("DEM: at least one material is needed");
  normal_ = NormalLawRegistry::instance().create(cfg_.normal_law, cfg_.normal_params);
  tangential_ = TangentialLawRegistry::instance().create(cfg_.tangential_law, cfg_.tangential_params);
  if (!cfg_.bridge_law.empty())
    bridge_ = BridgeLawRegistry::instance().create(cfg_.bridge_law, cfg_.bridge_params);
  kernel_ = normal_->make_kernel(*tangential_);
  prof_.on = PhaseProfile::enabled_by_env();
}

Engine::~Engine() = default;

int Engine::add_particle(const Vec3& x, double radius, int material, const Vec3& v, const Vec3& w) {
  if (initialized_) throw std::logic_error("DEM: add_particle after initialize()");
  if (!(radius > 0.0)) throw InputError("DEM: particle radius must be > 0");
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw InputError("DEM: material index out of range");
  const double m = (4.0 / 3.0) * M_PI * radius * radius * radius * materials_[material].rho;
  x_.push_back(x);
  v_.push_back(v);
  w_.push_back(w);
  f_.push_back({});
  t_.push_back({});
  f_ext_.push_back({});
  r_.push_back(radius);
  m_.push_back(m);
  inv_m_.push_back(1.0 / m);
  inv_I_.push_back(1.0 / (0.4 * m * radius * radius));
  mat_.push_back(static_cast<std::uint16_t>(material));
  motion_.push_back(static_cast<std::uint8_t>(Motion::Free));
  group_.push_back(-1);
  return static_cast<int>(x_.size() - 1);
}

int Engine::add_motion_group(const MotionGroup& g) {
  groups_.push_back(g);
  Vec3& a = groups_.back().axis;
  const double na = norm(a);
  if (na > 0) a *= 1.0 / na;
  group_members_.emplace_back();
  return static_cast<int>(groups_.size() - 1);
}

void Engine::set_motion(int i, Motion m, int group) {
  if (initialized_) throw std::logic_error("DEM: set_motion after initialize()");
  motion_[i] = static_cast<std::uint8_t>(m);
  group_[i] = m == Motion::Prescribed ? group : -1;
  if (m == Motion::Prescribed) {
    if (group < 0 || group >= static_cast<int>(groups_.size()))
      throw std::logic_error("DEM: prescribed particle needs a motion group");
    group_members_[group].push_back(i);
  }
  if (m == Motion::Frozen) {
    v_[i] = {};
    w_[i] = {};
  }
}

int Engine::add_wall(const Wall& w) {
  if (initialized_) throw std::logic_error("DEM: add_wall after initialize()");
  Wall c = w;
  const double nn = norm(c.normal);
  if (!(nn > 0)) throw InputError("DEM: wall normal/axis must be non-zero");
  c.normal *= 1.0 / nn;
  walls_.push_back(c);
  return static_cast<int>(walls_.size() - 1);
}

Vec3 Engine::separation(const Vec3& xi, const Vec3& xj) const { return min_image(domain_, xj - xi); }

std::vector<std::string> Engine::initialize() {
  std::vector<std::string> warnings;
  const std::size_t n = x_.size();
  nmat_ = static_cast<int>(materials_.size());
  pair_mat_.resize(static_cast<std::size_t>(nmat_) * nmat_);
  for (int a = 0; a < nmat_; ++a)
    for (int b = 0; b < nmat_; ++b) pair_mat_[a * nmat_ + b] = combine(materials_[a], materials_[b]);
  wall_mat_.resize(walls_.size() * nmat_);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (walls_[w].material < 0 || walls_[w].material >= nmat_)
      throw InputError("DEM: wall material index out of range");
    for (int b = 0; b < nmat_; ++b)
      wall_mat_[w * nmat_ + b] = combine(materials_[walls_[w].material], materials_[b]);
  }
  double r_min = 0.0, r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r_min = i == 0 ? r_[i] : std::min(r_min, r_[i]);
    r_max = std::max(r_max, r_[i]);
  }
  // The most restrictive step over the materials of the free particles.
  ts_ = {};
  std::vector<bool> used(nmat_, false);
  for (std::size_t i = 0; i < n; ++i) used[mat_[i]] = true;
  for (int a = 0; a < nmat_; ++a) {
    if (!used[a] || !std::isfinite(materials_[a].E)) continue;
    const TimeStep t = estimate_time_step(materials_[a], r_min, cfg_.v_char);
    if (ts_.recommended == 0.0 || t.recommended < ts_.recommended) ts_ = t;
  }
  if (cfg_.dt > 0.0) {
    dt_ = cfg_.dt;
    if (ts_.recommended > 0.0 && dt_ > ts_.recommended * (1.0 + 1e-12))
      warnings.push_back("time step " + fmt(dt_) + " s exceeds the recommended " +
                         fmt(ts_.recommended) + " s (0.2 t_Rayleigh = " +
                         fmt(0.2 * ts_.rayleigh) + " s, t_Hertz/50 = " + fmt(ts_.hertz / 50.0) +
                         " s): contacts may be under-resolved or unstable");
  } else {
    dt_ = ts_.recommended;
  }
  if (!(dt_ > 0.0)) throw InputError("DEM: no time step (no deformable particles and dt = 0)");
  rupture_max_ = 0.0;
  if (bridge_) {
    bool any_wet = false;
    for (const auto& m : materials_) any_wet = any_wet || m.wet;
    if (any_wet)
      rupture_max_ = std::max(bridge_->rupture_distance(2.0 * r_max, false),
                              bridge_->rupture_distance(r_max, true));
  }
  set_skin_range(r_min, r_max);
  for (std::size_t i = 0; i < n; ++i) wrap(x_[i]);
  has_frozen_ = std::find(motion_.begin(), motion_.end(), static_cast<std::uint8_t>(Motion::Frozen)) != motion_.end();
  inv_mc_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    inv_mc_[i] = motion_[i] == static_cast<std::uint8_t>(Motion::Free) ? inv_m_[i] : 0.0;
  wall_hist_.assign(walls_.size() * n, ContactHistory{});
  wall_force_.assign(walls_.size() * n, Vec3{});
  nl_ = {};
  hist_.clear();
  rebuild_neighbours();
  compute_forces(0.0, 0.0);  // no history increment, no kick: no step has been taken
  initialized_ = true;
  return warnings;
}

// Skin range: a fixed dem.skin, or the adaptive one from 0.2 r_min up to r_min, kept below the
// largest skin a periodic axis allows (the box must span twice the interaction range).
void Engine::set_skin_range(double r_min, double r_max) {
  adapt_skin_ = !(cfg_.skin > 0.0);
  skin_min_ = adapt_skin_ ? 0.2 * r_min : cfg_.skin;
  skin_max_ = adapt_skin_ ? r_min : cfg_.skin;
  for (int a = 0; a < 3; ++a)
    if (domain_.periodic[a])
      skin_max_ = std::min(skin_max_, 0.999 * (0.5 * domain_.length()[a] - 2.0 * r_max - rupture_max_));
  skin_max_ = std::max(skin_max_, skin_min_);
  skin_ = skin_min_;
  built_at_step_ = step_;
}

// The adaptive skin: grown by 1.25 while builds come fewer than kFewSteps apart, shrunk while
// more than kManySteps. A thin skin in a fast flow rebuilds every few steps (the 8.8 m/s shear
// cell: every 2-3 steps, 56 % of the run in builds); a thick one lists pairs that never touch.
// Listed pairs that do not touch add exact zeros, so the results are the same bits for any skin.
void Engine::adapt_skin() {
  constexpr long kFewSteps = 10, kManySteps = 40;
  const long since = step_ - built_at_step_;
  built_at_step_ = step_;
  if (!adapt_skin_ || rebuilds_ == 0) return;
  if (since < kFewSteps) skin_ = std::min(skin_max_, 1.25 * skin_);
  else if (since > kManySteps) skin_ = std::max(skin_min_, skin_ / 1.25);
}

void Engine::rebuild_neighbours() {
  const auto t0 = Clock::now();
  double c0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;  // start of a serial stretch
  auto serial_end = [&] {
    if (prof_.on) prof_.serial[PhaseProfile::kBuildSerial] += PhaseProfile::thread_cpu() - c0;
  };
  auto serial_begin = [&] {
    if (prof_.on) c0 = PhaseProfile::thread_cpu();
  };
  if (prof_.on) ++prof_.rebuilds;
  adapt_skin();
  const std::size_t n = x_.size();
  std::vector<std::int32_t>& body = body_;
  body.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto m = static_cast<Motion>(motion_[i]);
    body[i] = m == Motion::Free ? -1 : (m == Motion::Frozen ? -2 : group_[i]);
  }
  choose_threads();
  NeighbourList fresh = std::move(spare_);  // reuses the cached cell stencil and the buffers
  serial_end();
  fresh.build(domain_, x_, r_, body, skin_ + rupture_max_, threads_, prof_.on ? &prof_ : nullptr);
  serial_begin();
  // Carry history over: both lists are sorted by (i, j), so a per-i merge finds surviving pairs.
  // The previous history buffer is reused (with headroom, so that a steady state does not allocate).
  PairHistories& nh = hist_spare_;
  if (nh.capacity() < fresh.size()) nh.reserve(fresh.size() + fresh.size() / 4);
  reserve_with_headroom(pair_f_, fresh.size());
  reserve_with_headroom(pair_c_, fresh.size());
  nh.assign_zero(fresh.size());
  if (nl_.start.size() == n + 1) {
    const bool par = n >= kParallelMin && threads_ > 1;
    serial_end();
    if (prof_.on && par) {
      ++prof_.regions;
      ++prof_.barriers;
    }
#pragma omp parallel num_threads(threads_) if (par)
    {
      const double w0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;
#pragma omp for schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t o = nl_.start[i];
        const std::uint32_t oe = nl_.start[i + 1];
        for (std::uint32_t k = fresh.start[i]; k < fresh.start[i + 1]; ++k) {
          while (o < oe && nl_.pj[o] < fresh.pj[k]) ++o;
          if (o < oe && nl_.pj[o] == fresh.pj[k]) nh.copy(k, hist_, o);
        }
      }
      if (prof_.on) prof_.add_work(PhaseProfile::kMerge, PhaseProfile::thread_id(), w0);
    }
    serial_begin();
  }
  spare_ = std::move(nl_);
  nl_ = std::move(fresh);
  std::swap(hist_, nh);
  pair_f_.assign(nl_.size(), Vec3{});
  pair_c_.assign(nl_.size(), Vec3{});
  mark_wall_neighbours(skin_ + rupture_max_);
  if (cfg_.owner_computes) partition_owners(threads_);
  x_build_ = x_;
  ++rebuilds_;
  serial_end();
  timers_.neighbour += seconds_since(t0);
}

// Owner-computes ranges for `parts` threads: contiguous particle ranges of about equal cost,
// counting a listed pair as 1, a pair touching at the last pass as 2 more (the force arithmetic),
// a particle as 2 (its walls and kick) and a free one 1 more (its drift). A particle with a
// partner owned by a lower range is shared: its sum waits for the barrier, and the shared
// particles are then split evenly over the threads. Only the thread count and the list decide
// the ranges (no timing), so they are reproducible; the bits do not depend on them at all.
void Engine::partition_owners(int parts) {
  const std::size_t n = x_.size();
  parts = std::max(1, parts);
  own_.assign(static_cast<std::size_t>(parts) + 1, 0);
  shared_start_.assign(static_cast<std::size_t>(parts) + 1, 0);
  shared_flag_.assign(n, 0);
  shared_.clear();
  if (n == 0 || parts == 1) {
    own_[1] = static_cast<std::uint32_t>(n);
    shared_start_[1] = 0;
    return;
  }
  auto cost = [&](std::size_t i) {
    double c = (motion_[i] == static_cast<std::uint8_t>(Motion::Free) ? 3.0 : 2.0) +
               (nl_.start[i + 1] - nl_.start[i]);
    for (std::uint32_t k = nl_.start[i]; k < nl_.start[i + 1]; ++k)
      c += (hist_.flags[k] & ContactHistory::kTouching) ? 2.0 : 0.0;
    return c;
  };
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += cost(i);
  double acc = 0.0;
  int t = 1;
  for (std::size_t i = 0; i < n && t < parts; ++i) {
    acc += cost(i);
    while (t < parts && acc >= total * t / parts) own_[t++] = static_cast<std::uint32_t>(i + 1);
  }
  for (; t <= parts; ++t) own_[t] = static_cast<std::uint32_t>(n);
  if (shared_.capacity() < n) shared_.reserve(n);  // at most every particle: no allocation later
  for (int q = 0; q < parts; ++q) {
    shared_start_[q] = static_cast<std::uint32_t>(shared_.size());
    for (std::uint32_t p = own_[q]; p < own_[q + 1]; ++p)
      if (nl_.jstart[p] < nl_.jstart[p + 1] && nl_.pi[nl_.jpairs[nl_.jstart[p]]] < own_[q]) {
        shared_.push_back(p);
        shared_flag_[p] = 1;
      }
  }
  shared_start_[parts] = static_cast<std::uint32_t>(shared_.size());
}

// A wall's gap follows a particle continuously only if the wall looks the same along every
// periodic axis (a plane parallel to it, a cylinder along it): wrapping across the period does
// not jump the gap. Other walls test every particle at every step.
static bool gap_is_continuous(const Wall& w, const Domain& dom) {
  for (int a = 0; a < 3; ++a) {
    if (!dom.periodic[a]) continue;
    if (w.kind == Wall::Kind::Plane && w.normal[a] != 0.0) return false;
    if (w.kind == Wall::Kind::Cylinder)
      for (int b = 0; b < 3; ++b)
        if (b != a && w.normal[b] != 0.0) return false;
  }
  return true;
}

void Engine::mark_wall_neighbours(double reach) {
  const std::size_t n = x_.size();
  wall_near_.resize(walls_.size() * n);
  for (std::size_t wi = 0; wi < walls_.size(); ++wi) {
    const bool listed = gap_is_continuous(walls_[wi], domain_);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 nrm;
      const std::size_t k = wi * n + i;
      wall_near_[k] = !listed || wall_gap(walls_[wi], x_[i], r_[i], nrm) < reach || wall_hist_[k].flags != 0;
    }
  }
}

Vec3 Engine::displacement_since_build(std::size_t i) const {
  return min_image(domain_, x_[i] - x_build_[i]);
}

void Engine::compute_forces(double hist_dt, double kick_h) { kernel_->compute(*this, hist_dt, kick_h); }

void Engine::update_prescribed() {
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    MotionGroup& G = groups_[gi];
    const auto& members = group_members_[gi];
    if (G.driven) {
      for (int a = 0; a < 3; ++a) G.velocity[a] += G.dof[a] * 0.5 * dt_ * G.force[a] / G.mass;
      for (int p : members) {
        x_[p] += G.velocity * dt_;
        wrap(x_[p]);
        v_[p] = G.velocity;
        w_[p] = {};
      }
      continue;
    }
    const double th = G.omega * dt_;
    const double c = std::cos(th), s = std::sin(th);
    const Vec3 k = G.axis;
    for (int p : members) {
      if (G.omega != 0.0) {  // Rodrigues rotation about the group axis
        const Vec3 r = min_image(domain_, x_[p] - G.axis_point);
        const Vec3 rr = c * r + s * cross(k, r) + ((1.0 - c) * dot(k, r)) * k;
        x_[p] = G.axis_point + rr;
      }
      x_[p] += G.velocity * dt_;
      wrap(x_[p]);
      v_[p] = G.velocity + G.omega * cross(k, min_image(domain_, x_[p] - G.axis_point));
      w_[p] = G.omega * k;
    }
  }
}

#pragma omp declare reduction(merge_bound : DisplacementBound : omp_out.merge(omp_in)) \
    initializer(omp_priv = DisplacementBound{})

// Kick and drift; the displacements for the Verlet-list test are gathered in the same pass over
// the particles (frozen ones never move; prescribed ones are added after they are moved).
bool Engine::integrate_first_half() {
  const std::size_t n = x_.size();
  const double h = 0.5 * dt_;
  auto drift = [&](std::size_t i, DisplacementBound& b) {
    if (motion_[i] != static_cast<std::uint8_t>(Motion::Free)) return;
    v_[i] += (h * inv_m_[i]) * f_[i];
    w_[i] += (h * inv_I_[i]) * t_[i];
    x_[i] += dt_ * v_[i];
    wrap(x_[i]);
    b.add(displacement_since_build(i));
  };
  DisplacementBound moved;
  if (n >= kParallelMin && threads_ > 1) {
    if (prof_.on) {
      ++prof_.regions;
      ++prof_.barriers;
    }
    // With the owner-computes force pass, each thread drifts the particles it owns (and kicked
    // at the end of the last force pass), so their lines stay in its core's cache.
    const bool owned = cfg_.owner_computes && own_.size() == static_cast<std::size_t>(threads_) + 1;
#pragma omp parallel num_threads(threads_) reduction(merge_bound : moved)
    {
      const double w0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;
      if (owned) {
        int team = 1;
#ifdef _OPENMP
        team = omp_get_num_threads();
#endif
        for (int part = PhaseProfile::thread_id(); part < threads_; part += team)
          for (std::size_t i = own_[part]; i < own_[part + 1]; ++i) drift(i, moved);
      } else {
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < n; ++i) drift(i, moved);
      }
      if (prof_.on) prof_.add_work(PhaseProfile::kDrift, PhaseProfile::thread_id(), w0);
    }
  } else {
    const double w0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;
    for (std::size_t i = 0; i < n; ++i) drift(i, moved);
    if (prof_.on) prof_.add_work(PhaseProfile::kDrift, 0, w0);
  }
  const double c0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;
  update_prescribed();
  for (const auto& members : group_members_)
    for (int p : members) moved.add(displacement_since_build(static_cast<std::size_t>(p)));
  if (has_frozen_) moved.add(Vec3{});
  if (prof_.on) prof_.serial[PhaseProfile::kStepSerial] += PhaseProfile::thread_cpu() - c0;
  return !moved.within(skin_, !walls_.empty());
}

// The closing half kick of free particles is done by the force pass (compute_forces); the
// driven bodies follow here, because they need the summed force on all their members.
void Engine::integrate_driven_bodies() {
  const double h = 0.5 * dt_;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    MotionGroup& G = groups_[gi];
    if (!G.driven) continue;
    for (int a = 0; a < 3; ++a) G.velocity[a] += G.dof[a] * h * G.force[a] / G.mass;
    for (int p : group_members_[gi]) v_[p] = G.velocity;
  }
}

void Engine::step() {
  if (!initialized_) throw std::logic_error("DEM: step() before initialize()");
  auto t0 = Clock::now();
  const bool rebuild = integrate_first_half();
  timers_.integrate += seconds_since(t0);
  if (rebuild) rebuild_neighbours();
  compute_forces(dt_, 0.5 * dt_);
  t0 = Clock::now();
  const double c0 = prof_.on ? PhaseProfile::thread_cpu() : 0.0;
  integrate_driven_bodies();
  if (prof_.on) {
    prof_.serial[PhaseProfile::kStepSerial] += PhaseProfile::thread_cpu() - c0;
    ++prof_.steps;
  }
  timers_.integrate += seconds_since(t0);
  time_ += dt_;
  ++step_;
}

Vec3 Engine::wall_force(int wall) const {
  Vec3 s;
  const std::size_t n = x_.size();
  for (std::size_t i = 0; i < n; ++i) s -= wall_force_[static_cast<std::size_t>(wall) * n + i];
  return s;
}

long Engine::pair_slot(int i, int j) const {
  if (i > j) std::swap(i, j);
  if (nl_.start.size() != x_.size() + 1) return -1;
  const auto b = nl_.pj.begin() + nl_.start[i], e = nl_.pj.begin() + nl_.start[i + 1];
  const auto it = std::lower_bound(b, e, static_cast<std::uint32_t>(j));
  return it != e && *it == static_cast<std::uint32_t>(j) ? it - nl_.pj.begin() : -1;
}

std::optional<ContactHistory> Engine::pair_history(int i, int j) const {
  const long k = pair_slot(i, j);
  if (k < 0) return std::nullopt;
  return hist_.get(static_cast<std::size_t>(k));
}

Vec3 Engine::pair_force(int i, int j) const {
  const long k = pair_slot(i, j);
  if (k < 0) throw std::logic_error("DEM: pair_force of a pair that is not listed");
  const Vec3 f = pair_f_[static_cast<std::size_t>(k)];
  return i < j ? f : -f;
}

double Engine::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (motion_[i] != static_cast<std::uint8_t>(Motion::Free)) continue;
    e += 0.5 * m_[i] * dot(v_[i], v_[i]) + 0.5 * (1.0 / inv_I_[i]) * dot(w_[i], w_[i]);
  }
  return e;
}

double Engine::elastic_energy() const {
  double e = 0.0;
  for (std::size_t k = 0; k < nl_.size(); ++k) {
    const std::uint32_t i = nl_.pi[k], j = nl_.pj[k];
    const Vec3 d = min_image(domain_, x_[j] - x_[i]);
    const double alpha = r_[i] + r_[j] - norm(d);
    if (alpha <= 0.0) continue;
    const double R = r_[i] * r_[j] / (r_[i] + r_[j]);
    e += normal_->stored_energy(pair_mat_[mat_[i] * nmat_ + mat_[j]], R, alpha, hist_.nh[k]);
  }
  const std::size_t n = x_.size();
  for (std::size_t wi = 0; wi < walls_.size(); ++wi)
    for (std::size_t i = 0; i < n; ++i) {
      const Wall& w = walls_[wi];
      double gap;
      const Vec3 rel = x_[i] - w.point;
      if (w.kind == Wall::Kind::Plane) {
        gap = dot(rel, w.normal) - r_[i];
      } else {
        const double rho = norm(rel - dot(rel, w.normal) * w.normal);
        gap = w.inside ? (w.radius - rho) - r_[i] : (rho - w.radius) - r_[i];
      }
      if (gap < 0.0)
        e += normal_->stored_energy(wall_mat_[wi * nmat_ + mat_[i]], r_[i], -gap,
                                    wall_hist_[wi * n + i].nh);
    }
  return e;
}

Vec3 Engine::momentum() const {
  Vec3 p;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (motion_[i] == static_cast<std::uint8_t>(Motion::Free)) p += m_[i] * v_[i];
  return p;
}

std::size_t Engine::contact_count() const {
  std::size_t c = 0;
  for (std::size_t k = 0; k < nl_.size(); ++k)
    if (hist_.flags[k] & ContactHistory::kTouching) ++c;
  return c;
}

std::vector<int> Engine::coordination() const {
  std::vector<int> z(x_.size(), 0);
  for (std::size_t k = 0; k < nl_.size(); ++k)
    if (hist_.flags[k] & ContactHistory::kTouching) {
      ++z[nl_.pi[k]];
      ++z[nl_.pj[k]];
    }
  for (std::size_t k = 0; k < wall_hist_.size(); ++k)
    if (wall_hist_[k].flags & ContactHistory::kTouching) ++z[k % x_.size()];
  return z;
}

Engine::State Engine::save_state() const {
  State s;
  s.time = time_;
  s.dt = dt_;
  s.step = step_;
  s.x = x_;
  s.v = v_;
  s.w = w_;
  s.f = f_;
  s.t = t_;
  for (const auto& g : groups_) {
    s.group_velocity.push_back(g.velocity);
    s.group_force.push_back(g.force);
  }
  // Only pairs with history are needed; the list is rebuilt on restore.
  for (std::size_t k = 0; k < nl_.size(); ++k) {
    if (!hist_.flags[k]) continue;
    s.pair_i.push_back(nl_.pi[k]);
    s.pair_j.push_back(nl_.pj[k]);
    s.pair_hist.push_back(hist_.get(k));
  }
  s.wall_hist = wall_hist_;
  s.wall_force = wall_force_;
  return s;
}

void Engine::restore_state(const State& s) {
  if (!initialized_) throw std::logic_error("DEM: restore_state before initialize()");
  const std::size_t n = x_.size();
  if (s.x.size() != n || s.wall_hist.size() != wall_hist_.size() ||
      s.group_velocity.size() != groups_.size())
    throw InputError("DEM checkpoint does not match the case (particle, wall or group count differs)");
  time_ = s.time;
  dt_ = s.dt;
  step_ = s.step;
  built_at_step_ = s.step;
  x_ = s.x;
  v_ = s.v;
  w_ = s.w;
  f_ = s.f;
  t_ = s.t;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    groups_[g].velocity = s.group_velocity[g];
    groups_[g].force = s.group_force[g];
  }
  wall_hist_ = s.wall_hist;
  wall_force_ = s.wall_force;
  nl_ = {};
  nl_.pi = s.pair_i;
  nl_.pj = s.pair_j;
  nl_.index_by_first(n);
  hist_.assign_zero(s.pair_hist.size());
  for (std::size_t k = 0; k < s.pair_hist.size(); ++k) hist_.set(k, s.pair_hist[k]);
  rebuild_neighbours();  // merges the saved history into a fresh list
}

}  // namespace segflow::dem
