// Scene shear_cell: the report of a finished run (steady window, series and their steady means,
// intruder velocity fits, profiles, the JSON summary, the optional CSV).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dem/scenes/shear_cell/drive.hpp"
#include "io/hdf5_file.hpp"
#include "measure/intensity.hpp"

namespace segflow::dem::scenes::shear_cell {

double steady_start(Record& rec, const Spec& sp, const Schedule& sc, const LidControl& lc);
nlohmann::json write_series(Record& rec, double t_steady, int batches, Hdf5File& out);

struct IntruderFit {
  std::vector<double> slopes, slope_se, track_t0, track_t1, win_slopes;
  double ws = kNaN, ws_se = kNaN, ww = kNaN, ww_se = kNaN;
};

IntruderFit fit_intruders(const Case& c, const Spec& sp, Record& rec);
void write_intruders(const IntruderFit& r, const Record& rec, int n_intr, Hdf5File& out);
void write_profiles(const Record& rec, Hdf5File& out);
void summary_rheology(nlohmann::json& j, Record& rec, const Cell& cell, const Spec& sp, double t_steady,
                      nlohmann::json& steady);
void summary_segregation(nlohmann::json& j, const Case& c, const Spec& sp, const IntruderFit& r);
void summary_run(nlohmann::json& j, const Cell& cell, const Spec& sp, const IntruderFit& r, double t_steady,
                 const Record& rec, const LidControl& lc, double wall_s);
// Written at the end of a finished run only (no partial output).
void write_series_csv(const Case& c, const std::string& key, const std::vector<Series>& S);

}  // namespace segflow::dem::scenes::shear_cell
