// Counts heap allocations to check that logging a CSV row allocates nothing (DESIGN.md's rule for
// the 1 kHz path). The global operator new of this test program is replaced by a counting one.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "io/test_util.hpp"
#include "mocca/io/csv.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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
  const long before = g_allocations.load();
  for (int k = 0; k < 5000; ++k) {  // about 10 MB: several buffer flushes
    row[0] = k * 1e-3;
    w.writeRow(row);
    w.add(k * 1e-3);
    w.add(Eigen::Vector3d(1.0, 2.0, std::numeric_limits<double>::quiet_NaN()));
    w.add(tail);
    w.endRow();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The hook itself works: a string too long for the small-string buffer allocates.
  const long probe = g_allocations.load();
  const std::string long_text = std::to_string(123456789012345678LL);
  EXPECT_GT(g_allocations.load() - probe, 0) << long_text;
  w.close();
  EXPECT_EQ(readCsv(dir / "rows.csv").numRows(), 10000u);
}

}  // namespace
}  // namespace mocca::io
