#include "mocca/io/plot.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "mocca/common/error.hpp"
#include "mocca/io/csv.hpp"
#include "subprocess.hpp"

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

// "inf", "-inf", "+inf" (any case): the CSV's spelling of the infinities.
bool isInfinity(std::string_view cell) {
  if (!cell.empty() && (cell.front() == '-' || cell.front() == '+')) cell.remove_prefix(1);
  return !cell.empty() && (cell.front() == 'i' || cell.front() == 'I');
}

// Copies the x column and the listed columns (in that order) of the CSV to a headerless
// comma-separated file, so that gnuplot reads a small file once per series. Infinities become
// "nan", which gnuplot reads as an undefined point (a gap in the line), so that they neither
// break the autoscaling nor need a per-point filter function in the plot command.
void extractColumns(const std::filesystem::path& csv_path, const std::vector<std::size_t>& indices,
                    const std::filesystem::path& out_path) {
  std::ifstream in(csv_path);
  if (!in) throw InputError(csv_path.string(), "", "cannot open CSV file for reading");
  std::ofstream out(out_path);
  if (!out) throw std::runtime_error("plot: cannot write " + out_path.string());
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::string_view> cells;
  std::string row;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    cells.clear();
    std::string_view rest(line);
    while (true) {
      const std::size_t comma = rest.find(',');
      cells.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    row.clear();
    for (std::size_t k = 0; k < indices.size(); ++k) {
      if (k > 0) row += ',';
      if (indices[k] < cells.size()) {
        row += isInfinity(cells[indices[k]]) ? std::string_view("nan") : cells[indices[k]];
      } else {
        row += "nan";
      }
    }
    row += '\n';
    out << row;
  }
  if (!out) throw std::runtime_error("plot: write failed for " + out_path.string());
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
  const std::vector<std::string> header = readCsvHeader(csv_path);
  const auto columnIndex = [&](const std::string& name, const std::string& field) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw InputError(csv_path.string(), field,
                     "no column \"" + name + "\"; columns are: " + join(header));
  };

  // Columns of the extracted data file: x first, then each distinct y column.
  std::vector<std::size_t> indices{columnIndex(spec.x_column, "x_column")};
  std::vector<std::vector<std::size_t>> panel_cols;  // 1-based gnuplot column per series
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
      cols.push_back(pos + 1);
      const std::string& label = panel.legend.empty() ? panel.y_columns[k] : panel.legend[k];
      longest_label = std::max(longest_label, label.size());
    }
    panel_cols.push_back(std::move(cols));
  }

  TempFile data(png_path, ".dat");
  extractColumns(csv_path, indices, data.path());

  const int n = static_cast<int>(spec.panels.size());
  const int title_px = spec.title.empty() ? 0 : 30;
  std::string s;
  s += "set terminal pngcairo size " + std::to_string(spec.width_px) + "," +
       std::to_string(spec.panel_height_px * n + title_px) +
       " noenhanced font 'Sans,10' linewidth 1.5\n";
  s += "set output " + quote(png_path.string()) + "\n";
  s += "set datafile separator ','\n";
  s += "set grid xtics ytics mxtics mytics lt 1 lw 0.8 lc rgb '#b0b0b0', lt 1 lw 0.4 lc rgb "
       "'#e4e4e4'\n";
  s += "set mxtics\nset mytics\n";
  s += "set key outside right top vertical Left reverse\n";
  s += "set lmargin 12\nset rmargin " + std::to_string(longest_label + 8) + "\n";
  s += "set autoscale xfixmin\nset autoscale xfixmax\n";
  // A little room above and below the data, so that a plateau at the extreme of a panel (a
  // rectangular push, a saturated torque) is not hidden under the frame.
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  const std::string x_label = spec.x_label.empty() ? defaultXLabel(spec.x_column) : spec.x_label;
  s += "set multiplot layout " + std::to_string(n) + ",1";
  if (!spec.title.empty()) s += " title " + quote(spec.title) + " font 'Sans,12'";
  s += "\n";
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
      s += (k == 0 ? quote(data.path().string()) : std::string("''")) +
           " using 1:" + std::to_string(panel_cols[static_cast<std::size_t>(p)][k]) +
           " with lines title " + quote(label);
    }
    s += "\n";
  }
  s += "unset multiplot\nset output\n";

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
  multi.panels.push_back(PlotPanel{spec.title, spec.y_columns, spec.y_label, spec.legend});
  plotCsvPanels(csv_path, png_path, multi);
}

}  // namespace mocca::io
