// Plane shear cell (src/physics.md §2.1): case keys, construction and registration; the scheme
// is in shear_cell.hpp.
#include <cmath>
#include <set>

#include "continuum/shear_cell.hpp"

#include "continuum/regime_checks.hpp"
#include "core/case.hpp"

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

const GeometryRegistry::Registration registration({
    "shear_cell",
    "plane shear cell: 1-D in y, walls at y = 0 and y = H (src/physics.md §2.1)",
    declare_shear_cell_keys,
    [](const ProblemInputs& in) -> std::unique_ptr<ContinuumProblem> { return std::make_unique<ShearCell>(in); }});

}  // namespace

ShearCell::ShearCell(const ProblemInputs& in, std::size_t cells)
    : in_(in),
      mix_(*in.mixture), closure_(in.closure), diffusion_(in.diffusion), warnings_(in.warnings) {
  const Case& c = *in.c;
  H_ = c.real("geometry.height");
  n_ = cells > 0 ? cells : static_cast<std::size_t>(c.integer("numerics.cells"));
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

std::vector<double> ShearCell::prolong(const ContinuumProblem& other, const double* c) const {
  const auto* o = dynamic_cast<const ShearCell*>(&other);
  if (!o || o->H_ != H_) return {};
  std::vector<double> out(n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    const double a = static_cast<double>(i) * dy_, b = a + dy_;
    const auto first = static_cast<std::size_t>(std::floor(a / o->dy_));
    for (std::size_t k = std::min(first, o->n_ - 1); k < o->n_ && static_cast<double>(k) * o->dy_ < b; ++k) {
      const double overlap = std::min(b, (k + 1) * o->dy_) - std::max(a, k * o->dy_);
      if (overlap > 0) out[i] += c[k] * overlap / dy_;
    }
  }
  return out;
}

}  // namespace segflow
