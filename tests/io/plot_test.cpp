#include "mocca/io/plot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "io/test_util.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/csv.hpp"

namespace mocca::io {
namespace {

// Width and height from the PNG's IHDR chunk, after checking the 8-byte signature.
bool pngSize(const std::filesystem::path& path, int& width, int& height) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() != sizeof head) return false;
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(head, signature, 8) != 0) return false;
  const auto be32 = [&](int at) {
    return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3];
  };
  width = be32(16);
  height = be32(20);
  return true;
}

std::filesystem::path writeSample(const std::filesystem::path& dir) {
  const auto path = dir / "log.csv";
  CsvWriter w(path,
              {"t_s", "com_x_m", "com_y_m", "com_z_m", "tau_knee_nm", "weird 'name' $x @{_}"});
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 0.01;
    const double gap = (k == 250) ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    w.writeRow({t, 0.1 * t, 0.05 * std::sin(3 * t) + gap, 0.9 + 0.01 * std::cos(t),
                20 * std::sin(t), (k == 10) ? std::numeric_limits<double>::infinity() : t});
  }
  return path;
}

bool haveGnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

TEST(Plot, SinglePanelPng) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  const auto dir = testing::freshDir("plot");
  const auto csv = writeSample(dir);
  const auto png = dir / "com.png";
  plotCsv(csv, png,
          PlotSpec{.title = "Centre of mass",
                   .y_columns = {"com_x_m", "com_y_m", "weird 'name' $x @{_}"},
                   .width_px = 900,
                   .height_px = 500});
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(png, w, h));
  EXPECT_EQ(w, 900);
  EXPECT_EQ(h, 500);
  EXPECT_GT(std::filesystem::file_size(png), 5000u);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_TRUE(e.path().extension() == ".csv" || e.path().extension() == ".png") << e.path();
  }
}

TEST(Plot, MultiPanelPng) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  const auto dir = testing::freshDir("plot");
  const auto csv = writeSample(dir);
  const auto png = dir / "panels.png";
  MultiPlotSpec spec;
  spec.title = "Run overview";
  spec.panels = {PlotPanel{"CoM x/y", {"com_x_m", "com_y_m"}, "", {"x", "y"}},
                 PlotPanel{"CoM height", {"com_z_m"}, "height [m]", {}},
                 PlotPanel{"Knee torque", {"tau_knee_nm"}, "", {}}};
  spec.width_px = 800;
  spec.panel_height_px = 250;
  plotCsvPanels(csv, png, spec);
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(png, w, h));
  EXPECT_EQ(w, 800);
  EXPECT_GE(h, 3 * 250);
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

TEST(Plot, BadColumnListsExistingOnes) {
  const auto dir = testing::freshDir("plot");
  const auto csv = writeSample(dir);
  try {
    plotCsv(csv, dir / "x.png", PlotSpec{.y_columns = {"com_x_m", "nope_m"}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nope_m"), std::string::npos) << what;
    EXPECT_NE(what.find("t_s, com_x_m, com_y_m, com_z_m, tau_knee_nm"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  EXPECT_THROW(plotCsv(csv, dir / "x.png", PlotSpec{}), std::invalid_argument);
  EXPECT_THROW(
      plotCsv(csv, dir / "x.png", PlotSpec{.y_columns = {"com_x_m"}, .legend = {"a", "b"}}),
      std::invalid_argument);
}

TEST(Plot, UnitsFromSuffixes) {
  EXPECT_EQ(unitOfColumn("t_s"), "s");
  EXPECT_EQ(unitOfColumn("com_x_m"), "m");
  EXPECT_EQ(unitOfColumn("tau_knee_nm"), "N·m");
  EXPECT_EQ(unitOfColumn("impulse_ns"), "N·s");
  EXPECT_EQ(unitOfColumn("f_z_n"), "N");
  EXPECT_EQ(unitOfColumn("solve_us"), "µs");
  EXPECT_EQ(unitOfColumn("plan_ms"), "ms");
  EXPECT_EQ(unitOfColumn("q_knee_rad"), "rad");
  EXPECT_EQ(unitOfColumn("count"), "");
  EXPECT_EQ(unitOfColumn("_m"), "");
}

}  // namespace
}  // namespace mocca::io
