#pragma once
// PNG plots of CSV time series, drawn by gnuplot (Debian gnuplot-nox, `pngcairo` terminal) run as
// a child process without a shell. Each plot has a title, axis labels with units, a legend and a
// grid. Units are read from DESIGN.md's column-name suffixes when no label is given
// (`com_x_m` → m, `tau_knee_nm` → N·m, `t_s` → s).

#include <filesystem>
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
};

/// Plots columns of the CSV file `csv_path` into `png_path` (overwritten).
/// @throws mocca::InputError naming the CSV file if a column is missing (the message lists the
///         existing columns) or the CSV cannot be read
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

}  // namespace mocca::io
