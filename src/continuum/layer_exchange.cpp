// Layer-bed exchange of the tumbler: see layer_exchange.hpp.
#include "continuum/layer_exchange.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segflow {

LayerExchange::Kind LayerExchange::parse(const std::string& name) {
  if (name == "thin-layer") return ThinLayer;
  if (name == "mass-consistent") return MassConsistent;
  throw std::invalid_argument("layer exchange '" + name + "': allowed values are thin-layer, mass-consistent");
}

const char* LayerExchange::name(Kind k) { return k == ThinLayer ? "thin-layer" : "mass-consistent"; }

LayerExchange::LayerExchange(Kind kind, double a, double eta) : kind_(kind), a_(a), eta_(eta) {
  if (kind_ == MassConsistent && !(a_ > 0.0 && a_ < 1.0))
    throw std::invalid_argument("mass-consistent layer exchange needs 0 < delta0/L < 1");
}

double LayerExchange::s_bottom(double xi) const {
  const double q = 1.0 - xi * xi;
  if (kind_ == ThinLayer) return q;
  const double w = std::sqrt(std::max(0.0, q));
  return std::max(0.0, q * (1.0 - a_ * a_) - 2.0 * a_ * eta_ * w);
}

double LayerExchange::xi_of(double s) const {
  if (kind_ == ThinLayer) return std::sqrt(std::max(0.0, 1.0 - s));
  // (1 - a^2) w^2 - 2 a eta w = s for w = sqrt(1 - xi^2) >= 0, the larger root.
  const double b = 1.0 - a_ * a_, p = a_ * eta_;
  const double w = (p + std::sqrt(std::max(0.0, p * p + b * std::max(0.0, s)))) / b;
  return std::sqrt(std::max(0.0, 1.0 - w * w));
}

double LayerExchange::shear_factor(double xi) const {
  if (kind_ == ThinLayer) return 1.0;
  const double q = 1.0 - xi * xi;
  return q > 0.0 ? s_bottom(xi) / q : 0.0;
}

double LayerExchange::xi_clipped() const { return kind_ == ThinLayer || eta_ <= 0.0 ? 1.0 : xi_of(0.0); }

}  // namespace segflow
