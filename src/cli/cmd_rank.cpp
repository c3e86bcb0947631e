// `segflow rank FILE... [--case CASE] [--set k=v ...] [--out PREFIX]`: the thesis' Ch. 3 method
// (src/physics.md §4, D3). Measured steady IS against drum conditions, from a CSV of the user's
// experiments or from segflow's own outputs, and every registered closure ranked by Spearman
// |r_s| between IS and its f/f_crit. Writes PREFIX.csv (ranking), PREFIX_points.csv (the table,
// readable back, with the ratio.* columns), PREFIX.json and PREFIX.png, all or none.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/rank_plot.hpp"
#include "cli/rank_sources.hpp"
#include "io/atomic_file.hpp"
#include "io/json_number.hpp"
#include "models/rank_table.hpp"

namespace segflow::cli {
namespace {

struct RankCliOptions {
  std::vector<std::string> inputs;
  RankSourceOptions source;
  std::string out = "rank";
  bool json = false;
  RankOptions rank;
} opt;

std::string g(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

DerivedColumns derived_columns(const RankResult& r) {
  DerivedColumns d;
  std::vector<double> Pg, Pm, gd;
  for (const auto& f : r.flows) {
    Pg.push_back(f.pressure_grain);
    Pm.push_back(f.pressure_mid);
    gd.push_back(f.shear_rate);
  }
  d.push_back({"ratio.shear_rate_used_1_s", gd});
  d.push_back({"ratio.pressure_eq3_11_Pa", Pg});
  d.push_back({"ratio.pressure_mid_layer_Pa", Pm});
  for (const auto& c : r.closures) {
    if (c.general.empty()) continue;
    d.push_back({"ratio.general." + c.closure, c.general});
    if (!c.closed.empty()) d.push_back({"ratio.printed." + c.closure, c.closed});
    d.push_back({"ratio.mid_layer." + c.closure, c.mid});
  }
  return d;
}

std::string ranking_csv(const RankResult& r) {
  std::string s = "rank,closure,n,r_s,abs_r_s,se_bootstrap,p_value,p_exact,p_first,r_s_printed_form,r_s_mid_layer,note\n";
  for (const auto& c : r.closures) {
    std::string note = c.note;
    for (auto& ch : note)
      if (ch == '"') ch = '\'';
    s += (c.ranked ? std::to_string(c.rank) : std::string("")) + "," + c.closure + "," + std::to_string(c.stats.n) + "," +
         exact_number(c.stats.r_s) + "," + exact_number(std::abs(c.stats.r_s)) + "," + exact_number(c.stats.se) + "," +
         exact_number(c.stats.p_value) + "," + (c.ranked ? (c.stats.p_exact ? "1" : "0") : "") + "," +
         (c.ranked ? exact_number(c.p_first) : "") + "," + (c.r_s_closed ? exact_number(*c.r_s_closed) : "") + "," +
         (c.r_s_mid ? exact_number(*c.r_s_mid) : "") + ",\"" + note + "\"\n";
  }
  return s;
}

nlohmann::json ranking_json(const std::vector<RankPoint>& pts, const RankResult& r, const std::vector<std::string>& notes) {
  nlohmann::json j;
  j["method"] = "Spearman r_s between steady IS and f/f_crit = d sqrt(omega gamma_dot)/(2 pi |w_s|) (Eq. 3-4), w_s at the "
                "one-grain-deep pressure rho_avg g d cos(theta) (Eq. 3-11, physics.md D3); printed forms Eq. 3-7, 3-12, "
                "3-16, 3-19; mid-layer: w_s at the continuum's lithostatic pressure at y = -delta0/2";
  j["bootstrap_resamples"] = opt.rank.bootstrap;
  j["seed"] = opt.rank.seed;
  j["parameter_set"] = r.parameter_set;
  j["notes"] = notes;
  auto& cl = j["closures"] = nlohmann::json::array();
  for (const auto& c : r.closures) {
    nlohmann::json e = {{"closure", c.closure}, {"ranked", c.ranked}, {"note", c.note}};
    if (c.ranked)
      e.update({{"rank", c.rank}, {"n", c.stats.n}, {"r_s", c.stats.r_s}, {"abs_r_s", std::abs(c.stats.r_s)},
                {"se_bootstrap", json_number(c.stats.se)}, {"p_value", c.stats.p_value}, {"p_exact", c.stats.p_exact},
                {"p_first", c.p_first}, {"r_s_printed_form", c.r_s_closed ? nlohmann::json(*c.r_s_closed) : nlohmann::json()},
                {"r_s_mid_layer", c.r_s_mid ? nlohmann::json(*c.r_s_mid) : nlohmann::json()}});
    cl.push_back(e);
  }
  auto& pj = j["points"] = nlohmann::json::array();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    const auto& f = r.flows[i];
    nlohmann::json e = {{"label", p.label}, {"source", p.source}, {"IS", p.IS}, {"IS_se", json_number(p.IS_se)},
                        {"drum_diameter_m", p.drum_diameter}, {"rpm", p.rpm}, {"fill", p.fill},
                        {"rho1_kg_m3", p.rho1}, {"rho2_kg_m3", p.rho2}, {"d1_m", p.d1}, {"d2_m", p.d2}, {"c1", p.c1},
                        {"theta_deg", p.theta_deg}, {"theta_s_deg", json_number(p.theta_s_deg)},
                        {"shear_rate_used_1_s", f.shear_rate}, {"pressure_eq3_11_Pa", f.pressure_grain},
                        {"pressure_mid_layer_Pa", f.pressure_mid}, {"delta0_m", f.delta0}};
    if (!p.run_closure.empty()) e["run"] = {{"closure", p.run_closure}, {"f_over_f_crit_mid_layer", json_number(p.run_f_ratio)}};
    for (const auto& c : r.closures) {
      if (c.general.empty()) continue;
      e["f_over_f_crit"][c.closure] = {{"general", json_number(c.general[i])},
                                       {"printed_form", c.closed.empty() ? nlohmann::json() : json_number(c.closed[i])},
                                       {"mid_layer", json_number(c.mid[i])}};
    }
    pj.push_back(e);
  }
  return j;
}

void print_ranking(const std::vector<RankPoint>& pts, const RankResult& r, const std::vector<std::string>& notes) {
  std::cout << "segflow rank: " << pts.size() << " points; f/f_crit by Eq. 3-4 with w_s at P = rho_avg g d cos(theta) "
               "(Eq. 3-11, one grain deep); closure constants from parameter set '"
            << r.parameter_set << "'\n\n";
  std::printf("%-5s %-17s %8s %7s %9s %8s %10s %10s\n", "rank", "closure", "r_s", "SE", "p", "P(first)", "r_s print",
              "r_s mid");
  for (const auto& c : r.closures) {
    if (!c.ranked) continue;
    std::printf("%-5d %-17s %8.4f %7s %9s %8.3f %10s %10s\n", c.rank, c.closure.c_str(), c.stats.r_s, g(c.stats.se, "%.3f").c_str(),
                (g(c.stats.p_value, "%.3g") + (c.stats.p_exact ? "" : "*")).c_str(), c.p_first,
                c.r_s_closed ? g(*c.r_s_closed, "%.4f").c_str() : "-", c.r_s_mid ? g(*c.r_s_mid, "%.4f").c_str() : "-");
  }
  std::printf("(SE: bootstrap over %zu resamples; p: two-sided permutation test, * = Monte Carlo, else exact; P(first): "
              "share of resamples in which the closure has the largest |r_s|)\n",
              opt.rank.bootstrap);
  for (const auto& c : r.closures)
    if (c.ranked && !c.note.empty()) std::cout << "  " << c.closure << ": " << c.note << "\n";
  for (const auto& c : r.closures)
    if (!c.ranked) std::cout << "not ranked: " << c.closure << ": " << c.note << "\n";
  std::cout << "\n";
  std::printf("%-44s %8s", "point", "IS");
  for (const auto& c : r.closures)
    if (c.ranked) std::printf(" %12.12s", c.closure.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::printf("%-44.44s %8.4f", pts[i].label.c_str(), pts[i].IS);
    for (const auto& c : r.closures)
      if (c.ranked) std::printf(" %12s", g(c.general[i], "%.4g").c_str());
    std::printf("\n");
  }
  std::fflush(stdout);
  for (const auto& n : notes) std::cout << "note: " << n << "\n";
}

int rank_command() {
  check_destination(opt.out + ".json", "--out");  // before any work (exit 2)
  std::vector<RankPoint> pts;
  std::vector<std::string> notes;
  for (const auto& in : opt.inputs)
    for (auto& p : load_rank_source(in, opt.source, notes)) pts.push_back(std::move(p));
  const RankResult r = rank_closures(pts, opt.rank);
  // Everything is computed: write each file under its temporary name, then move all into place.
  const std::vector<std::pair<std::string, std::string>> texts = {
      {opt.out + ".csv", ranking_csv(r)},
      {opt.out + "_points.csv", write_rank_table(pts, derived_columns(r))},
      {opt.out + ".json", ranking_json(pts, r, notes).dump(2) + "\n"}};
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> moves;  // temporary -> final
  for (const auto& [path, _] : texts) moves.emplace_back(temporary_path(path), path);
  moves.emplace_back(temporary_path(opt.out + ".png"), opt.out + ".png");
  try {
    for (std::size_t k = 0; k < texts.size(); ++k) write_text_atomically(moves[k].first, texts[k].second);
    save_rank_plot(moves.back().first.string(), pts, r);
    for (const auto& [tmp, final_path] : moves) std::filesystem::rename(tmp, final_path);
  } catch (...) {
    std::error_code ec;
    for (const auto& [tmp, _] : moves) std::filesystem::remove(tmp, ec);
    throw;
  }
  if (opt.json) {
    std::cout << ranking_json(pts, r, notes).dump(2) << "\n";
  } else {
    print_ranking(pts, r, notes);
    std::cout << "wrote " << opt.out << ".csv, " << opt.out << "_points.csv, " << opt.out << ".json, " << opt.out << ".png\n";
  }
  return 0;
}

const Commands::Registration reg(
    {"rank", "rank the closures by Spearman |r_s| between measured steady IS and f/f_crit (thesis Ch. 3)",
     [](CLI::App& sub) -> std::function<int()> {
       sub.add_option("inputs", opt.inputs,
                      "CSV of measured IS and conditions (columns: IS, drum_diameter_m, rpm, fill, rho1_kg_m3, "
                      "rho2_kg_m3, d1_m, d2_m, theta_deg; optional label, IS_se, c1, theta_s_deg, shear_rate_1_s, "
                      "packing), `segflow sweep` CSV, `segflow --json` or `segflow dem --json` output")
           ->required();
       sub.add_option("--case", opt.source.case_name,
                      "the case a sweep CSV (or an output without its embedded case) ran with");
       sub.add_option("--set", opt.source.sets, "the --set overrides that run used")->take_all();
       sub.add_option("--out", opt.out, "output prefix: PREFIX.csv, PREFIX_points.csv, PREFIX.json, PREFIX.png (default rank)");
       sub.add_option("--bootstrap", opt.rank.bootstrap, "bootstrap resamples for SE and P(first) (default 2000)")
           ->check(CLI::Range(100, 1000000));
       sub.add_option("--seed", opt.rank.seed, "random seed of the bootstrap and permutations");
       sub.add_option("--parameter-set", opt.rank.parameter_set,
                      "closure constants: dem-fit (default, as the runs), thesis, or a .toml from `segflow calibrate`");
       sub.add_flag("--json", opt.json, "print the result as one JSON object");
       return rank_command;
     }});

}  // namespace
}  // namespace segflow::cli
