#pragma once
// PNG plots of CSV time series, drawn by gnuplot (Debian gnuplot-nox, `pngcairo` terminal) run as
// a child process without a shell. Each plot has a title, axis labels with units, a legend and a
// grid. Units are read from DESIGN.md's column-name suffixes when no label is given
// (`com_x_m` → m, `tau_knee_nm` → N·m, `t_s` → s).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mocca::io {

/// One plot of several CSV columns against one x column, in one PNG.
struct PlotSpec {
  std::string title{};                   ///< plot title (empty: none)
  std::string x_column = "t_s";          ///< column on the x axis
  std::string x_label{};                 ///< empty: "time [s]" for t_s, else from the column's unit
  std::vector<std::string> y_columns{};  ///< columns drawn as lines (at least one)
  std::string y_label{};                 ///< empty: the y columns' common unit, e.g. "[N·m]"
  std::vector<std::string> legend{};     ///< one label per y column; empty: the column names
  int width_px = 1000;                   ///< image width in pixels
  int height_px = 600;                   ///< image height in pixels
  /// Min/max envelope decimation of each series to the plot's pixel columns (see
  /// envelopeDecimate): draws the same line, much faster. false: every sample is handed to gnuplot.
  bool decimate = true;
};

/// One panel of a multi-panel plot; the x column is shared by all panels.
struct PlotPanel {
  std::string title{};                   ///< panel title (empty: none)
  std::vector<std::string> y_columns{};  ///< columns drawn as lines (at least one)
  std::string y_label{};                 ///< empty: the y columns' common unit
  std::vector<std::string> legend{};     ///< one label per y column; empty: the column names
};

/// Several panels stacked vertically in one PNG, sharing the x axis (e.g. CoM, momentum, torques).
struct MultiPlotSpec {
  std::string title{};              ///< title above all panels (empty: none)
  std::string x_column = "t_s";     ///< column on every panel's x axis
  std::string x_label{};            ///< as PlotSpec::x_label; drawn under the bottom panel
  std::vector<PlotPanel> panels{};  ///< top to bottom (at least one)
  int width_px = 1000;              ///< image width in pixels
  int panel_height_px = 300;        ///< height of each panel in pixels
  bool decimate = true;             ///< as PlotSpec::decimate
};

/// Plots columns of the CSV file `csv_path` into `png_path` (overwritten).
/// @throws mocca::InputError naming the CSV file if a column is missing (the message lists the
///         existing columns) or the CSV cannot be read by io::readCsvColumns (a cell that is not
///         a number, a row with another cell count; infinities are drawn as gaps)
/// @throws std::invalid_argument for an empty column list, a legend of the wrong length or a
///         non-positive size
/// @throws std::runtime_error if gnuplot is missing or fails (with gnuplot's own message)
void plotCsv(const std::filesystem::path& csv_path, const std::filesystem::path& png_path,
             const PlotSpec& spec);

/// Plots several stacked panels of columns of `csv_path` into `png_path`. Errors as plotCsv.
void plotCsvPanels(const std::filesystem::path& csv_path, const std::filesystem::path& png_path,
                   const MultiPlotSpec& spec);

/// The unit named by a column's suffix (DESIGN.md): "s", "ms", "µs", "m", "N", "N·m", "N·s",
/// "rad", or "" when the name has no known suffix.
std::string unitOfColumn(std::string_view column);

/// How the x axis of a plot maps to the image's pixel columns, in gnuplot's terminal units (the
/// same integer arithmetic gnuplot uses): a sample at x lands on terminal coordinate
/// X = (long)(term_left + (x - x_min) * (term_right - term_left) / (x_max - x_min) + 0.5), i.e.
/// on pixel column floor(X / term_per_px).
struct XPixelMap {
  double x_min = 0.0;        ///< data value at the left edge of the plot area
  double x_max = 1.0;        ///< data value at the right edge (> x_min)
  double term_left = 0.0;    ///< left edge of the plot area [terminal units]
  double term_right = 1.0;   ///< right edge of the plot area [terminal units]
  double term_per_px = 1.0;  ///< terminal units per pixel (> 0)
  /// The pixel column of x (any finite x; values outside [x_min, x_max] give columns outside).
  long column(double x) const;
};

/// Min/max envelope ("M4") decimation of the polyline (x[i], y[i]) for drawing with `map`: for
/// each maximal run of consecutive finite samples that fall on the same pixel column, keeps the
/// run's first, lowest, highest and last sample (at most 4, usually 2), in their original order.
/// A non-finite x or y breaks the line (gnuplot draws a gap there); the first sample of each
/// such streak is kept, so every gap survives. Every segment that crosses a column boundary is
/// kept as it is and each column's vertical extent is unchanged, so the decimated line covers
/// the same pixels as the full one, spikes included. Returns the indices of the kept samples,
/// increasing. x and y must have the same size.
std::vector<std::size_t> envelopeDecimate(std::span<const double> x, std::span<const double> y,
                                          const XPixelMap& map);

}  // namespace mocca::io
