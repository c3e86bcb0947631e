// Layer-bed exchange of the tumbler: see layer_exchange.hpp.
#include "continuum/layer_exchange.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segflow {

LayerExchange::Kind LayerExchange::parse(const std::string& name) {
  if (name == "thin-layer") return ThinLayer;
  if (name == "mass-consistent") return MassConsistent;
  if (name == "balanced-depth") return BalancedDepth;
  throw std::invalid_argument("layer exchange '" + name + "': allowed values are thin-layer, mass-consistent, balanced-depth");
}

const char* LayerExchange::name(Kind k) {
  return k == ThinLayer ? "thin-layer" : k == MassConsistent ? "mass-consistent" : "balanced-depth";
}

LayerExchange::LayerExchange(Kind kind, double a, double eta) : kind_(kind), a_(a), eta_(eta) {
  if (kind_ == MassConsistent && !(a_ > 0.0 && a_ < 1.0))
    throw std::invalid_argument("mass-consistent layer exchange needs 0 < delta0/L < 1");
  if (kind_ == BalancedDepth) {
    if (!(a_ > 0.0 && a_ < 1.0)) throw std::invalid_argument("balanced-depth layer exchange needs 0 < delta0/L < 1");
    k_ = 1.0 / (a_ * a_) + 1.0;
    w_cap_ = eta_ < 0.0 ? -2.0 * eta_ / a_ : 0.0;
  }
}

double LayerExchange::depth(double xi) const {
  const double w = std::sqrt(std::max(0.0, 1.0 - xi * xi));
  if (kind_ != BalancedDepth || capped(w)) return a_ * w;
  // The positive root of k d^2 + 2 eta d - w^2 = 0, in the form without cancellation.
  return w * w / (eta_ + std::sqrt(eta_ * eta_ + k_ * w * w));
}

double LayerExchange::s_bottom(double xi) const {
  const double q = 1.0 - xi * xi;
  if (kind_ == ThinLayer) return q;
  const double w = std::sqrt(std::max(0.0, q));
  if (!capped(w)) {
    const double d = depth(xi);
    return d * d / (a_ * a_);
  }
  return std::max(0.0, q * (1.0 - a_ * a_) - 2.0 * a_ * eta_ * w);
}

double LayerExchange::xi_of(double s) const {
  if (kind_ == ThinLayer) return std::sqrt(std::max(0.0, 1.0 - s));
  if (kind_ == BalancedDepth && s > w_cap_ * w_cap_) {
    // s_b = d^2/a^2 inverts to d = a sqrt(s), and the balance gives w^2 = k d^2 + 2 eta d.
    const double d = a_ * std::sqrt(s);
    return std::sqrt(std::max(0.0, 1.0 - (k_ * d * d + 2.0 * eta_ * d)));
  }
  // (1 - a^2) w^2 - 2 a eta w = s for w = sqrt(1 - xi^2) >= 0, the larger root.
  const double b = 1.0 - a_ * a_, p = a_ * eta_;
  const double w = (p + std::sqrt(std::max(0.0, p * p + b * std::max(0.0, s)))) / b;
  return std::sqrt(std::max(0.0, 1.0 - w * w));
}

double LayerExchange::shear_factor(double xi) const {
  if (kind_ == ThinLayer) return 1.0;
  const double q = 1.0 - xi * xi;
  if (!capped(std::sqrt(std::max(0.0, q)))) return 1.0;  // the layer keeps its own shear rate
  return q > 0.0 ? s_bottom(xi) / q : 0.0;
}

double LayerExchange::xi_clipped() const {
  return kind_ == ThinLayer || kind_ == BalancedDepth || eta_ <= 0.0 ? 1.0 : xi_of(0.0);
}

}  // namespace segflow
