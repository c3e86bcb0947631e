// The rank table (models/rank_table.hpp): CSV round trip, and bad input naming file:line:column,
// the column and what is allowed.
#include <gtest/gtest.h>

#include <cmath>

#include "models/rank_table.hpp"

namespace segflow {
namespace {

const char* kHeader = "label,IS,drum_diameter_m,rpm,fill,rho1_kg_m3,rho2_kg_m3,d1_m,d2_m,theta_deg,theta_s_deg\n";

std::string error_of(const std::string& text) {
  try {
    parse_rank_table(text, "exp.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(RankTable, ReadsCommentsQuotesAndDefaults) {
  const std::string text = std::string("# my drum, 2026\n") + kHeader +
                           "\"run 1, glass/steel\",0.31,0.15,6,0.5,2500,7900,0.003,0.003,28,24\n"
                           "\n"
                           "run 2,0.25, 0.15 ,12,0.5,2500,7900,3e-3,3e-3,28,24\r\n";
  const auto pts = parse_rank_table(text, "exp.csv");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].label, "run 1, glass/steel");
  EXPECT_EQ(pts[0].source, "exp.csv:3");
  EXPECT_EQ(pts[1].source, "exp.csv:5");
  EXPECT_DOUBLE_EQ(pts[1].drum_diameter, 0.15);
  EXPECT_DOUBLE_EQ(pts[1].d1, 3e-3);
  EXPECT_DOUBLE_EQ(pts[1].c1, 0.5);        // default
  EXPECT_DOUBLE_EQ(pts[1].packing, 0.55);  // default
  EXPECT_TRUE(std::isnan(pts[1].shear_rate));
}

TEST(RankTable, RoundTripIsExact) {
  RankPoint p;
  p.label = "odd \"label\", with comma";
  p.IS = 0.1 + 0.2;  // not a short decimal
  p.IS_se = 1.0 / 3.0;
  p.drum_diameter = 0.084;
  p.rpm = 16.0;
  p.fill = 0.4678934856190231;
  p.rho1 = 2500;
  p.rho2 = 7900;
  p.d1 = 3e-3;
  p.d2 = 3e-3 * 0.7;
  p.c1 = 0.45;
  p.theta_deg = 26.472000061433707;
  p.shear_rate = 12.726439518465211;  // theta_s unset: allowed when the shear rate is given
  p.packing = 0.6;
  p.run_closure = "rheology";
  p.run_f_ratio = 0.123456789012345;
  RankPoint q = p;
  q.label = "second";
  q.rpm = 8.0;
  q.theta_s_deg = 22.5;
  q.shear_rate = RankPoint::kUnset;
  const std::string text = write_rank_table({p, q}, {{"ratio.general.drag", {1.5, INFINITY}}});
  const auto back = parse_rank_table(text, "rt.csv");
  ASSERT_EQ(back.size(), 2u);
  const RankPoint* in[] = {&p, &q};
  for (int k = 0; k < 2; ++k) {
    const RankPoint& a = *in[k];
    const RankPoint& b = back[k];
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.run_closure, b.run_closure);
    for (auto m : {&RankPoint::IS, &RankPoint::IS_se, &RankPoint::drum_diameter, &RankPoint::rpm, &RankPoint::fill,
                   &RankPoint::rho1, &RankPoint::rho2, &RankPoint::d1, &RankPoint::d2, &RankPoint::c1,
                   &RankPoint::theta_deg, &RankPoint::theta_s_deg, &RankPoint::shear_rate, &RankPoint::packing,
                   &RankPoint::run_f_ratio})
      EXPECT_TRUE(same(a.*m, b.*m)) << k << ": " << a.*m << " != " << b.*m;
  }
  EXPECT_EQ(write_rank_table(back, {{"ratio.general.drag", {1.5, INFINITY}}}), text);
}

TEST(RankTable, BadInputNamesFileLineColumnAndAllowed) {
  // Unknown column: its position in the header and the allowed names.
  std::string e = error_of("IS,drum_diameter_m,rpm,fil\n");
  EXPECT_NE(e.find("exp.csv:1:24: 'fil': unknown column; allowed: IS (required)"), std::string::npos) << e;
  EXPECT_NE(e.find("fill (required)"), std::string::npos) << e;
  // A required column missing.
  e = error_of("IS,drum_diameter_m,rpm,fill,rho1_kg_m3,rho2_kg_m3,d1_m,d2_m\n");
  EXPECT_NE(e.find("exp.csv:1:1: 'theta_deg': required column missing"), std::string::npos) << e;
  // Not a number: line 2, column of the field (label "a" at 1, IS at 3).
  e = error_of(std::string(kHeader) + "a,0.3x,0.15,6,0.5,2500,7900,0.003,0.003,28,24\n");
  EXPECT_NE(e.find("exp.csv:2:3: 'IS': '0.3x' is not a finite number"), std::string::npos) << e;
  // Out of range: fill = 1.5, column 14 on line 3 (after a comment line).
  e = error_of(std::string(kHeader) + "# c\na,0.3,0.15,6,1.5,2500,7900,0.003,0.003,28,24\n");
  EXPECT_NE(e.find("exp.csv:3:14: 'fill': value 1.5 is not allowed; expected 0 < fill < 1"), std::string::npos) << e;
  // Wrong field count.
  e = error_of(std::string(kHeader) + "a,0.3,0.15,6,0.5\n");
  EXPECT_NE(e.find("exp.csv:2:1: 5 fields, but the header has 11"), std::string::npos) << e;
  // Eq. 3-3 needs theta_s < theta when no shear rate is given.
  e = error_of(std::string(kHeader) + "a,0.3,0.15,6,0.5,2500,7900,0.003,0.003,28,30\n");
  EXPECT_NE(e.find("exp.csv:2:43: 'theta_s_deg': value 30 is not allowed; expected theta_s below theta"),
            std::string::npos)
      << e;
  // Empty required value.
  e = error_of(std::string(kHeader) + "a,,0.15,6,0.5,2500,7900,0.003,0.003,28,24\n");
  EXPECT_NE(e.find("exp.csv:2:3: 'IS': empty; a number is required"), std::string::npos) << e;
  // No header at all.
  e = error_of("# only a comment\n");
  EXPECT_NE(e.find("exp.csv:1:1: no header line"), std::string::npos) << e;
}

}  // namespace
}  // namespace segflow
