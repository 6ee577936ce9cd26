// Counts heap allocations to check that logging a CSV row allocates nothing (DESIGN.md's rule for
// the 1 kHz path). operator new and malloc/calloc/realloc are counted (support/alloc_counter.hpp).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "io/test_util.hpp"
#include "mocca/io/csv.hpp"
#include "support/alloc_counter.hpp"

namespace mocca::io {
namespace {

TEST(CsvWriter, RowsDoNotAllocate) {
  const auto dir = testing::freshDir("csv");
  std::vector<std::string> names{"t_s"};
  for (int i = 0; i < 199; ++i) {
    std::string name = "c";
    name += std::to_string(i);
    name += "_nm";
    names.push_back(name);
  }
  CsvWriter w(dir / "rows.csv", names);
  std::vector<double> row(names.size(), 0.125);
  const Eigen::VectorXd tail = Eigen::VectorXd::Constant(196, -3.5e-12);
  mocca::test::AllocationCounter counter;
  for (int k = 0; k < 5000; ++k) {  // about 10 MB: several buffer flushes
    row[0] = k * 1e-3;
    w.writeRow(row);
    w.add(k * 1e-3);
    w.add(Eigen::Vector3d(1.0, 2.0, std::numeric_limits<double>::quiet_NaN()));
    w.add(tail);
    w.endRow();
  }
  EXPECT_EQ(counter.count(), 0);
  // The hook itself works: a string too long for the small-string buffer allocates.
  const long probe = counter.count();
  const std::string long_text = std::to_string(123456789012345678LL);
  EXPECT_GT(counter.count() - probe, 0) << long_text;
  w.close();
  EXPECT_EQ(readCsv(dir / "rows.csv").numRows(), 10000u);
}

}  // namespace
}  // namespace mocca::io
