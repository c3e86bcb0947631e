#include "models/rheology_terms.hpp"

#include <cmath>

#include "models/closure_checks.hpp"

namespace segflow {

void WetCorrection::check(double d, double P, const std::string& model, std::vector<std::string>& out) const {
  if (!active()) return;
  // Value-free messages: geometries collect distinct warnings over all faces.
  const double r = ratio(d, P);
  if (r >= 1.0)
    out.push_back(model + ": F_c/F_z >= 1: cohesion outweighs collisions, z_adj = 0 and no segregation is predicted");
  else if (r > kMaxCapillaryToCollision)
    out.push_back(model + ": F_c/F_z > " + format_number(kMaxCapillaryToCollision) +
                  ": capillary forces dominate, the flow is no longer dry-like (Ch. 7)");
}

RheologyDensityTerm::RheologyDensityTerm(const Mixture& m, const ParamValues& rheology, double beta, double k,
                                         WetCorrection wet, double beta_wet, double rho_power)
    : m_(m), rf_(rheology), beta_total_(beta + (wet.active() ? beta_wet : 0.0)), k_(k), rho_power_(rho_power), wet_(wet) {
  const double rho = m.rho_heavy() / m.rho_light();  // Ch. 4-7 sense: > 1
  // q = 1/2 exactly keeps Eq. 4-9's sqrt (bit-identical to the thesis' form).
  const double rho_q = rho_power == 0.5 ? std::sqrt(rho) : std::pow(rho, rho_power);
  density_factor_ = density_sign(m) * (rho - 1.0) / (k_ * beta_total_ * rho_q);
}

double RheologyDensityTerm::w_s(const FlowState& s) const {
  if (density_factor_ == 0.0) return 0.0;
  const double d = m_.d_large();
  double zI = rf_.z_times_I(s.inertia);
  if (wet_.active()) zI = adjusted_coordination(zI, wet_.ratio(d, s.pressure));  // Eq. 7-10
  return std::sqrt(s.g_n * d) * zI * density_factor_;  // Eq. 4-9
}

void RheologyDensityTerm::check(const FlowState& s, const std::string& model, std::vector<std::string>& out) const {
  check_inertia_range(s.inertia, kRheologyFitILow, kRheologyFitIHigh, model, out);
  wet_.check(m_.d_large(), s.pressure, model, out);
}

std::string RheologyDensityTerm::summary() const {
  return "rho_heavy/rho_light = " + format_number(m_.rho_heavy() / m_.rho_light()) +
         ", beta = " + format_number(beta_total_) + ", k = " + format_number(k_) +
         (rho_power_ == 0.5 ? std::string() : ", rho_power = " + format_number(rho_power_));
}

RheologySizeTerm::RheologySizeTerm(const Mixture& m, const ParamValues& rheology, Constants k, WetCorrection wet)
    : m_(m), rf_(rheology), k_(k), wet_(wet) {}

double RheologySizeTerm::passage_factor(double r, double phi, const Constants& k) {
  const double lambda = mean_radial_separation(phi, k.phi0);  // Eq. 6-6
  if (!(lambda > 0.0) || r >= 1.0) return 0.0;  // no free volume, or no smaller species
  const double hole = std::cbrt(k.C * k.phi0 / phi) - 1.0;   // hole size (Eq. 6-7)
  const double net = std::exp(-(r / hole) * (r / hole)) - std::exp(-1.0 / (hole * hole));
  return net * std::pow(lambda, -k.lambda_power);
}

double RheologySizeTerm::passage_factor(double I) const { return passage_factor(m_.size_ratio(), rf_.phi(I), k_); }

double RheologySizeTerm::w_s(const FlowState& s) const {
  const double sign = size_sign(m_);
  if (sign == 0.0 || s.inertia <= 0.0) return 0.0;
  const double I = s.inertia;
  const double d = m_.d_large();
  const double r = m_.size_ratio();
  double zI = rf_.z_times_I(I);
  if (wet_.active()) zI = adjusted_coordination(zI, wet_.ratio(d, s.pressure));
  const double Zs_I = r * r * zI;  // Z_s = r^2 Z_bulk (Ch. 6)
  return sign * std::sqrt(s.g_n * d) * k_.A * saturation(I, k_) * passage_factor(I) * Zs_I *
         std::sqrt(rf_.T_bar(I));  // Eq. 6-9, saturating in I
}

void RheologySizeTerm::check(const FlowState& s, const std::string& model, std::vector<std::string>& out) const {
  check_inertia_range(s.inertia, kRheologyFitILow, kRheologyFitIHigh, model, out);
  check_size_ratio(m_, kRheologyFitRatioLow, kRheologyFitRatioHigh, model, out);
  if (s.inertia > rf_.I_phi_floor())
    out.push_back(model + ": I beyond " + format_number(rf_.I_phi_floor()) + ", where phi(I) = phi_max - b I reaches " +
                  format_number(RheologyFunctions::phi_floor()) + "; phi is floored there");
  if (rf_.phi(s.inertia) >= k_.phi0)
    out.push_back(model + ": phi(I) >= phi0: no free volume, lambda <= 0");
  wet_.check(m_.d_large(), s.pressure, model, out);
}

std::string RheologySizeTerm::summary() const {
  return "d_small/d_large = " + format_number(m_.size_ratio()) + ", A = " + format_number(k_.A) +
         ", C = " + format_number(k_.C) + ", phi0 = " + format_number(k_.phi0) +
         ", lambda_power = " + format_number(k_.lambda_power) +
         (k_.A_I == 0.0 ? std::string() : ", A_I = " + format_number(k_.A_I));
}

}  // namespace segflow
