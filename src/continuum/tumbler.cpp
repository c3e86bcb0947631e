// Rotating tumbler, rolling regime (src/physics.md §2.2): the finite-volume operator. Scheme and
// bed model: see tumbler.hpp.
#include "continuum/tumbler.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "continuum/face_flux.hpp"
#include "continuum/regime_checks.hpp"
#include "continuum/tumbler_regime.hpp"
#include "core/case.hpp"

namespace segflow {
namespace {

// Reconstruction slope along the tubes: van Albada (1982), smooth where the data are monotone,
// so the steady Newton solve does not meet the kinks of MC's min() (at MC's bound 2 fwd the
// upwind face state equals the downstream cell and a tube's last cell decouples: an exactly
// singular Jacobian).
inline double albada_slope(double back, double fwd) {
  const double p = back * fwd;
  return p > 0.0 ? p * (back + fwd) / (back * back + fwd * fwd) : 0.0;
}

// First-order donor-acceptor flux for w c (1-c): species 1 leaves the donor cell (below for
// w > 0) into what room the acceptor has. Monotone and bilinear, hence smooth: the low-order
// continuation of the steady solve uses it.
inline double donor_acceptor_flux(double cL, double cR, double w) {
  cL = clip01(cL);
  cR = clip01(cR);
  return w >= 0.0 ? w * cL * (1.0 - cR) : w * cR * (1.0 - cL);
}

// Reconstruction slope across the layer: monotonized central (van Leer 1977), TVD and less
// diffusive than the van Leer slope of face_flux.hpp.
inline double mc_slope(double back, double fwd) {
  if (back * fwd <= 0.0) return 0.0;
  const double m = std::min({2.0 * std::abs(back), 2.0 * std::abs(fwd), 0.5 * std::abs(back + fwd)});
  return back > 0.0 ? m : -m;
}

std::vector<double> mass_weights_of(const StreamtubeGrid& g) {
  std::vector<double> w(g.cells() + g.bands());
  const double L = g.section().L;
  for (std::size_t n = 0; n < g.cells(); ++n) w[n] = g.cell_measure()[n] * L;  // m^2 per unit drum length
  for (std::size_t k = 0; k < g.bands(); ++k) w[g.cells() + k] = g.band_flux()[k] * g.band_transit()[k] * L;
  return w;
}

TumblerInitialState balanced_initial(const StreamtubeGrid& g, const TumblerSettings& s, double c0,
                                     const std::vector<double>& weights) {
  TumblerInitialState init(g, s.initial_state, s.layout, c0);
  init.balance(weights);
  return init;
}

}  // namespace

TumblerProblem::TumblerProblem(const ProblemInputs& in) : TumblerProblem(in, read_tumbler_settings(*in.c, *in.mixture)) {}

TumblerProblem::TumblerProblem(const ProblemInputs& in, TumblerSettings settings)
    : in_(in),
      mix_(*in.mixture),
      closure_(in.closure),
      diffusion_(in.diffusion),
      warnings_(in.warnings),
      set_(std::move(settings)),
      grid_(set_.sec, set_.delta0, set_.omega, set_.cells_along, set_.cells_across, set_.exchange),
      weights_(mass_weights_of(grid_)),
      initial_(balanced_initial(grid_, set_, mix_.c0, weights_)),
      c_init_(initial_.state()),
      bed_(grid_.band_transit(), initial_.bed_profiles()),
      sampler_(grid_, *set_.boxes) {
  d_ = mix_.d_mean(mix_.c0);
  rho_ = mix_.rho_mean(mix_.c0);
  build_faces();
  TumblerRegime reg = check_tumbler_regime(grid_, mix_.g);
  Fr_ = reg.froude;
  warnings_.insert(warnings_.end(), reg.warnings.begin(), reg.warnings.end());
  if (!set_.exchange_note.empty()) warnings_.push_back(set_.exchange_note);
  for (std::size_t i = 0; i < size(); ++i) initial_mass_ += static_cast<long double>(weights_[i]) * c_init_[i];
  bed_.rewind(outflows(c_init_.data()));
  in_.c = nullptr;
  in_.mixture = &mix_;
  sx_.resize(grid_.cells());
  sy_.resize(grid_.cells());
  fx_.resize(grid_.face_flux().size());
  fy_.resize(grid_.faces_across());
  cin_.resize(grid_.bands());
}

void TumblerProblem::build_faces() {
  // Closure and diffusion on the faces across the layer; lithostatic P(y) and local I(y) (§2.2),
  // evaluated where the face crosses the column centre.
  const double g_n = mix_.g * std::cos(set_.theta), gdot = set_.shear_rate;
  const auto& ncol = grid_.cells_per_column();
  const auto& xi_c = grid_.xi_centres();
  face_state_.resize(grid_.faces_across());
  w_face_.assign(face_state_.size(), 0.0);
  D_face_.assign(face_state_.size(), 0.0);
  std::set<std::string> validity;
  I_min_ = INFINITY;
  I_max_ = -INFINITY;
  for (std::size_t i = 0; i < grid_.cells_along(); ++i)
    for (std::size_t j = 0; j <= ncol[i]; ++j) {
      FlowState& s = face_state_[grid_.vface(i, j)];
      const double depth_y = j == 0 ? grid_.delta(xi_c[i]) : -grid_.streamline_y(xi_c[i], ncol[i] - j);
      s.c = mix_.c0;
      s.shear_rate = gdot * grid_.shear_factor(xi_c[i]);  // 1 unless flow.layer_exchange = mass-consistent
      s.pressure = set_.packing * rho_ * g_n * std::max(depth_y, 0.5 * d_);
      s.inertia = s.shear_rate * d_ * std::sqrt(rho_ / s.pressure);
      s.g_n = g_n;
      s.tan_theta = std::tan(set_.theta);
      if (j == 0 || j == ncol[i]) continue;  // no segregation or diffusion through the surface or the layer bottom
      w_face_[grid_.vface(i, j)] = closure_->w_s(s);
      D_face_[grid_.vface(i, j)] = diffusion_->D(s);
      for (auto& w : closure_->validity_warnings(s)) validity.insert(w);
      I_min_ = std::min(I_min_, s.inertia);
      I_max_ = std::max(I_max_, s.inertia);
    }
  warnings_.insert(warnings_.end(), validity.begin(), validity.end());
  if (auto w = free_fall_warning(w_face_, g_n, mix_.d_large(), closure_->terms()); !w.empty())
    warnings_.push_back(w + "; here it is " + fmt_sig(max_abs(w_face_) / (gdot * set_.delta0)) +
                        " x the layer's surface speed gamma_dot delta0");
  c_dep_closure_ = closure_->depends_on_c();
  c_dep_diffusion_ = diffusion_->depends_on_c();
  const std::size_t nb = grid_.bands();
  const std::size_t mid = grid_.vface(nb, ncol[nb] / 2);
  const double w = w_face_[mid], D = D_face_[mid];
  Pe_ = D > 0 ? w * set_.delta0 / D : INFINITY;
  if (w == 0.0 && D == 0.0) warnings_.push_back("w_s = 0 and D = 0: the layer only advects (pure transport)");
}

std::vector<double> TumblerProblem::outflows(const double* c) const {
  std::vector<double> out(grid_.bands());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = c[grid_.outflow_cell(k)];
  return out;
}

double TumblerProblem::concentration_at(double x, double y, double t, const double* c) const {
  const StreamtubeGrid::Source s = grid_.locate(x, y);
  switch (s.kind) {
    case StreamtubeGrid::Source::Layer: return c[s.cell];
    case StreamtubeGrid::Source::Core: return initial_.core_at(x, y, t);
    case StreamtubeGrid::Source::Bed: return bed_at(s.cell, s.s, t, c);
  }
  return 0.0;
}

std::unique_ptr<ContinuumProblem> TumblerProblem::at_resolution(std::size_t n) const {
  // Same columns per tube crossing, so that every tube still meets the bottom at a column face.
  const std::size_t per = set_.cells_along / (2 * set_.cells_across);
  if (n < 2) return nullptr;
  TumblerSettings s = set_;
  s.cells_across = n;
  s.cells_along = 2 * n * per;
  ProblemInputs in = in_;
  in.warnings.clear();
  return std::make_unique<TumblerProblem>(in, std::move(s));
}

std::vector<double> TumblerProblem::prolong(const ContinuumProblem& other, const double* c_other) const {
  const auto* o = dynamic_cast<const TumblerProblem*>(&other);
  if (!o) return {};
  // Layer cells: the other grid's layer field averaged over 4 x 4 points of each cell (both
  // layers cover the same region, so every point is a layer point there too); bands: the steady
  // relation b = c_out.
  constexpr int m = 4;
  std::vector<double> c(size(), mix_.c0);
  const auto& ncol = grid_.cells_per_column();
  const double L = set_.sec.L;
  for (std::size_t i = 0; i < grid_.cells_along(); ++i)
    for (std::size_t j = 0; j < ncol[i]; ++j) {
      double sum = 0.0, wsum = 0.0;
      for (int a = 0; a < m; ++a) {
        const double xi = grid_.xi_faces()[i] + (a + 0.5) / m * grid_.xi_widths()[i];
        const double y_top = grid_.streamline_y(xi, grid_.tube(i, j)), y_bot = grid_.streamline_y(xi, grid_.tube(i, j) + 1);
        const double h = y_top - y_bot;
        if (!(h > 0.0)) continue;
        for (int b = 0; b < m; ++b) sum += h * o->concentration_at(xi * L, y_bot + (b + 0.5) / m * h, 0.0, c_other);
        wsum += m * h;
      }
      if (wsum > 0.0) c[grid_.cell(i, j)] = sum / wsum;
    }
  for (std::size_t k = 0; k < grid_.bands(); ++k) c[grid_.cells() + k] = c[grid_.outflow_cell(k)];
  return c;
}

std::string TumblerProblem::steady_unavailable() const {
  if (grid_.core_radius() > 0.0 && !initial_.mixed())
    return "the never-visited core (fill > 1/2) keeps turning a non-uniform initial state, so the drum has no steady state";
  return {};
}

std::size_t TumblerProblem::conserved_row() {
  // The layer alone is conservative once inflow = mirror outflow; band rows are not in that sum.
  return static_cast<std::size_t>(std::max_element(weights_.begin(), weights_.begin() + static_cast<long>(grid_.cells())) -
                                  weights_.begin());
}

void TumblerProblem::evaluate(double t, const double* c, double* dcdt, bool steady) {
  // Numerical kernel: one pass of slopes, one of fluxes, one of divergences.
  constexpr std::size_t kNone = StreamtubeGrid::kNone;
  const std::size_t nx = grid_.cells_along(), nb = grid_.bands(), n_layer = grid_.cells();
  const auto& ncol = grid_.cells_per_column();
  const auto& off = grid_.column_offsets();
  const auto& up_cell = grid_.up_cell();
  const auto& dn_cell = grid_.down_cell();
  const bool moved = flow_ && !steady && !mode_ && flow_->flow_at(t, flow_now_);  // the baffled drum
  const auto& U = moved ? flow_now_.U : grid_.face_flux();
  const auto& xf_up = grid_.face_upstream();
  const auto& Vb_col = grid_.bottom_flux();
  const auto& dxi = grid_.xi_widths();
  const auto& K_face = grid_.face_conductance();
  const auto& measure = grid_.cell_measure();
  const auto& left_face = grid_.left_face();
  const auto& right_face = grid_.right_face();
  const auto& tau = grid_.band_transit();
  for (std::size_t n = 0; n < n_layer; ++n) {
    const std::size_t up = up_cell[n], dn = dn_cell[n];
    sx_[n] = (up == kNone || dn == kNone || low_order_) ? 0.0 : albada_slope(c[n] - c[up], c[dn] - c[n]);
  }
  for (std::size_t i = 0; i < nx; ++i) {
    const std::size_t n0 = off[i], nc = ncol[i];
    sy_[n0] = sy_[n0 + nc - 1] = 0.0;
    for (std::size_t j = 1; j + 1 < nc; ++j)
      sy_[n0 + j] = low_order_ ? 0.0 : mc_slope(c[n0 + j] - c[n0 + j - 1], c[n0 + j + 1] - c[n0 + j]);
  }
  for (std::size_t k = 0; k < nb; ++k) {
    const double c_out = c[grid_.outflow_cell(k)];
    cin_[k] = steady ? c_out
              : mode_ ? mode_base_[k] + mode_gain_[k] * (c_out - mode_base_[k])
                      : bed_.value(k, t - tau[k], t, c_out);
  }
  // Column faces: along a tube only, upwind (the layer flows in +x).
  for (std::size_t f = 0; f < U.size(); ++f) {
    const std::size_t up = xf_up[f];
    fx_[f] = U[f] * (c[up] + 0.5 * sx_[up]);
  }
  // Faces across the layer: streamlines, so no advection; segregation and diffusion only.
  for (std::size_t i = 0; i < nx; ++i) {
    const std::size_t n0 = off[i], nc = ncol[i], f0 = grid_.vface(i, 0);
    const double Vb = Vb_col[i];  // bottom: advective exchange with the bed only
    fy_[f0] = Vb > 0.0 ? Vb * cin_[nb - 1 - i] : Vb * c[n0];
    fy_[f0 + nc] = 0.0;  // free surface: no flux of any kind
    for (std::size_t j = 1; j < nc; ++j) {
      const std::size_t lo = n0 + j - 1, hi = n0 + j;
      const double cL = c[lo] + 0.5 * sy_[lo], cR = c[hi] - 0.5 * sy_[hi];
      double w = w_face_[f0 + j], D = D_face_[f0 + j];
      const double shear = moved ? flow_now_.shear[f0 + j] : 1.0;  // 0: under a baffle, not sheared
      if (shear == 0.0) {
        w = D = 0.0;
      } else if (c_dep_closure_ || c_dep_diffusion_ || shear != 1.0) {
        FlowState st = face_state_[f0 + j];
        st.c = clip01(0.5 * (cL + cR));
        st.shear_rate *= shear;
        st.inertia *= shear;
        if (c_dep_closure_ || shear != 1.0) w = closure_->w_s(st);
        if (c_dep_diffusion_ || shear != 1.0) D = diffusion_->D(st);
      }
      const double seg = low_order_ ? donor_acceptor_flux(cL, cR, w) : godunov_segregation_flux(cL, cR, w);
      fy_[f0 + j] = dxi[i] * seg - D * K_face[f0 + j] * (c[hi] - c[lo]);
      if (moved) {  // advection across streamlines where a baffle displaces them (upwind)
        const double G = flow_now_.G[f0 + j];
        fy_[f0 + j] += G > 0.0 ? G * cL : G * cR;
      }
    }
  }
  for (std::size_t i = 0; i < nx; ++i)
    for (std::size_t j = 0; j < ncol[i]; ++j) {
      const std::size_t n = grid_.cell(i, j), lf = left_face[n], rf = right_face[n];
      const double div = (rf == kNone ? 0.0 : fx_[rf]) - (lf == kNone ? 0.0 : fx_[lf]) + fy_[grid_.vface(i, j + 1)] -
                         fy_[grid_.vface(i, j)];
      dcdt[n] = -div / measure[n];
    }
  // Bed band means: (Q tau) db/dt = Q (c_out - c_in), so layer + bed is a linear invariant.
  // Steady limit: b = c_out, written as a rate so that every row has units of 1/s.
  for (std::size_t k = 0; k < nb; ++k)
    dcdt[n_layer + k] = (c[grid_.outflow_cell(k)] - (steady ? c[n_layer + k] : cin_[k])) / tau[k];
}

FvSystem& TumblerProblem::mode_system(double sigma, const double* c) {
  mode_base_ = outflows(c);
  mode_gain_.resize(grid_.bands());
  for (std::size_t k = 0; k < grid_.bands(); ++k) mode_gain_[k] = std::exp(sigma * grid_.band_transit()[k]);
  return mode_view_;
}

void TumblerProblem::ModeView::rhs(double, const double* c, double* g) {
  struct Guard {
    bool& on;
    ~Guard() { on = false; }
  } guard{p_.mode_ = true};
  p_.evaluate(0.0, c, g, false);
}

void TumblerProblem::LowOrderView::rhs(double, const double* c, double* g) {
  struct Guard {
    bool& flag;
    bool was;
    ~Guard() { flag = was; }
  } guard{p_.low_order_, p_.low_order_};
  p_.low_order_ = true;
  p_.evaluate(0.0, c, g, true);
}

SparsityPattern TumblerProblem::jacobian_pattern() const { return pattern(2); }

SparsityPattern TumblerProblem::pattern(long reach) const {
  constexpr std::size_t kNone = StreamtubeGrid::kNone;
  const auto& ncol = grid_.cells_per_column();
  const std::size_t n_layer = grid_.cells();
  std::vector<std::vector<long>> rows(size());
  for (std::size_t i = 0; i < grid_.cells_along(); ++i)
    for (std::size_t j = 0; j < ncol[i]; ++j) {
      const std::size_t n = grid_.cell(i, j);
      auto& r = rows[n];
      r.push_back(static_cast<long>(n));
      for (long d = -reach; d <= reach; ++d) {  // MUSCL stencil across the layer
        const long jj = static_cast<long>(j) + d;
        if (d != 0 && jj >= 0 && jj < static_cast<long>(ncol[i]))
          r.push_back(static_cast<long>(grid_.cell(i, static_cast<std::size_t>(jj))));
      }
      // ... and along the tube: `reach` cells upstream, one fewer downstream (upwind fluxes: the
      // right face reads n and, for MUSCL, the slope at n, which reads the next cell down).
      std::size_t m = grid_.up_cell()[n];
      for (long k = 0; m != kNone && k < reach; m = grid_.up_cell()[m], ++k) r.push_back(static_cast<long>(m));
      m = grid_.down_cell()[n];
      for (long k = 0; m != kNone && k + 1 < reach; m = grid_.down_cell()[m], ++k) r.push_back(static_cast<long>(m));
    }
  for (std::size_t k = 0; k < grid_.bands(); ++k) {
    const auto out = static_cast<long>(grid_.outflow_cell(k));
    rows[grid_.cell(grid_.inflow_column(k), 0)].push_back(out);  // short delays: implicit inflow
    rows[n_layer + k] = {out, static_cast<long>(n_layer + k)};
  }
  return SparsityPattern::from_row_stencils(rows);
}

nlohmann::json TumblerProblem::regime() const {
  const std::size_t nb = grid_.bands();
  const std::size_t mid = grid_.vface(nb, grid_.cells_per_column()[nb] / 2);
  const double w = w_face_[mid], D = D_face_[mid], omega = set_.omega, gdot = set_.shear_rate;
  const auto& tau = grid_.band_transit();
  const double f_force = std::sqrt(omega * gdot) / (2.0 * M_PI);  // Eq. 3-2
  nlohmann::json j = {{"I_min", I_min_},
                      {"I_max", I_max_},
                      {"Froude", Fr_},
                      {"Peclet", Pe_},
                      {"cell_Peclet", Pe_ / static_cast<double>(grid_.cells_across())},
                      {"w_s_mid_m_per_s", w},
                      {"D_mid_m2_per_s", D},
                      {"shear_rate_mid_1_per_s", gdot},
                      {"shear_rate_effective_mid_1_per_s", face_state_[mid].shear_rate},
                      {"layer_exchange", LayerExchange::name(set_.exchange)},
                      {"shear_rate_source", set_.shear_rate_given ? "given (flow.shear_rate)" : "Eq. 3-3, M = 1.36 unless set"},
                      {"dynamic_angle_deg", set_.theta * 180.0 / M_PI},  // flow.angle_law = mu-of-I: solved
                      {"pressure_mid_Pa", face_state_[mid].pressure},
                      {"rotation_rad_per_s", omega},
                      {"period_s", 2.0 * M_PI / omega},
                      {"delta0_m", set_.delta0},
                      {"half_chord_m", set_.sec.L},
                      {"axis_above_surface_m", set_.sec.h},
                      {"core_radius_m", grid_.core_radius()},
                      {"forcing_frequency_Hz", f_force},
                      {"bed_transit_min_s", *std::min_element(tau.begin(), tau.end())},
                      {"bed_transit_max_s", *std::max_element(tau.begin(), tau.end())},
                      {"boxes", set_.boxes->size()},
                      {"box_size_m", set_.boxes->box_size()},
                      {"cells", grid_.cells()},
                      {"cells_along", grid_.cells_along()},
                      {"cells_across", grid_.cells_across()},
                      {"grid", "streamtubes: column faces at xi = const, cell boundaries on streamlines"},
                      {"bed_bands", nb},
                      {"max_step_s", set_.max_step}};
  // Eq. 3-4 with w_s at mid-layer, in the thesis' thin-layer framework (physics.md D3): w_s at the
  // layer shear rate gamma_dot, also under the mass-consistent exchange (whose mid-layer w_s,
  // at gamma_dot_eff, is w_s_mid_m_per_s).
  FlowState nominal = face_state_[mid];
  nominal.shear_rate = gdot;
  nominal.inertia = gdot * d_ * std::sqrt(rho_ / nominal.pressure);
  const double w_nom = grid_.exchange().thin() ? w : closure_->w_s(nominal);
  if (w_nom > 0.0) j["f_over_f_crit"] = d_ * std::sqrt(omega * gdot) / (2.0 * M_PI * w_nom);
  return j;
}

namespace {
const GeometryRegistry::Registration registration({
    "tumbler",
    "rotating drum, rolling regime: thin flowing layer on a streamtube grid + bed in solid-body rotation as a delay "
    "line (src/physics.md §2.2)",
    declare_tumbler_keys,
    [](const ProblemInputs& in) -> std::unique_ptr<ContinuumProblem> { return std::make_unique<TumblerProblem>(in); }});
}  // namespace

}  // namespace segflow
