// What a time-periodic continuum run reports (the baffled drum, baffle_periodic.hpp): IS over
// the last period (time average, min, max, per phase bin of the baffle angle), how many periods
// the periodic state took, and the period-to-period change of the state.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

namespace segflow {

class Hdf5File;

struct PeriodicSummary {
  bool on = false;             // the run was periodic
  double period = 0.0;         // s
  bool converged = false;      // max |c(t + T) - c(t)| < tol reached
  double tol = 0.0;
  long periods = 0;            // periods integrated
  long periods_to_IS = 0;      // first period from which every period-mean IS is within 1 % of the last one
  double IS_mean = 0.0, IS_min = 0.0, IS_max = 0.0;  // last period: time average, min, max of IS(t)
  double IS_normalized_mean = 0.0;
  double IS_phase_mean = 0.0;  // mean of the phase bins' means (how the DEM scene averages a period)
  std::vector<double> IS_phase;               // last period, per bin of the baffle angle (bin p: [p, p+1) 360/P deg)
  std::vector<double> change_per_period;      // max |c(nT) - c((n-1)T)|
  std::vector<double> IS_mean_per_period;     // time-averaged IS of each period
  nlohmann::json layer_storage;               // output.layer_storage: the storage model's periodic kinematics (else null)
};

nlohmann::json periodic_json(const PeriodicSummary& s);
void write_periodic_h5(Hdf5File& f, const PeriodicSummary& s);

}  // namespace segflow
