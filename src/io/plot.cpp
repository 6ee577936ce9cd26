#include "mocca/io/plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "mocca/common/error.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/subprocess.hpp"

namespace mocca::io {

std::string unitOfColumn(std::string_view column) {
  // Longest suffixes first, so that "_nm" is not read as "_m".
  static constexpr std::pair<std::string_view, std::string_view> kSuffixes[] = {
      {"_rad", "rad"}, {"_nm", "N·m"}, {"_ns", "N·s"}, {"_ms", "ms"},
      {"_us", "µs"},   {"_m", "m"},    {"_s", "s"},    {"_n", "N"},
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    if (column.size() > suffix.size() && column.ends_with(suffix)) return std::string(unit);
  }
  return "";
}

long XPixelMap::column(double x) const {
  const double scale = (term_right - term_left) / (x_max - x_min);
  const double term_x = std::trunc(term_left + (x - x_min) * scale + 0.5);
  return static_cast<long>(std::floor(term_x / term_per_px));
}

std::vector<std::size_t> envelopeDecimate(std::span<const double> x, std::span<const double> y,
                                          const XPixelMap& map) {
  if (x.size() != y.size()) throw std::invalid_argument("envelopeDecimate: x and y sizes differ");
  std::vector<std::size_t> kept;
  kept.reserve(std::min<std::size_t>(x.size(), 4096));
  bool in_run = false;
  bool after_gap = false;  // the last kept sample is a gap marker
  long run_col = 0;
  std::size_t first = 0, lo = 0, hi = 0, last = 0;
  const auto flush = [&] {
    if (!in_run) return;
    std::size_t idx[4] = {first, lo, hi, last};
    std::sort(idx, idx + 4);
    for (int k = 0; k < 4; ++k) {
      if (k == 0 || idx[k] != idx[k - 1]) kept.push_back(idx[k]);
    }
    in_run = false;
    after_gap = false;
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();
      if (!after_gap) kept.push_back(i);
      after_gap = true;
      continue;
    }
    const long col = map.column(x[i]);
    if (in_run && col == run_col) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
      last = i;
    } else {
      flush();
      in_run = true;
      run_col = col;
      first = lo = hi = last = i;
    }
  }
  flush();
  return kept;
}

namespace {

// A gnuplot single-quoted string: no escapes are processed inside, a quote is written twice.
// Line breaks and other control characters are replaced by spaces.
std::string quote(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string defaultYLabel(const std::vector<std::string>& columns) {
  std::string unit = unitOfColumn(columns.front());
  for (const std::string& c : columns) {
    if (unitOfColumn(c) != unit) return "";
  }
  return unit.empty() ? "" : "[" + unit + "]";
}

std::string defaultXLabel(const std::string& column) {
  if (column == "t_s") return "time [s]";
  const std::string unit = unitOfColumn(column);
  return unit.empty() ? column : column + " [" + unit + "]";
}

// A temporary file next to `near`, removed by the destructor.
class TempFile {
 public:
  TempFile(const std::filesystem::path& near, const std::string& suffix) {
    const std::filesystem::path dir = near.has_parent_path() ? near.parent_path() : ".";
    std::string base = ".";
    base += near.filename().string();
    base += ".XXXXXX";
    base += suffix;
    std::string name = (dir / base).string();
    const int fd = ::mkstemps(name.data(), static_cast<int>(suffix.size()));
    if (fd < 0) {
      throw std::runtime_error("plot: cannot create a temporary file in " + dir.string());
    }
    ::close(fd);
    path_ = name;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The terminal line of every plot (the character width, on which the plot area's edges depend,
// comes from this font).
std::string terminalLine(int width_px, int height_px) {
  return "set terminal pngcairo size " + std::to_string(width_px) + "," +
         std::to_string(height_px) + " noenhanced font 'Sans,10' linewidth 1.5";
}

// Plot area margins, in characters (the right one grows with the longest legend label).
constexpr int kLeftMarginChars = 12;
int rightMarginChars(std::size_t longest_label) { return static_cast<int>(longest_label) + 8; }

// gnuplot's character width and terminal scale for terminalLine(), which place the plot area's
// edges (margins are given in characters). The starting values are pngcairo's with 'Sans,10' on
// Debian (8 px per character, 200 terminal units per pixel); every plot prints the layout gnuplot
// actually used, and a plot whose layout differs from the assumed one is drawn again with the
// measured values (or, if the layout rules differ too, without decimation).
struct TermMetrics {
  bool valid = false;
  double h_char = 0.0;       // character width [terminal units]
  double term_per_px = 0.0;  // terminal units per pixel
};

std::mutex g_metrics_mutex;
TermMetrics g_metrics{true, 1600.0, 200.0};

TermMetrics currentMetrics() {
  std::lock_guard<std::mutex> lock(g_metrics_mutex);
  return g_metrics;
}

void storeMetrics(const TermMetrics& m) {
  std::lock_guard<std::mutex> lock(g_metrics_mutex);
  g_metrics = m;
}

// Terminal x coordinate of the plot area's left and right edges for an image `width_px` wide.
double termLeft(const TermMetrics& m) { return kLeftMarginChars * m.h_char; }
double termRight(const TermMetrics& m, int width_px, int right_margin_chars) {
  return (width_px - 1) * m.term_per_px - right_margin_chars * m.h_char - 1.0;
}

// The layout of one panel as gnuplot reports it after drawing it (a "mocca_layout" line).
struct PanelLayout {
  double h_char = 0, term_per_px = 0;  // terminal units
  double area_left_px = 0, area_right_px = 0;
  double x_min = 0, x_max = 0;
};

std::vector<PanelLayout> parseLayouts(const std::string& output) {
  std::vector<PanelLayout> out;
  std::size_t at = 0;
  while ((at = output.find("mocca_layout ", at)) != std::string::npos) {
    PanelLayout l;
    if (std::sscanf(output.c_str() + at, "mocca_layout %lf %lf %lf %lf %lf %lf", &l.h_char,
                    &l.term_per_px, &l.area_left_px, &l.area_right_px, &l.x_min, &l.x_max) == 6) {
      out.push_back(l);
    }
    at += 13;
  }
  return out;
}

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

// The listed columns of the CSV (io::readCsvColumns, the one reader), infinities made NaN:
// gnuplot reads NaN as an undefined point, a gap in the line, so that they neither break the
// autoscaling nor need a filter in the plot command.
std::vector<std::vector<double>> readColumns(const std::filesystem::path& csv_path,
                                             const std::vector<std::size_t>& indices) {
  std::vector<std::vector<double>> cols = readCsvColumns(csv_path, indices);
  for (auto& c : cols) {
    for (double& v : c) {
      if (std::isinf(v)) v = std::numeric_limits<double>::quiet_NaN();
    }
  }
  return cols;
}

// Appends "x y\n" to `out`, shortest round-trip form (the value read back is the same double).
void appendPoint(std::string& out, double x, double y) {
  char buf[64];
  const auto put = [&](double v) {
    if (std::isnan(v)) {
      out += "nan";
    } else {
      const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
      out.append(buf, ec == std::errc() ? end : buf);
    }
  };
  put(x);
  out += ' ';
  put(y);
  out += '\n';
}

// The CSV columns a multi-panel plot reads: x first, then each distinct y column; per series its
// position in that list; the right margin its longest legend label needs.
struct PanelColumns {
  std::vector<std::size_t> indices;
  std::vector<std::vector<std::size_t>> panel_cols;
  int right_margin = 0;
};

PanelColumns panelColumns(const std::filesystem::path& csv_path, const MultiPlotSpec& spec,
                          const std::string& where) {
  const std::vector<std::string> header = readCsvHeader(csv_path);
  const auto columnIndex = [&](const std::string& name, const std::string& field) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw InputError(csv_path.string(), field,
                     "no column \"" + name + "\"; columns are: " + join(header));
  };

  // Columns read from the CSV: x first, then each distinct y column.
  std::vector<std::size_t> indices{columnIndex(spec.x_column, "x_column")};
  std::vector<std::vector<std::size_t>> panel_cols;  // position in `indices` per series
  std::size_t longest_label = 0;
  for (std::size_t p = 0; p < spec.panels.size(); ++p) {
    const PlotPanel& panel = spec.panels[p];
    const std::string field = "panels[" + std::to_string(p) + "]";
    if (panel.y_columns.empty())
      throw std::invalid_argument(where + ": " + field + " has no columns");
    if (!panel.legend.empty() && panel.legend.size() != panel.y_columns.size()) {
      throw std::invalid_argument(where + ": " + field + " has " +
                                  std::to_string(panel.legend.size()) + " legend entries for " +
                                  std::to_string(panel.y_columns.size()) + " columns");
    }
    std::vector<std::size_t> cols;
    for (std::size_t k = 0; k < panel.y_columns.size(); ++k) {
      const std::size_t idx =
          columnIndex(panel.y_columns[k], field + ".y_columns[" + std::to_string(k) + "]");
      std::size_t pos = 0;
      while (pos < indices.size() && indices[pos] != idx) ++pos;
      if (pos == indices.size()) indices.push_back(idx);
      cols.push_back(pos);
      const std::string& label = panel.legend.empty() ? panel.y_columns[k] : panel.legend[k];
      longest_label = std::max(longest_label, label.size());
    }
    panel_cols.push_back(std::move(cols));
  }
  return {std::move(indices), std::move(panel_cols), rightMarginChars(longest_label)};
}

// The gnuplot script of a multi-panel plot whose series are the blocks of the data file.
std::string panelScript(const MultiPlotSpec& spec, const std::filesystem::path& png_path,
                        const std::filesystem::path& data_path, int right_margin,
                        const std::string& x_label) {
  const int n = static_cast<int>(spec.panels.size());
  const int title_px = spec.title.empty() ? 0 : 30;
  std::string s;
  s += terminalLine(spec.width_px, spec.panel_height_px * n + title_px) + "\n";
  s += "set output " + quote(png_path.string()) + "\n";
  s += "set grid xtics ytics mxtics mytics lt 1 lw 0.8 lc rgb '#b0b0b0', lt 1 lw 0.4 lc rgb "
       "'#e4e4e4'\n";
  s += "set mxtics\nset mytics\n";
  s += "set key outside right top vertical Left reverse\n";
  s += "set lmargin " + std::to_string(kLeftMarginChars) + "\nset rmargin " +
       std::to_string(right_margin) + "\n";
  s += "set autoscale xfixmin\nset autoscale xfixmax\n";
  // A little room above and below the data, so that a plateau at the extreme of a panel (a
  // rectangular push, a saturated torque) is not hidden under the frame.
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  s += "set multiplot layout " + std::to_string(n) + ",1";
  if (!spec.title.empty()) s += " title " + quote(spec.title) + " font 'Sans,12'";
  s += "\n";
  std::size_t block = 0;
  for (int p = 0; p < n; ++p) {
    const PlotPanel& panel = spec.panels[static_cast<std::size_t>(p)];
    s += "set title " + quote(panel.title) + "\n";
    const std::string y_label =
        panel.y_label.empty() ? defaultYLabel(panel.y_columns) : panel.y_label;
    s += "set ylabel " + quote(y_label) + "\n";
    s += "set xlabel " + quote(p == n - 1 ? x_label : std::string()) + "\n";
    s += "plot ";
    for (std::size_t k = 0; k < panel.y_columns.size(); ++k) {
      if (k > 0) s += ", \\\n     ";
      const std::string& label = panel.legend.empty() ? panel.y_columns[k] : panel.legend[k];
      // gnuplot's line types cycle through 8 colours: series 9 … 16 of a panel (the 12 leg
      // torques) reuse them dashed, 17 … dotted, so that no two legend entries look the same.
      const std::string style = "lt " + std::to_string(k % 8 + 1) + " dt " +
                                std::to_string(std::min<std::size_t>(k / 8, 2) + 1);
      s += (k == 0 ? quote(data_path.string()) : std::string("''")) + " index " +
           std::to_string(block++) + " using 1:2 with lines " + style + " title " + quote(label);
    }
    s += "\n";
    // The layout gnuplot used (checked against the decimation's assumptions below).
    s += "print sprintf('mocca_layout %.17g %.17g %.17g %.17g %.17g %.17g', GPVAL_TERM_HCHAR, "
         "GPVAL_TERM_SCALE, GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, GPVAL_X_MIN, GPVAL_X_MAX)\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

// Runs a gnuplot script that writes png_path; errors name the plot (`where`).
detail::ProcessResult runGnuplot(const std::string& s, const std::filesystem::path& png_path,
                                 const std::string& where) {
  std::error_code ec;
  std::filesystem::remove(png_path, ec);  // so that a stale image never passes for a new one
  TempFile script(png_path, ".gp");
  {
    std::ofstream out(script.path());
    out << s;
    if (!out) throw std::runtime_error(where + ": cannot write " + script.path().string());
  }
  detail::ProcessResult r;
  try {
    r = detail::runProcess({"gnuplot", script.path().string()}, "install gnuplot-nox");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  if (r.exit_code != 0) {
    throw std::runtime_error(where + ": gnuplot failed (exit " + std::to_string(r.exit_code) +
                             (r.signal != 0 ? ", signal " + std::to_string(r.signal) : "") +
                             "): " + r.output);
  }
  if (!std::filesystem::exists(png_path, ec) || std::filesystem::file_size(png_path, ec) == 0) {
    throw std::runtime_error(where + ": gnuplot wrote no image: " + r.output);
  }
  return r;
}

}  // namespace

void plotCsvPanels(const std::filesystem::path& csv_path, const std::filesystem::path& png_path,
                   const MultiPlotSpec& spec) {
  const std::string where = "plot " + png_path.string();
  if (spec.panels.empty()) throw std::invalid_argument(where + ": no panels");
  if (spec.width_px <= 0 || spec.panel_height_px <= 0) {
    throw std::invalid_argument(where + ": size must be positive, got " +
                                std::to_string(spec.width_px) + "x" +
                                std::to_string(spec.panel_height_px));
  }
  PanelColumns columns = panelColumns(csv_path, spec, where);
  const std::vector<std::size_t>& indices = columns.indices;
  const std::vector<std::vector<std::size_t>>& panel_cols = columns.panel_cols;
  const int right_margin = columns.right_margin;
  const std::vector<std::vector<double>> values = readColumns(csv_path, indices);
  const std::vector<double>& xs = values.front();
  const std::size_t n_panels = spec.panels.size();

  // Each panel's x range, as gnuplot's autoscaling finds it: that of its finite points.
  std::vector<std::pair<double, double>> x_range(n_panels);
  for (std::size_t p = 0; p < n_panels; ++p) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t c : panel_cols[p]) {
      const std::vector<double>& ys = values[c];
      for (std::size_t i = 0; i < xs.size(); ++i) {
        if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
          lo = std::min(lo, xs[i]);
          hi = std::max(hi, xs[i]);
        }
      }
    }
    x_range[p] = {lo, hi};
  }

  const std::string x_label = spec.x_label.empty() ? defaultXLabel(spec.x_column) : spec.x_label;

  // Draws the plot, each series decimated to the pixel columns that `metrics` predict (not at
  // all if !metrics.valid). Returns gnuplot's result; `maps` gets each decimated panel's mapping.
  std::vector<std::optional<XPixelMap>> maps(n_panels);
  const auto draw = [&](const TermMetrics& metrics) {
    // The data file: one block per series (gnuplot's `index`), "x y" rows, "nan" for a gap.
    std::string blocks;
    std::vector<std::size_t> kept;
    for (std::size_t p = 0; p < n_panels; ++p) {
      maps[p].reset();
      if (metrics.valid && x_range[p].first < x_range[p].second) {
        maps[p] = XPixelMap{x_range[p].first, x_range[p].second, termLeft(metrics),
                            termRight(metrics, spec.width_px, right_margin), metrics.term_per_px};
      }
      for (std::size_t c : panel_cols[p]) {
        const std::vector<double>& ys = values[c];
        if (!blocks.empty()) blocks += "\n\n";
        if (maps[p]) {
          kept = envelopeDecimate(xs, ys, *maps[p]);
          for (std::size_t i : kept) appendPoint(blocks, xs[i], ys[i]);
        } else {
          for (std::size_t i = 0; i < xs.size(); ++i) appendPoint(blocks, xs[i], ys[i]);
        }
      }
    }
    TempFile data(png_path, ".dat");
    {
      std::FILE* f = std::fopen(data.path().c_str(), "wb");
      const bool ok =
          f != nullptr && std::fwrite(blocks.data(), 1, blocks.size(), f) == blocks.size();
      if ((f != nullptr && std::fclose(f) != 0) || !ok) {
        throw std::runtime_error("plot: cannot write " + data.path().string());
      }
    }

    const std::string s = panelScript(spec, png_path, data.path(), right_margin, x_label);
    return runGnuplot(s, png_path, where);
  };

  // Did every decimated panel land on the pixel columns it was decimated for?
  const auto layoutMatches = [&](const std::vector<PanelLayout>& layouts) {
    if (layouts.size() != n_panels) return false;
    for (std::size_t p = 0; p < n_panels; ++p) {
      if (!maps[p]) continue;
      const XPixelMap& m = *maps[p];
      const PanelLayout& l = layouts[p];
      const double tol_x = 1e-9 * std::max(std::abs(m.x_min), std::abs(m.x_max));
      if (!near(l.term_per_px, m.term_per_px, 1e-9) ||
          !near(l.area_left_px * l.term_per_px, m.term_left, 0.5) ||
          !near(l.area_right_px * l.term_per_px, m.term_right, 0.5) ||
          !near(l.x_min, m.x_min, tol_x) || !near(l.x_max, m.x_max, tol_x)) {
        return false;
      }
    }
    return true;
  };

  const TermMetrics used = spec.decimate ? currentMetrics() : TermMetrics{};
  const detail::ProcessResult r = draw(used);
  if (!used.valid) return;
  const std::vector<PanelLayout> layouts = parseLayouts(r.output);
  if (layoutMatches(layouts)) return;
  // The terminal's metrics differ from the assumed ones (another font): draw again with the
  // measured ones, and keep them for later plots; if even those do not predict the layout, draw
  // without decimation from now on.
  TermMetrics measured;
  if (!layouts.empty() && layouts.front().h_char > 0 && layouts.front().term_per_px > 0) {
    measured = TermMetrics{true, layouts.front().h_char, layouts.front().term_per_px};
  }
  if (measured.valid &&
      (measured.h_char != used.h_char || measured.term_per_px != used.term_per_px)) {
    storeMetrics(measured);
    if (layoutMatches(parseLayouts(draw(measured).output))) return;
  }
  storeMetrics(TermMetrics{});
  draw(TermMetrics{});
}

void plotCsv(const std::filesystem::path& csv_path, const std::filesystem::path& png_path,
             const PlotSpec& spec) {
  if (spec.height_px <= 0) {
    throw std::invalid_argument("plot " + png_path.string() + ": height must be positive, got " +
                                std::to_string(spec.height_px));
  }
  MultiPlotSpec multi;
  multi.x_column = spec.x_column;
  multi.x_label = spec.x_label;
  multi.width_px = spec.width_px;
  multi.panel_height_px = spec.height_px;
  multi.decimate = spec.decimate;
  multi.panels.push_back(PlotPanel{spec.title, spec.y_columns, spec.y_label, spec.legend});
  plotCsvPanels(csv_path, png_path, multi);
}

}  // namespace mocca::io
