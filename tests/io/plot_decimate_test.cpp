// Min/max envelope decimation of plot series (mocca::io::envelopeDecimate) and its use by the PNG
// plots: the decimated line must draw the same pixels as the full one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "io/test_util.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/plot.hpp"

#include <png.h>

namespace mocca::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A plot area of `columns` pixel columns, 200 terminal units per pixel (as gnuplot's pngcairo),
// starting at pixel 96, for x in [x_min, x_max].
XPixelMap mapFor(double x_min, double x_max, int columns) {
  return XPixelMap{x_min, x_max, 96.0 * 200.0, (96.0 + columns) * 200.0 - 1.0, 200.0};
}

// A 1-pixel line rasteriser that marks, in every pixel column a segment passes through, the rows
// between the segment's lowest and highest y inside that column (x and y in pixels, x from the
// same rounded terminal coordinate as XPixelMap::column). A non-finite sample breaks the line.
std::vector<std::vector<bool>> rasterise(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<std::size_t>& order,
                                         const XPixelMap& map, double y_min, double y_max,
                                         int height) {
  const long col0 = map.column(map.x_min);
  const long cols = map.column(map.x_max) - col0 + 1;
  std::vector<std::vector<bool>> img(static_cast<std::size_t>(cols),
                                     std::vector<bool>(static_cast<std::size_t>(height), false));
  const double scale = (map.term_right - map.term_left) / (map.x_max - map.x_min);
  const auto px = [&](double xv) {
    return std::trunc(map.term_left + (xv - map.x_min) * scale + 0.5) / map.term_per_px -
           static_cast<double>(col0);
  };
  const auto py = [&](double yv) { return (yv - y_min) / (y_max - y_min) * (height - 1); };
  const auto mark = [&](long c, double ya, double yb) {
    const long r0 = static_cast<long>(std::floor(std::min(ya, yb)));
    const long r1 = static_cast<long>(std::floor(std::max(ya, yb)));
    for (long r = r0; r <= r1; ++r) {
      img[static_cast<std::size_t>(c)][static_cast<std::size_t>(r)] = true;
    }
  };
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const std::size_t i = order[k], j = order[k + 1];
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(x[j]) ||
        !std::isfinite(y[j])) {
      continue;
    }
    double xa = px(x[i]), ya = py(y[i]), xb = px(x[j]), yb = py(y[j]);
    if (xa > xb) {
      std::swap(xa, xb);
      std::swap(ya, yb);
    }
    const long ca = static_cast<long>(std::floor(xa)), cb = static_cast<long>(std::floor(xb));
    for (long c = ca; c <= cb; ++c) {
      const double lo = std::max(xa, static_cast<double>(c));
      const double hi = std::min(xb, static_cast<double>(c + 1));
      const auto at = [&](double xv) {
        return xb == xa ? ya : ya + (yb - ya) * (xv - xa) / (xb - xa);
      };
      if (c == ca && c == cb) {
        mark(c, ya, yb);
      } else {
        mark(c, at(lo), at(hi));
      }
    }
  }
  return img;
}

std::vector<std::size_t> allIndices(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

// A noisy random walk with isolated spikes (one sample each, up and down) and NaN gaps.
void spikySeries(std::size_t n, unsigned seed, std::vector<double>& x, std::vector<double>& y) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.02);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  x.resize(n);
  y.resize(n);
  double v = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 1e-3 * static_cast<double>(i);
    v += step(rng);
    y[i] = v + 0.05 * std::sin(40.0 * x[i]);
    const double r = u(rng);
    if (r < 0.002)
      y[i] += 3.0;  // spike up
    else if (r < 0.004)
      y[i] -= 2.5;  // spike down
  }
  for (std::size_t i = n / 3; i < n / 3 + 40; ++i) y[i] = kNaN;  // a gap of 40 samples
  y[n / 2] = kNaN;                                               // a one-sample gap
  y[n / 2 + 7] = kNaN;                                           // two close ones
  y[n / 2 + 9] = kNaN;
  x[2 * n / 3] = kNaN;  // a non-finite x breaks the line too
}

TEST(EnvelopeDecimate, DrawsTheSamePixelsAsTheFullLine) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::vector<double> x, y;
    spikySeries(20000, seed, x, y);
    const int columns = 703;
    const XPixelMap map = mapFor(0.0, x[19999], columns);
    const std::vector<std::size_t> kept = envelopeDecimate(x, y, map);
    EXPECT_LT(kept.size(), 4u * columns + 20u);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    double lo = 1e300, hi = -1e300;
    for (double v : y) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const int height = 400;
    const auto full = rasterise(x, y, allIndices(x.size()), map, lo, hi, height);
    const auto dec = rasterise(x, y, kept, map, lo, hi, height);
    std::size_t differing = 0, lit = 0;
    for (std::size_t c = 0; c < full.size(); ++c) {
      for (int r = 0; r < height; ++r) {
        lit += full[c][static_cast<std::size_t>(r)] ? 1 : 0;
        differing += full[c][static_cast<std::size_t>(r)] != dec[c][static_cast<std::size_t>(r)];
      }
    }
    EXPECT_GT(lit, 1000u);
    EXPECT_EQ(differing, 0u) << "seed " << seed;
  }
}

TEST(EnvelopeDecimate, KeepsASpike) {
  // A one-sample push peak in 10000 noisy samples over 600 columns survives, and so does a dip.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> x(10000), y(10000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = 1e-3 * static_cast<double>(i);
    y[i] = noise(rng);
  }
  y[4321] = 100.0;
  y[7777] = -50.0;
  const auto kept = envelopeDecimate(x, y, mapFor(0.0, x.back(), 600));
  EXPECT_LT(kept.size(), 4u * 600u + 4u);
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), std::size_t{4321}));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), std::size_t{7777}));
}

TEST(EnvelopeDecimate, KeepsEveryGap) {
  std::vector<double> x, y;
  spikySeries(20000, 7, x, y);
  const std::vector<std::size_t> kept = envelopeDecimate(x, y, mapFor(0.0, x[19999], 500));
  const auto finite = [&](std::size_t i) { return std::isfinite(x[i]) && std::isfinite(y[i]); };
  // One kept sample inside each streak of non-finite samples, and no two consecutive kept finite
  // samples with a non-finite one between them in the full series.
  std::size_t streaks = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!finite(i) && (i == 0 || finite(i - 1))) {
      ++streaks;
      std::size_t end = i;
      while (end < y.size() && !finite(end)) ++end;
      const auto inside =
          std::count_if(kept.begin(), kept.end(), [&](std::size_t k) { return k >= i && k < end; });
      EXPECT_EQ(inside, 1) << "gap at " << i;
    }
  }
  EXPECT_EQ(streaks, 5u);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    if (!finite(kept[k]) || !finite(kept[k + 1])) continue;
    for (std::size_t i = kept[k]; i <= kept[k + 1]; ++i) {
      ASSERT_TRUE(finite(i)) << "the line from " << kept[k] << " to " << kept[k + 1]
                             << " would bridge the gap at " << i;
    }
  }
}

TEST(EnvelopeDecimate, ShortSeriesUnchanged) {
  // 300 samples over 700 pixel columns: at most one sample per column, nothing to drop.
  std::vector<double> x(300), y(300);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = 0.5 + 0.01 * static_cast<double>(i);
    y[i] = std::sin(0.1 * static_cast<double>(i)) + ((i % 37 == 0) ? 5.0 : 0.0);
  }
  y[100] = kNaN;
  const XPixelMap map = mapFor(x.front(), x.back(), 700);
  EXPECT_EQ(envelopeDecimate(x, y, map), allIndices(x.size()));
  // The same for a series with every value in one column: first, min, max and last remain.
  std::vector<double> xs(50, 1.0), ys(50);
  for (std::size_t i = 0; i < ys.size(); ++i) ys[i] = std::cos(static_cast<double>(i));
  const auto kept = envelopeDecimate(xs, ys, mapFor(0.0, 2.0, 100));
  const auto lo = static_cast<std::size_t>(std::min_element(ys.begin(), ys.end()) - ys.begin());
  const auto hi = static_cast<std::size_t>(std::max_element(ys.begin(), ys.end()) - ys.begin());
  std::vector<std::size_t> expect{0, lo, hi, 49};
  std::sort(expect.begin(), expect.end());
  expect.erase(std::unique(expect.begin(), expect.end()), expect.end());
  EXPECT_EQ(kept, expect);
  EXPECT_TRUE(envelopeDecimate(std::vector<double>{}, std::vector<double>{}, map).empty());
  EXPECT_THROW(envelopeDecimate(x, ys, map), std::invalid_argument);
}

TEST(EnvelopeDecimate, ColumnsFollowGnuplotsRounding) {
  const XPixelMap map = mapFor(0.0, 10.0, 700);
  EXPECT_EQ(map.column(0.0), 96);
  EXPECT_EQ(map.column(10.0), 96 + 699);  // the right edge is the last terminal unit of a column
  EXPECT_EQ(map.column(5.0), 96 + 350);   // 19200 + 5 * 13999.9 + 0.5 = 89200: pixel 446
}

// RGB pixels of a PNG through libpng's simplified API. Returns false when the file cannot be read.
bool readPngRgb(const std::filesystem::path& path, int& width, int& height,
                std::vector<unsigned char>& rgb) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return false;
  image.format = PNG_FORMAT_RGB;
  rgb.assign(PNG_IMAGE_SIZE(image), 0);
  if (png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr) == 0) {
    png_image_free(&image);
    return false;
  }
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return true;
}

bool haveGnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

// Through gnuplot and cairo (anti-aliased 1.5 px lines): the decimated plot must show the same
// lines as the full one, spikes and gaps included, up to anti-aliasing shades.
TEST(EnvelopeDecimate, PngMatchesTheFullPlot) {
  ASSERT_TRUE(haveGnuplot())
      << "gnuplot not installed (bash scripts/setup.sh installs gnuplot-nox)";
  const auto dir = testing::freshDir("plot");
  const auto csv = dir / "log.csv";
  {
    std::vector<double> x, y1, y2;
    spikySeries(20000, 11, x, y1);
    std::vector<double> unused;
    spikySeries(20000, 12, unused, y2);
    CsvWriter w(csv, {"t_s", "a_m", "b_m"});
    for (std::size_t i = 0; i < x.size(); ++i) {
      w.writeRow({std::isfinite(x[i]) ? x[i] : 1e-3 * static_cast<double>(i), y1[i], y2[i]});
    }
  }
  MultiPlotSpec spec;
  spec.title = "decimation";
  spec.panels = {PlotPanel{"a", {"a_m"}, "", {}}, PlotPanel{"a and b", {"a_m", "b_m"}, "", {}}};
  spec.width_px = 900;
  spec.panel_height_px = 280;
  plotCsvPanels(csv, dir / "dec.png", spec);
  spec.decimate = false;
  plotCsvPanels(csv, dir / "full.png", spec);

  int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
  std::vector<unsigned char> dec, full;
  ASSERT_TRUE(readPngRgb(dir / "dec.png", w1, h1, dec)) << dir / "dec.png";
  ASSERT_TRUE(readPngRgb(dir / "full.png", w2, h2, full)) << dir / "full.png";
  ASSERT_EQ(w1, w2);
  ASSERT_EQ(h1, h2);
  // Line pixels are coloured; background, grid, frame and text are grey levels. A pixel is
  // "strong" when its colour is unmistakable and "faint" when it shows any tint of a line.
  const auto saturation = [&](const std::vector<unsigned char>& img, int c, int r) {
    const std::size_t p = static_cast<std::size_t>(r) * static_cast<std::size_t>(w1) + c;
    const int red = img[3 * p], green = img[3 * p + 1], blue = img[3 * p + 2];
    return std::max({red, green, blue}) - std::min({red, green, blue});
  };
  // Every strong pixel of one image has a faint pixel of the other within one pixel (the
  // anti-aliasing of a 1.5 px line may move a shade to the neighbour), and the images' strong
  // pixels agree almost everywhere.
  const auto unmatched = [&](const std::vector<unsigned char>& a,
                             const std::vector<unsigned char>& b) {
    std::size_t count = 0;
    for (int r = 0; r < h1; ++r) {
      for (int c = 0; c < w1; ++c) {
        if (saturation(a, c, r) < 120) continue;
        bool found = false;
        for (int dr = -1; dr <= 1 && !found; ++dr) {
          for (int dc = -1; dc <= 1 && !found; ++dc) {
            const int rr = r + dr, cc = c + dc;
            found = rr >= 0 && rr < h1 && cc >= 0 && cc < w1 && saturation(b, cc, rr) > 20;
          }
        }
        count += found ? 0 : 1;
      }
    }
    return count;
  };
  std::size_t strong = 0, strong_differ = 0;
  for (int r = 0; r < h1; ++r) {
    for (int c = 0; c < w1; ++c) {
      const bool a = saturation(full, c, r) >= 120, b = saturation(dec, c, r) >= 120;
      strong += a ? 1 : 0;
      strong_differ += a != b ? 1 : 0;
    }
  }
  EXPECT_GT(strong, 10000u);
  EXPECT_EQ(unmatched(full, dec), 0u)
      << "line pixels of the full plot missing in the decimated one";
  EXPECT_EQ(unmatched(dec, full), 0u)
      << "line pixels of the decimated plot absent from the full one";
  // Exact equality is impossible with anti-aliasing: a dense zig-zag inside one pixel column
  // covers the column's full width, its envelope does not, so edge shades differ (about a quarter
  // of the strong pixels here; dropping the min/max samples or mis-binning makes it over half).
  EXPECT_LT(strong_differ, strong / 2)
      << strong_differ << " of " << strong << " line pixels differ";
}

}  // namespace
}  // namespace mocca::io
