// The CSV table `segflow rank` reads and writes: one measured steady IS per line with its drum
// conditions. The same columns are written back (plus derived `ratio.*` columns, ignored on
// input), so a table segflow writes reads back unchanged.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "models/closure_ranking.hpp"

namespace segflow {

// Column names, the required ones first.
const std::vector<std::string>& rank_table_required_columns();
const std::vector<std::string>& rank_table_optional_columns();

// Throws InputError naming file:line:column, the column and the allowed values.
std::vector<RankPoint> parse_rank_table(const std::string& text, const std::string& file);
std::vector<RankPoint> read_rank_table(const std::string& path);

// Per point, extra derived columns (e.g. "ratio.general.drag"): written after the inputs.
using DerivedColumns = std::vector<std::pair<std::string, std::vector<double>>>;
std::string write_rank_table(const std::vector<RankPoint>& points, const DerivedColumns& derived = {});

// Shortest decimal that reads back to the same double; empty for NaN, "inf" for infinity.
std::string exact_number(double v);

}  // namespace segflow
