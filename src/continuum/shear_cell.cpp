// Plane shear cell (src/physics.md §2.1): 1-D finite volumes in y on 0 <= y <= H, walls at both
// ends (zero flux), linear or exponential velocity profile, modified or full gravity.
#include <cmath>
#include <set>

#include "continuum/face_flux.hpp"
#include "continuum/regime_checks.hpp"
#include "continuum/geometry_registry.hpp"
#include "continuum/mixture.hpp"
#include "core/case.hpp"
#include "io/hdf5_file.hpp"
#include "io/png_image.hpp"
#include "models/closure.hpp"
#include "models/diffusion.hpp"

namespace segflow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void declare_shear_cell_keys(Schema& s) {
  s.add(real_key("geometry.height", "m", 0.135, 0.0, 100.0, "bed depth H (default 15 d of 9 mm)", true));
  s.add_table_doc("flow", "Imposed shear and confining pressure.");
  s.add(real_key("flow.shear_rate", "1/s", 20.0, 0.0, 1e5, "shear rate (exponential profile: at the moving wall y = H)", true));
  s.add(real_key("flow.pressure", "Pa", 78.0, 0.0, 1e9, "confining pressure at the moving wall", true));
  s.add(string_key("flow.gravity", std::string("modified"), {"modified", "full"},
                   "modified: only intruders feel gravity, P uniform; full: lithostatic P(y) = P_wall + phi rho g (H - y)"));
  s.add(string_key("flow.profile", std::string("linear"), {"linear", "exponential"},
                   "velocity profile: linear (gamma_dot = U/H) or exponential u = U exp(-(H-y)/l) (annular cell, Ch. 5)"));
  s.add(real_key("flow.decay_length", "m", std::nullopt, 0.0, 100.0, "decay length l of the exponential profile", true));
  s.add(real_key("flow.packing_fraction", "-", 0.55, 0.3, 0.74, "solid fraction for the lithostatic weight (full gravity)"));
  s.add(int_key("numerics.cells", 100, 4, 1000000, "finite-volume cells across the depth"));
  s.add_table_doc("output", "What is measured and written.");
  s.add(int_key("output.boxes", 20, 2, 100000, "equal boxes in y for the intensity of segregation (Eq. 3-20)"));
}

class ShearCell final : public ContinuumProblem, public FvSystem {
 public:
  explicit ShearCell(const ProblemInputs& in)
      : mix_(*in.mixture), closure_(in.closure), diffusion_(in.diffusion), warnings_(in.warnings) {
    const Case& c = *in.c;
    H_ = c.real("geometry.height");
    n_ = static_cast<std::size_t>(c.integer("numerics.cells"));
    dy_ = H_ / static_cast<double>(n_);
    boxes_ = static_cast<std::size_t>(c.integer("output.boxes"));
    if (boxes_ > n_) c.fail("output.boxes", "more IS boxes (" + std::to_string(boxes_) + ") than cells (" + std::to_string(n_) + "); use at most numerics.cells boxes");
    initial_ = c.str("initial.state");
    const double shear = c.real("flow.shear_rate"), P_wall = c.real("flow.pressure");
    const bool exponential = c.str("flow.profile") == "exponential";
    double ell = 0.0;
    if (exponential) {
      if (!c.given("flow.decay_length")) c.fail("flow.profile", "the exponential profile needs flow.decay_length (m) > 0");
      ell = c.real("flow.decay_length");
    } else if (c.given("flow.decay_length")) {
      c.fail("flow.decay_length", "only used with flow.profile = \"exponential\"");
    }
    const bool full_gravity = c.str("flow.gravity") == "full";
    const double phi = c.real("flow.packing_fraction");
    const double d = mix_.d_mean(mix_.c0), rho = mix_.rho_mean(mix_.c0);
    if (H_ < 5.0 * d) warnings_.push_back("geometry.height is under 5 particle diameters: a continuum description is doubtful");

    face_state_.resize(n_ + 1);
    w_face_.assign(n_ + 1, 0.0);
    D_face_.assign(n_ + 1, 0.0);
    std::set<std::string> validity;
    for (std::size_t j = 0; j <= n_; ++j) {
      const double y = static_cast<double>(j) * dy_;
      FlowState& s = face_state_[j];
      s.c = mix_.c0;
      s.shear_rate = exponential ? shear * std::exp(-(H_ - y) / ell) : shear;
      s.pressure = full_gravity ? P_wall + phi * rho * mix_.g * (H_ - y) : P_wall;
      s.inertia = s.shear_rate * d * std::sqrt(rho / s.pressure);
      s.g_n = mix_.g;
      w_face_[j] = closure_->w_s(s);
      D_face_[j] = diffusion_->D(s);
      for (auto& w : closure_->validity_warnings(s)) validity.insert(w);
      I_min_ = std::min(I_min_, s.inertia);
      I_max_ = std::max(I_max_, s.inertia);
    }
    warnings_.insert(warnings_.end(), validity.begin(), validity.end());
    if (auto w = free_fall_warning(w_face_, mix_.g, mix_.d_large(), closure_->terms()); !w.empty()) warnings_.push_back(w);
    c_dep_closure_ = closure_->depends_on_c();
    c_dep_diffusion_ = diffusion_->depends_on_c();
    mid_ = face_state_[n_ / 2];
    const double w = w_face_[n_ / 2], D = D_face_[n_ / 2];
    Pe_ = D > 0 ? w * H_ / D : kInf;
    if (D == 0.0 && w == 0.0) warnings_.push_back("w_s = 0 and D = 0: nothing evolves");
    weights_.assign(n_, dy_);
    slope_.resize(n_);
    flux_.resize(n_ + 1);
    const auto c0 = initial_state();
    for (std::size_t i = 0; i < n_; ++i) initial_mass_ += static_cast<long double>(weights_[i]) * c0[i];
  }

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

  void write_fields(Hdf5File& out, double, const double* c) const override {
    std::vector<double> yc(n_), yf(n_ + 1), I(n_ + 1), gd(n_ + 1), P(n_ + 1);
    for (std::size_t i = 0; i < n_; ++i) yc[i] = (static_cast<double>(i) + 0.5) * dy_;
    for (std::size_t j = 0; j <= n_; ++j) {
      yf[j] = static_cast<double>(j) * dy_;
      I[j] = face_state_[j].inertia;
      gd[j] = face_state_[j].shear_rate;
      P[j] = face_state_[j].pressure;
    }
    out.write("/mesh/y", yc, "m", "cell centres");
    out.write("/mesh/y_faces", yf, "m", "cell faces");
    out.write("/final/c", std::vector<double>(c, c + n_), "-", "volume fraction of species 1");
    out.write("/final/w_s_faces", w_face_, "m/s", "segregation velocity at the faces (c = c0)");
    out.write("/final/D_faces", D_face_, "m^2/s", "diffusivity at the faces (c = c0)");
    out.write("/final/inertia_faces", I, "-", "inertia number at the faces");
    out.write("/final/shear_rate_faces", gd, "1/s", "shear rate at the faces");
    out.write("/final/pressure_faces", P, "Pa", "pressure at the faces");
  }

  void write_pictures(const std::string& stem, double t, const double* c) const override {
    PlotSeries profile{{}, {}, {0.8, 0.15, 0.15}, "c (species 1)"};
    for (std::size_t i = 0; i < n_; ++i) {
      profile.x.push_back(c[i]);
      profile.y.push_back((static_cast<double>(i) + 0.5) * dy_ / H_);
    }
    char title[128];
    std::snprintf(title, sizeof title, "shear cell concentration at t = %.4g s", t);
    save_line_plot(stem + "_profile.png", {profile}, "c", "y / H", title);
  }

  nlohmann::json regime() const override {
    return {{"I_min", I_min_}, {"I_max", I_max_}, {"Peclet", Pe_}, {"cell_Peclet", Pe_ / static_cast<double>(n_)},
            {"w_s_mid_m_per_s", w_face_[n_ / 2]}, {"D_mid_m2_per_s", D_face_[n_ / 2]},
            {"shear_rate_mid_1_per_s", mid_.shear_rate}, {"pressure_mid_Pa", mid_.pressure}, {"cells", n_}};
  }
  std::vector<std::string> warnings() const override { return warnings_; }
  std::vector<std::string> closure_terms() const override { return closure_->terms(); }

  // For tests: the mean face values at c0.
  double H() const { return H_; }

 private:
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
  double I_min_ = kInf, I_max_ = -kInf;
};

const GeometryRegistry::Registration registration({
    "shear_cell",
    "plane shear cell: 1-D in y, walls at y = 0 and y = H (src/physics.md §2.1)",
    declare_shear_cell_keys,
    [](const ProblemInputs& in) -> std::unique_ptr<ContinuumProblem> { return std::make_unique<ShearCell>(in); }});

}  // namespace
}  // namespace segflow
