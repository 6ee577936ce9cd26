#pragma once
// CSV time series: one header row, then one row of doubles per sample, first column `t_s` (time in
// seconds), as DESIGN.md pins for every CSV file a run writes. The writer is built for 1 kHz
// logging of a few hundred columns over a minute: rows are formatted into a preallocated buffer and
// written in large blocks, with no heap allocation per row. The reader loads a whole file for tests
// and plots.

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace mocca::io {

/// Writes a CSV time series. Values are written with 10 significant digits (relative error below
/// 1e-10), non-finite values as `nan`, `inf` and `-inf`. Not copyable; movable.
///
/// Rows are given either at once (writeRow) or piecewise (add ... endRow), e.g.
///   log.add(t); log.add(p_WCom); log.add(tau); log.endRow();
class CsvWriter {
 public:
  /// Opens (truncates) `path` and writes the header row.
  /// @param columns column names; the first must be "t_s". Names must be non-empty, unique and
  ///        free of commas, quotes and line breaks.
  /// @throws std::invalid_argument for bad column names (the message names the offending one)
  /// @throws mocca::InputError when the file cannot be opened for writing
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns);
  /// Flushes and closes; errors are swallowed here (call close() to see them).
  ~CsvWriter();
  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// The file being written.
  const std::filesystem::path& path() const { return path_; }
  /// The column names, in file order.
  const std::vector<std::string>& columns() const { return columns_; }
  /// Number of columns (including t_s).
  std::size_t numColumns() const { return columns_.size(); }
  /// Number of complete rows written so far (header excluded).
  std::size_t numRows() const { return rows_; }

  /// Writes one complete row. @throws std::invalid_argument if values.size() != numColumns()
  void writeRow(std::span<const double> values);
  /// Writes one complete row. @throws std::invalid_argument if the count is wrong
  void writeRow(std::initializer_list<double> values);

  /// Appends one value to the current row. @throws std::logic_error past the last column
  void add(double value);
  /// Appends the entries of a vector to the current row. Pass vectors or blocks of them, not
  /// expressions (`a - b` would be evaluated into a heap temporary).
  /// @throws std::logic_error past the end
  void add(const Eigen::Ref<const Eigen::VectorXd>& values);
  /// Finishes the current row. @throws std::logic_error unless exactly numColumns() values were
  /// added (the message gives both counts); the partial row is then discarded.
  void endRow();

  /// Writes buffered rows to the operating system. @throws std::runtime_error on a write error
  void flush();
  /// Flushes and closes the file; further writes throw std::logic_error.
  /// @throws std::runtime_error on a write or close error (e.g. disk full)
  void close();
  /// False after close().
  bool isOpen() const { return file_ != nullptr; }

 private:
  void appendValue(double value);
  void ensureOpen() const;
  void writeOut();

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;   // preallocated; holds complete rows plus the row being built
  std::size_t used_ = 0;       // bytes of complete rows in buffer_
  std::size_t row_bytes_ = 0;  // bytes of the row being built, after used_
  std::size_t row_values_ = 0;
  std::size_t rows_ = 0;
};

/// A CSV file loaded into memory: column names and one vector of values per column.
struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i][row]

  /// Number of data rows.
  std::size_t numRows() const { return columns.empty() ? 0 : columns.front().size(); }
  /// Index of the column called `name`, or nullopt.
  std::optional<std::size_t> indexOf(std::string_view name) const;
  /// The column called `name`. @throws std::out_of_range listing the existing columns
  const std::vector<double>& column(std::string_view name) const;
};

/// Reads a CSV file with a header row and numeric cells (`nan`, `inf`, `-inf` accepted). Blank
/// lines are skipped.
/// @throws mocca::InputError naming the file, line and column for unreadable files, wrong cell
///         counts or non-numeric cells
CsvTable readCsv(const std::filesystem::path& path);

/// Reads the listed columns (indices into the header) of a CSV file, every data row in order: the
/// one CSV reader (readCsv and the plots use it). The rules are readCsv's: numeric cells, `nan`,
/// `inf`, `-inf` accepted (kept as they are: a caller that cannot draw infinities maps them),
/// blank lines skipped, every row exactly as many cells as the header (only the cells of the
/// listed columns are parsed: a plot of 3 columns of a 100-column log reads 3).
/// @param header if not null, receives the header's column names
/// @throws mocca::InputError naming the file, line and column, as readCsv;
///         std::out_of_range for an index past the header
std::vector<std::vector<double>> readCsvColumns(const std::filesystem::path& path,
                                                const std::vector<std::size_t>& indices,
                                                std::vector<std::string>* header = nullptr);

/// Reads only the header row of a CSV file (cheap, for checking column names).
/// @throws mocca::InputError if the file cannot be read or is empty
std::vector<std::string> readCsvHeader(const std::filesystem::path& path);

}  // namespace mocca::io
