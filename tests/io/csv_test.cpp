#include "mocca/io/csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/test_util.hpp"
#include "mocca/common/error.hpp"

namespace mocca::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CsvWriter, RoundTripHeaderValuesAndNonFinite) {
  const auto dir = testing::freshDir("csv");
  const auto path = dir / "log.csv";
  {
    CsvWriter w(path, {"t_s", "com_x_m", "f_z_n", "tau_nm"});
    w.writeRow({0.0, 1.0 / 3.0, kNan, kInf});
    w.writeRow(std::vector<double>{0.001, -1.2345678901234e-7, -kInf, 123456789.125});
    w.add(0.002);
    w.add(Eigen::Vector3d(1e300, -0.0, 42.0));
    w.endRow();
    EXPECT_EQ(w.numRows(), 3u);
  }
  const std::string text = slurp(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t_s,com_x_m,f_z_n,tau_nm");
  EXPECT_NE(text.find("nan"), std::string::npos);
  EXPECT_NE(text.find(",-inf,"), std::string::npos);

  const CsvTable table = readCsv(path);
  ASSERT_EQ(table.names, (std::vector<std::string>{"t_s", "com_x_m", "f_z_n", "tau_nm"}));
  ASSERT_EQ(table.numRows(), 3u);
  const auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  EXPECT_DOUBLE_EQ(table.column("t_s")[1], 0.001);
  EXPECT_LT(rel(table.column("com_x_m")[0], 1.0 / 3.0), 1e-9);
  EXPECT_LT(rel(table.column("com_x_m")[1], -1.2345678901234e-7), 1e-9);
  EXPECT_TRUE(std::isnan(table.column("f_z_n")[0]));
  EXPECT_EQ(table.column("tau_nm")[0], kInf);
  EXPECT_EQ(table.column("f_z_n")[1], -kInf);
  EXPECT_LT(rel(table.column("tau_nm")[1], 123456789.125), 1e-9);
  EXPECT_LT(rel(table.column("com_x_m")[2], 1e300), 1e-9);
  EXPECT_EQ(table.column("tau_nm")[2], 42.0);
}

TEST(CsvWriter, FirstColumnMustBeTime) {
  const auto dir = testing::freshDir("csv");
  EXPECT_THROW(CsvWriter(dir / "a.csv", {"time", "x_m"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(dir / "b.csv", {}), std::invalid_argument);
  try {
    const CsvWriter w(dir / "c.csv", {"x_m", "t_s"});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("t_s"), std::string::npos) << e.what();
  }
}

TEST(CsvWriter, RejectsBadNamesAndRowSizes) {
  const auto dir = testing::freshDir("csv");
  EXPECT_THROW(CsvWriter(dir / "a.csv", {"t_s", "a,b"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(dir / "a.csv", {"t_s", "x", "x"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(dir / "a.csv", {"t_s", ""}), std::invalid_argument);
  CsvWriter w(dir / "ok.csv", {"t_s", "x_m"});
  EXPECT_THROW(w.writeRow({1.0}), std::invalid_argument);
  w.add(1.0);
  EXPECT_THROW(w.endRow(), std::logic_error);
  w.add(1.0);
  w.add(2.0);
  EXPECT_THROW(w.add(3.0), std::logic_error);
  w.close();
  EXPECT_THROW(w.writeRow({1.0, 2.0}), std::logic_error);
  EXPECT_EQ(readCsv(dir / "ok.csv").numRows(), 0u);  // no complete row was written
}

TEST(CsvWriter, UnwritablePathIsAnInputError) {
  EXPECT_THROW(CsvWriter("/nonexistent-dir/x.csv", {"t_s"}), InputError);
}

TEST(CsvWriter, ManyRowsAcrossBufferFlushes) {
  const auto dir = testing::freshDir("csv");
  const auto path = dir / "big.csv";
  std::vector<std::string> names{"t_s"};
  for (int i = 0; i < 200; ++i) {
    std::string name = "c";
    name += std::to_string(i);
    name += "_m";
    names.push_back(name);
  }
  std::vector<double> row(names.size());
  {
    CsvWriter w(path, names);
    for (int k = 0; k < 2000; ++k) {
      row[0] = k * 1e-3;
      for (std::size_t i = 1; i < row.size(); ++i) row[i] = std::sin(0.01 * k + i);
      w.writeRow(row);
    }
  }
  const CsvTable t = readCsv(path);
  ASSERT_EQ(t.numRows(), 2000u);
  ASSERT_EQ(t.names.size(), 201u);
  EXPECT_NEAR(t.column("c199_m")[1999], std::sin(0.01 * 1999 + 200), 1e-9);
  EXPECT_NEAR(t.column("t_s")[1234], 1.234, 1e-12);
}

TEST(ReadCsv, ReportsMissingColumnAndBadCells) {
  const auto dir = testing::freshDir("csv");
  {
    std::ofstream(dir / "bad.csv") << "t_s,x_m\n0,1\n1,abc\n";
    std::ofstream(dir / "short.csv") << "t_s,x_m\n0\n";
  }
  try {
    readCsv(dir / "bad.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readCsv(dir / "short.csv"), InputError);
  EXPECT_THROW(readCsv(dir / "missing.csv"), InputError);
  CsvTable t;
  t.names = {"t_s", "x_m"};
  t.columns.resize(2);
  try {
    (void)t.column("y_m");
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("t_s, x_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocca::io

namespace {

// readCsvColumns is the one reader (readCsv and the plots): the selected columns in the order
// asked, nan/inf kept, the same strict rules as readCsv (a bad cell names line and column; only
// the cells of the columns asked for are parsed, every row's cell count is checked).
TEST(ReadCsvColumns, ReadsTheListedColumnsWithReadCsvsRules) {
  const auto dir = mocca::io::testing::freshDir("csv_columns");
  {
    std::ofstream f(dir / "t.csv");
    f << "t_s,a,b\n0,1,nan\n\n0.5,inf,-2\r\n";
  }
  std::vector<std::string> header;
  const auto cols = mocca::io::readCsvColumns(dir / "t.csv", {2, 0}, &header);
  ASSERT_EQ(cols.size(), 2u);
  ASSERT_EQ(cols[0].size(), 2u);
  EXPECT_TRUE(std::isnan(cols[0][0]));
  EXPECT_EQ(cols[0][1], -2.0);
  EXPECT_EQ(cols[1][1], 0.5);
  EXPECT_EQ(header, (std::vector<std::string>{"t_s", "a", "b"}));
  const auto all = mocca::io::readCsv(dir / "t.csv");
  EXPECT_TRUE(std::isinf(all.column("a")[1]));
  {
    std::ofstream f(dir / "bad.csv");
    f << "t_s,a\n0,1\n1,x\n";
  }
  try {
    mocca::io::readCsvColumns(dir / "bad.csv", {1});
    ADD_FAILURE() << "no throw";
  } catch (const mocca::InputError& e) {
    EXPECT_EQ(e.field(), "line 3, column a");
  }
  EXPECT_THROW(mocca::io::readCsvColumns(dir / "t.csv", {3}), std::out_of_range);
}

}  // namespace
