// Segregation-velocity closures: the interface every model in models/ implements, and the
// registry that maps a name to a factory. A closure returns the relative segregation velocity
// w_s (m/s) in the flux J_s = w_s c (1 - c) (Eq. 2-1); w_s > 0 means species 1 rises.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "models/mixture.hpp"
#include "core/params.hpp"
#include "core/registry.hpp"

namespace segflow {

// The local state of the flow that a closure sees, supplied by the geometry.
struct FlowState {
  double c = 0.5;           // volume fraction of species 1
  double shear_rate = 0.0;  // 1/s
  double pressure = 0.0;    // Pa
  double inertia = 0.0;     // I = gamma_dot d sqrt(rho/P), bulk d and rho (Eq. 2-4)
  double g_n = 9.81;        // m/s^2, gravity normal to the flow (shear cell: g; tumbler: g cos theta)
  double tan_theta = 0.0;   // tan of the dynamic angle of repose (tumbler only; 0 in a shear cell)
};

// Everything a closure may read besides its own parameters.
struct ClosureContext {
  const Mixture* mixture = nullptr;
  ParamValues rheology;  // the resolved [rheology] table (shared rheology functions)
};

class Closure {
 public:
  virtual ~Closure() = default;
  // m/s; > 0 when species 1 rises.
  virtual double w_s(const FlowState& s) const = 0;
  // True when w_s depends on c (then the FV scheme and the Jacobian account for it).
  virtual bool depends_on_c() const { return false; }
  // Analytic dw_s/dc where the model provides it (checked against finite differences in tests).
  virtual bool has_dws_dc() const { return false; }
  virtual double dws_dc(const FlowState&) const { return 0.0; }
  // Warnings when the state lies outside the model's validity regime (empty when fine).
  virtual std::vector<std::string> validity_warnings(const FlowState&) const { return {}; }
  // Which terms the model used and why (the `rheology` family reports its composition).
  virtual std::vector<std::string> terms() const { return {}; }
};

using ClosureRegistry = Registry<Closure, const ClosureContext&>;

}  // namespace segflow
