// The picture of `segflow rank`: one panel per ranked closure, steady IS against f/f_crit
// (log axis, Eq. 3-4 with the Eq. 3-11 pressure), points coloured by rho_light/rho_heavy.
#pragma once
#include <string>
#include <vector>

#include "models/closure_ranking.hpp"

namespace segflow::cli {

void save_rank_plot(const std::string& path, const std::vector<RankPoint>& points, const RankResult& r);

}  // namespace segflow::cli
