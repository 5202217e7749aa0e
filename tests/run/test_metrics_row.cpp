// The metrics table: header and rows from one table of columns, and rows bitwise those of the
// format string the run loop used before the table (the resume tests compare rows across runs).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "run/metrics_row.hpp"

namespace af::run {
namespace {

long columns(const std::string& line) {
  return std::count(line.begin(), line.end(), ',') + 1;
}

MetricsSample known_sample() {
  MetricsSample s;
  s.t = 1.25e-3, s.step = 4200, s.kinetic_energy = 3.14159265358979e-9;
  s.max_overlap_rel = 0.0123456789, s.contacts_per_grain = 3.98765;  // 3.98764999... in binary
  s.gas_mass = 1.234567890123456e-7, s.gas_mass_in = 2.5e-9, s.gas_mass_out = 1.0 / 3.0 * 1e-9;
  s.mass_balance_rel = -1.5e-12, s.p_max = 101325.0 + 1e5, s.p_mean = 150000.123456789;
  s.gas_substeps = 17, s.solver_iterations = 123456, s.solver_residual = 9.87654e-11;
  s.tip_y = 0.0123456, s.k_mean = 1234.5678, s.k_peak = 987.654321, s.finger_count = 2.5,
  s.finger_width = 1.234567e-3;
  s.gap_depth = 2.1e-3, s.finger_length = 0.123456789, s.branch_points = 7;
  s.rebuilds = 99, s.wall_s = 12.3456;
  return s;
}

TEST(MetricsRow, HeaderIsTheDocumentedColumnList) {
  EXPECT_EQ(metrics_header(),
            "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
            "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,"
            "solver_residual,tip_y,k_mean,k_peak,finger_count,finger_width,gap_depth,"
            "finger_length,branch_points,rebuilds,wall_s\n");
  EXPECT_EQ(columns(metrics_header()), 24);
  EXPECT_EQ(metrics_columns().size(), 24u);
}

// A radial run's table: the channel's shared columns, the pattern from the hole in place of
// the channel's rows and spectrum; a checkpoint's radial table is today's, not an old one.
TEST(MetricsRow, TheRadialTableSharesTheChannelsColumnsButThePattern) {
  EXPECT_EQ(metrics_header(MetricsTable::radial),
            "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
            "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,"
            "solver_residual,tip_radius,invaded_area,finger_count,finger_width,"
            "compacted_radius,dimension_box,dimension_mass,rebuilds,wall_s\n");
  EXPECT_EQ(metrics_table_for("radial"), MetricsTable::radial);
  EXPECT_EQ(metrics_table_for("channel"), MetricsTable::channel);
  EXPECT_STREQ(metrics_tip_column(MetricsTable::radial), "tip_radius");
  EXPECT_STREQ(metrics_tip_column(MetricsTable::channel), "tip_y");
  MetricsSample s = known_sample();
  s.tip_radius = 2.5e-3, s.invaded_area = 1.25e-5, s.compacted_radius = 4.5e-3;
  s.dimension_box = 1.6543, s.dimension_mass = NAN;
  const std::string row = metrics_row(s, MetricsTable::radial);
  EXPECT_EQ(row,
            "0.00125,4200,3.14159265e-09,0.0123457,3.9876,1.23456789012e-07,2.5e-09,"
            "3.33333333e-10,-1.500e-12,201325,150000.123,17,123456,9.877e-11,0.0025,1.25e-05,"
            "2.5,0.001235,0.0045,1.654,nan,99,12.346\n");
  std::string table = metrics_header(MetricsTable::radial) + row;
  const std::string before = table;
  EXPECT_TRUE(upgrade_metrics_table(table));
  EXPECT_EQ(table, before);
}

TEST(MetricsRow, RowHasTheHeadersColumnsAndKnownValues) {
  const std::string row = metrics_row(known_sample());
  EXPECT_EQ(columns(row), columns(metrics_header()));
  ASSERT_EQ(row.back(), '\n');
  EXPECT_EQ(row,
            "0.00125,4200,3.14159265e-09,0.0123457,3.9876,1.23456789012e-07,2.5e-09,"
            "3.33333333e-10,-1.500e-12,201325,150000.123,17,123456,9.877e-11,0.0123456,1234.57,"
            "987.654,2.5,0.001235,0.0021,0.123457,7,99,12.346\n");
}

// Issue Q 6: t had 9 significant digits in metrics.csv and 17 in the fields JSON and the grain
// dumps, so joins on t failed. It is now the shortest text that reads back as the same double.
TEST(MetricsRow, TheTimeReadsBackAsTheSameDouble) {
  MetricsSample s = known_sample();
  for (int i = 0; i < 200; ++i) {
    s.t = 6.7107413e-8 * (149 * i + 1) * (1.0 + 1e-13 * i);
    const std::string row = metrics_row(s);
    EXPECT_EQ(std::stod(row.substr(0, row.find(','))), s.t) << row;
  }
}

// Every column but t (issue Q 6: full precision) as the format string of the old run loop.
TEST(MetricsRow, RowIsBitwiseTheFormatStringOfTheOldRunLoop) {
  MetricsSample s = known_sample();
  for (int i = 0; i < 50; ++i) {
    s.t *= 1.37, s.kinetic_energy *= -0.71, s.p_mean += 1e3 / 7.0, s.finger_width /= 3.0;
    s.step += 97, s.rebuilds += 3, s.wall_s += 0.0105;
    const std::string old = fmt::format(
        "{},{},{:.9g},{:.6g},{:.4f},{:.12g},{:.9g},{:.9g},{:.3e},{:.9g},{:.9g},{},{},{:.3e},"
        "{:.6g},{:.6g},{:.6g},{:.4g},{:.4g},{:.6g},{:.6g},{},{},{:.3f}\n",
        s.t, s.step, s.kinetic_energy, s.max_overlap_rel, s.contacts_per_grain, s.gas_mass,
        s.gas_mass_in, s.gas_mass_out, s.mass_balance_rel, s.p_max, s.p_mean, s.gas_substeps,
        s.solver_iterations, s.solver_residual, s.tip_y, s.k_mean, s.k_peak, s.finger_count,
        s.finger_width, s.gap_depth, s.finger_length, s.branch_points, s.rebuilds, s.wall_s);
    ASSERT_EQ(metrics_row(s), old) << i;
  }
}

TEST(MetricsRow, EveryColumnHasANameAUnitAndAFormat) {
  for (const MetricsColumn& c : metrics_columns()) {
    EXPECT_NE(std::string(c.name), "");
    EXPECT_NE(std::string(c.unit), "") << c.name;
    EXPECT_EQ(std::string(c.format).front(), '{') << c.name;
  }
}

TEST(MetricsRow, ATableFromBeforeKPeakIsUpgradedAndAnotherHeaderRefused) {
  const std::string old_header =
      "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
      "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,"
      "solver_residual,tip_y,k_mean,finger_count,finger_width,rebuilds,wall_s\n";
  const std::string row1 =
      "0,0,0,0.002,0.95,0.28,0,0,0.000e+00,100000,100000,0,0,0.000e+00,0,0,0,0,1,1.4\n";
  const std::string row2 =
      "0.001,14939,0.0018,0.018,0.94,0.34,0.056,3.9e-09,-8.6e-15,304468,116811,51198,0,0.000e+00,"
      "0.0051,2080.98,13,0.00066,601,418.1\n";
  std::string table = old_header + row1 + row2;
  ASSERT_TRUE(upgrade_metrics_table(table));
  EXPECT_EQ(table,
            metrics_header() +
                "0,0,0,0.002,0.95,0.28,0,0,0.000e+00,100000,100000,0,0,0.000e+00,0,0,nan,0,0,"
                "nan,nan,nan,1,1.4\n"
                "0.001,14939,0.0018,0.018,0.94,0.34,0.056,3.9e-09,-8.6e-15,304468,116811,51198,"
                "0,0.000e+00,0.0051,2080.98,nan,13,0.00066,nan,nan,nan,601,418.1\n");
  // Every row has the header's columns again.
  for (std::size_t at = 0; at < table.size();) {
    const std::size_t end = table.find('\n', at) + 1;
    EXPECT_EQ(columns(table.substr(at, end - at)), 24);
    at = end;
  }
  std::string now = metrics_header() + metrics_row(known_sample());
  const std::string kept = now;
  EXPECT_TRUE(upgrade_metrics_table(now));
  EXPECT_EQ(now, kept);
  std::string other = "t,step,something_else\n1,2,3\n";
  EXPECT_FALSE(upgrade_metrics_table(other));
  EXPECT_EQ(other, "t,step,something_else\n1,2,3\n");
  std::string short_row = old_header + "1,2,3\n";
  EXPECT_FALSE(upgrade_metrics_table(short_row));
}

// Issue O 4: a checkpoint of a run from before gap_depth, finger_length and branch_points resumes.
TEST(MetricsRow, ATableFromBeforeTheShapeColumnsIsUpgraded) {
  const std::string old_header =
      "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
      "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,"
      "solver_residual,tip_y,k_mean,k_peak,finger_count,finger_width,rebuilds,wall_s\n";
  std::string table = old_header +
                      "0.001,14939,0.0018,0.018,0.94,0.34,0.056,3.9e-09,-8.6e-15,304468,116811,"
                      "51198,0,0.000e+00,0.0051,2080.98,1500.5,13,0.00066,601,418.1\n";
  ASSERT_TRUE(upgrade_metrics_table(table));
  EXPECT_EQ(table, metrics_header() +
                       "0.001,14939,0.0018,0.018,0.94,0.34,0.056,3.9e-09,-8.6e-15,304468,116811,"
                       "51198,0,0.000e+00,0.0051,2080.98,1500.5,13,0.00066,nan,nan,nan,601,"
                       "418.1\n");
  // A row with a column too many is not a row of that table.
  std::string wrong = old_header + "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22\n";
  EXPECT_FALSE(upgrade_metrics_table(wrong));
}

}  // namespace
}  // namespace af::run
