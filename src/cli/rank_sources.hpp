// Inputs of `segflow rank`, converted into the one table of measured steady IS and conditions:
// the user's CSV (models/rank_table.hpp), the JSON of `segflow --json` continuum tumbler runs and
// of `segflow dem --json` tumbler runs (or a stored DEM reference with its `dem_case`), and
// `segflow sweep` CSVs (whose rows are --set overrides of the sweep's case).
#pragma once
#include <string>
#include <vector>

#include "models/closure_ranking.hpp"

namespace segflow::cli {

struct RankSourceOptions {
  std::string case_name;          // the case of a sweep CSV, or of outputs that do not embed theirs
  std::vector<std::string> sets;  // the --set overrides that run used
};

// Throws InputError naming the file, line or key and what is expected; reads nothing else.
std::vector<RankPoint> load_rank_source(const std::string& path, const RankSourceOptions& o,
                                        std::vector<std::string>& notes);

}  // namespace segflow::cli
