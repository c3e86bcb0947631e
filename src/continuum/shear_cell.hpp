// Plane shear cell (src/physics.md §2.1): 1-D finite volumes in y on 0 <= y <= H, walls at both
// ends (zero flux), linear or exponential velocity profile, modified or full gravity.
// Keys and registration: shear_cell.cpp; HDF5/PNG: shear_cell_output.cpp.
#pragma once
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "continuum/face_flux.hpp"
#include "continuum/geometry_registry.hpp"
#include "models/closure.hpp"
#include "models/diffusion.hpp"
#include "models/mixture.hpp"

namespace segflow {

class ShearCell final : public ContinuumProblem, public FvSystem {
 public:
  // cells: numerics.cells unless > 0 (grid sequencing).
  explicit ShearCell(const ProblemInputs& in, std::size_t cells = 0);

  // FvSystem
  std::size_t size() const override { return n_; }
  const std::vector<double>& mass_weights() const override { return weights_; }

  void rhs(double, const double* c, double* dcdt) override {
    slope_[0] = slope_[n_ - 1] = 0.0;  // first order in the wall cells
    for (std::size_t i = 1; i + 1 < n_; ++i) slope_[i] = limited_slope(c[i] - c[i - 1], c[i + 1] - c[i]);
    flux_[0] = flux_[n_] = 0.0;  // walls: exactly no flux
    for (std::size_t j = 1; j < n_; ++j) {
      const double cL = c[j - 1] + 0.5 * slope_[j - 1];
      const double cR = c[j] - 0.5 * slope_[j];
      double w = w_face_[j], D = D_face_[j];
      if (c_dep_closure_ || c_dep_diffusion_) {
        FlowState s = face_state_[j];
        s.c = clip01(0.5 * (cL + cR));
        if (c_dep_closure_) w = closure_->w_s(s);
        if (c_dep_diffusion_) D = diffusion_->D(s);
      }
      flux_[j] = godunov_segregation_flux(cL, cR, w) - D * (c[j] - c[j - 1]) / dy_;
    }
    for (std::size_t i = 0; i < n_; ++i) dcdt[i] = -(flux_[i + 1] - flux_[i]) / dy_;
  }

  SparsityPattern jacobian_pattern() const override {
    std::vector<std::vector<long>> rows(n_);
    for (long i = 0; i < static_cast<long>(n_); ++i)
      for (long k = i - 2; k <= i + 2; ++k)
        if (k >= 0 && k < static_cast<long>(n_)) rows[i].push_back(k);
    return SparsityPattern::from_row_stencils(rows);
  }

  // ContinuumProblem
  FvSystem& system() override { return *this; }
  std::string name() const override { return "shear_cell"; }
  std::size_t resolution() const override { return n_; }
  std::unique_ptr<ContinuumProblem> at_resolution(std::size_t n) const override {
    if (n < boxes_) return nullptr;  // the IS boxes need at least one cell each
    return std::make_unique<ShearCell>(in_, n);
  }
  // Cell averages of the other grid's piecewise-constant profile.
  std::vector<double> prolong(const ContinuumProblem& other, const double* c) const override;

  std::vector<double> initial_state() const override {
    std::vector<double> c(n_, mix_.c0);
    if (initial_ == "mixed") return c;
    // Species 1 fills a layer of thickness c0 H, on top (segregated) or at the bottom (inverted).
    const double lo = initial_ == "segregated" ? (1.0 - mix_.c0) * H_ : 0.0, hi = lo + mix_.c0 * H_;
    for (std::size_t i = 0; i < n_; ++i) {
      const double a = static_cast<double>(i) * dy_, b = a + dy_;
      c[i] = std::max(0.0, std::min(b, hi) - std::max(a, lo)) / dy_;
    }
    return c;
  }

  std::vector<double> box_concentrations(double, const double* c) const override {
    std::vector<double> C(boxes_, 0.0);
    const double h = H_ / static_cast<double>(boxes_);
    for (std::size_t i = 0; i < n_; ++i) {
      const double a = static_cast<double>(i) * dy_, b = a + dy_;
      const auto first = static_cast<std::size_t>(std::floor(a / h));
      for (std::size_t k = first; k < boxes_ && static_cast<double>(k) * h < b; ++k) {
        const double overlap = std::min(b, (k + 1) * h) - std::max(a, k * h);
        if (overlap > 0) C[k] += c[i] * overlap / h;
      }
    }
    return C;
  }

  double relaxation_rate() const override {
    // Slowest mode: pi^2 D / H^2 for diffusion, plus the advective gap w^2/(4D) (-> w/H as D -> 0).
    const double w = std::abs(w_face_[n_ / 2]), D = D_face_[n_ / 2];
    const double lambda = M_PI * M_PI * D / (H_ * H_) + w * w / (4.0 * D + w * H_ + 1e-300);
    return lambda > 0 ? lambda : 1.0;
  }

  nlohmann::json regime() const override {
    return {{"I_min", I_min_}, {"I_max", I_max_}, {"Peclet", Pe_}, {"cell_Peclet", Pe_ / static_cast<double>(n_)},
            {"w_s_mid_m_per_s", w_face_[n_ / 2]}, {"D_mid_m2_per_s", D_face_[n_ / 2]},
            {"shear_rate_mid_1_per_s", mid_.shear_rate}, {"pressure_mid_Pa", mid_.pressure}, {"cells", n_}};
  }
  std::vector<std::string> warnings() const override { return warnings_; }
  std::vector<std::string> closure_terms() const override { return closure_->terms(); }

  // For the writer and tests: the grid and the face values at c = c0.
  double H() const { return H_; }
  std::size_t cells() const { return n_; }
  double dy() const { return dy_; }
  const std::vector<FlowState>& face_states() const { return face_state_; }
  const std::vector<double>& w_faces() const { return w_face_; }
  const std::vector<double>& D_faces() const { return D_face_; }

 private:
  ProblemInputs in_;  // for at_resolution: points to the case, which outlives the run
  Mixture mix_;
  std::shared_ptr<const Closure> closure_;
  std::shared_ptr<const DiffusionModel> diffusion_;
  std::vector<std::string> warnings_;
  double H_ = 0, dy_ = 0, Pe_ = 0;
  std::size_t n_ = 0, boxes_ = 0;
  std::string initial_;
  std::vector<FlowState> face_state_;
  FlowState mid_;
  std::vector<double> w_face_, D_face_, weights_, slope_, flux_;
  bool c_dep_closure_ = false, c_dep_diffusion_ = false;
  double I_min_ = std::numeric_limits<double>::infinity(), I_max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace segflow
