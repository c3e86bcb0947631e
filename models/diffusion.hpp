// Diffusion models for D in Eq. 2-1 (m^2/s), registered by name like the closures.
#pragma once
#include "models/mixture.hpp"
#include "core/registry.hpp"
#include "models/closure.hpp"

namespace segflow {

class DiffusionModel {
 public:
  virtual ~DiffusionModel() = default;
  virtual double D(const FlowState& s) const = 0;  // m^2/s
  virtual bool depends_on_c() const { return false; }
};

using DiffusionRegistry = Registry<DiffusionModel, const Mixture&>;

}  // namespace segflow
