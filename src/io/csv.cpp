#include "mocca/io/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "mocca/common/error.hpp"

namespace mocca::io {

namespace {

constexpr std::size_t kMaxValueChars = 32;  // "-1.234567890e-308," is 18; generous
constexpr std::size_t kMinBufferBytes = std::size_t{1} << 20;
constexpr int kDigits = 10;

void checkColumns(const std::vector<std::string>& columns) {
  if (columns.empty() || columns.front() != "t_s") {
    throw std::invalid_argument(
        "CSV: the first column must be \"t_s\" (time in seconds), got " +
        (columns.empty() ? std::string("no columns") : "\"" + columns.front() + "\""));
  }
  std::unordered_set<std::string> seen;
  for (const std::string& name : columns) {
    if (name.empty()) throw std::invalid_argument("CSV: empty column name");
    if (name.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument("CSV: column name \"" + name +
                                  "\" contains a comma, quote or line break");
    }
    if (!seen.insert(name).second) {
      throw std::invalid_argument("CSV: duplicate column name \"" + name + "\"");
    }
  }
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  checkColumns(columns_);
  const std::size_t row_capacity = columns_.size() * kMaxValueChars + 2;
  buffer_.resize(std::max(kMinBufferBytes, 4 * row_capacity));
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw InputError(path_.string(), "",
                     std::string("cannot open CSV file for writing: ") + std::strerror(errno));
  }
  std::setvbuf(file_, nullptr, _IONBF, 0);  // we buffer ourselves
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) header += ',';
    header += columns_[i];
  }
  header += '\n';
  if (header.size() > buffer_.size()) buffer_.resize(header.size() + buffer_.size());
  std::memcpy(buffer_.data(), header.data(), header.size());
  used_ = header.size();
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports errors to callers who ask
  }
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)),
      columns_(std::move(other.columns_)),
      file_(std::exchange(other.file_, nullptr)),
      buffer_(std::move(other.buffer_)),
      used_(std::exchange(other.used_, 0)),
      row_bytes_(std::exchange(other.row_bytes_, 0)),
      row_values_(std::exchange(other.row_values_, 0)),
      rows_(std::exchange(other.rows_, 0)) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {
    }
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    file_ = std::exchange(other.file_, nullptr);
    buffer_ = std::move(other.buffer_);
    used_ = std::exchange(other.used_, 0);
    row_bytes_ = std::exchange(other.row_bytes_, 0);
    row_values_ = std::exchange(other.row_values_, 0);
    rows_ = std::exchange(other.rows_, 0);
  }
  return *this;
}

void CsvWriter::ensureOpen() const {
  if (file_ == nullptr) throw std::logic_error("CSV " + path_.string() + ": writer is closed");
}

void CsvWriter::writeOut() {
  if (used_ == 0) return;
  const std::size_t written = std::fwrite(buffer_.data(), 1, used_, file_);
  if (written != used_) {
    throw std::runtime_error("CSV " + path_.string() + ": write failed: " + std::strerror(errno));
  }
  // Keep the row being built at the front of the buffer.
  if (row_bytes_ > 0) std::memmove(buffer_.data(), buffer_.data() + used_, row_bytes_);
  used_ = 0;
}

void CsvWriter::appendValue(double value) {
  if (row_values_ >= columns_.size()) {
    throw std::logic_error("CSV " + path_.string() + ": row has more than " +
                           std::to_string(columns_.size()) + " values");
  }
  if (row_values_ == 0 && buffer_.size() - used_ < columns_.size() * kMaxValueChars + 2) {
    writeOut();
  }
  char* out = buffer_.data() + used_ + row_bytes_;
  char* const begin = out;
  if (row_values_ > 0) *out++ = ',';
  if (std::isnan(value)) {
    std::memcpy(out, "nan", 3);
    out += 3;
  } else if (std::isinf(value)) {
    if (value < 0) *out++ = '-';
    std::memcpy(out, "inf", 3);
    out += 3;
  } else {
    out =
        std::to_chars(out, begin + kMaxValueChars, value, std::chars_format::general, kDigits).ptr;
  }
  row_bytes_ += static_cast<std::size_t>(out - begin);
  ++row_values_;
}

void CsvWriter::add(double value) {
  ensureOpen();
  appendValue(value);
}

void CsvWriter::add(const Eigen::Ref<const Eigen::VectorXd>& values) {
  ensureOpen();
  for (Eigen::Index i = 0; i < values.size(); ++i) appendValue(values[i]);
}

void CsvWriter::endRow() {
  ensureOpen();
  if (row_values_ != columns_.size()) {
    const std::size_t got = row_values_;
    row_values_ = 0;
    row_bytes_ = 0;
    throw std::logic_error("CSV " + path_.string() + ": row has " + std::to_string(got) +
                           " values, the header has " + std::to_string(columns_.size()) +
                           " columns");
  }
  buffer_[used_ + row_bytes_] = '\n';
  used_ += row_bytes_ + 1;
  row_bytes_ = 0;
  row_values_ = 0;
  ++rows_;
}

void CsvWriter::writeRow(std::span<const double> values) {
  ensureOpen();
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("CSV " + path_.string() + ": row has " +
                                std::to_string(values.size()) + " values, the header has " +
                                std::to_string(columns_.size()) + " columns");
  }
  row_values_ = 0;
  row_bytes_ = 0;
  for (double v : values) appendValue(v);
  endRow();
}

void CsvWriter::writeRow(std::initializer_list<double> values) {
  writeRow(std::span<const double>(values.begin(), values.size()));
}

void CsvWriter::flush() {
  ensureOpen();
  writeOut();
}

void CsvWriter::close() {
  if (file_ == nullptr) return;
  std::FILE* f = file_;
  std::string error;
  try {
    row_bytes_ = 0;  // an unfinished row is dropped
    row_values_ = 0;
    writeOut();
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  file_ = nullptr;
  if (std::fclose(f) != 0 && error.empty()) {
    error = "CSV " + path_.string() + ": close failed: " + std::strerror(errno);
  }
  if (!error.empty()) throw std::runtime_error(error);
}

std::optional<std::size_t> CsvTable::indexOf(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return std::nullopt;
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  if (auto i = indexOf(name)) return columns[*i];
  throw std::out_of_range("CSV has no column \"" + std::string(name) +
                          "\"; columns are: " + joinNames(names));
}

namespace {

std::vector<std::string> splitHeader(const std::string& line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    names.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

void stripCarriageReturn(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

double parseCell(std::string_view cell, const std::filesystem::path& path, std::size_t line_no,
                 const std::string& column) {
  while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
  while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size()) {
    throw InputError(path.string(), "line " + std::to_string(line_no) + ", column " + column,
                     "not a number: \"" + std::string(cell) + "\"");
  }
  return value;
}

}  // namespace

std::vector<std::string> readCsvHeader(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open CSV file for reading");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path.string(), "", "empty CSV file (no header)");
  stripCarriageReturn(line);
  return splitHeader(line);
}

namespace {

// The whole file in memory (one read: the plots read logs of ~10^5 rows).
std::string slurp(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path.string(), "", "cannot open CSV file for reading");
  std::string text;
  std::error_code size_ec;
  const auto size = std::filesystem::file_size(path, size_ec);
  if (!size_ec) text.resize(static_cast<std::size_t>(size));
  std::size_t got = std::fread(text.data(), 1, text.size(), f);
  text.resize(got);
  char chunk[1 << 16];  // in case the file grew since file_size
  while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) text.append(chunk, got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(path.string(), "", "read error");
  return text;
}

}  // namespace

std::vector<std::vector<double>> readCsvColumns(const std::filesystem::path& path,
                                                const std::vector<std::size_t>& indices,
                                                std::vector<std::string>* header) {
  const std::string text = slurp(path);
  const char* p = text.data();
  const char* const end = p + text.size();
  const char* nl = static_cast<const char*>(std::memchr(p, '\n', text.size()));
  if (text.empty()) throw InputError(path.string(), "", "empty CSV file (no header)");
  std::string first(p, nl == nullptr ? end : nl);
  stripCarriageReturn(first);
  std::vector<std::string> names = splitHeader(first);
  p = (nl == nullptr) ? end : nl + 1;

  const std::size_t n_cols = names.size();
  std::vector<int> slot(n_cols, -1);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= n_cols) {
      throw std::out_of_range("readCsvColumns: column index " + std::to_string(indices[k]) +
                              " of a CSV with " + std::to_string(n_cols) + " columns");
    }
    slot[indices[k]] = static_cast<int>(k);
  }
  std::vector<std::vector<double>> cols(indices.size());
  const auto rows_guess = static_cast<std::size_t>(std::count(p, end, '\n') + 1);
  for (auto& c : cols) c.reserve(rows_guess);
  std::vector<double> row(indices.size());
  std::size_t line_no = 1;
  while (p < end) {
    ++line_no;
    nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* eol = (nl == nullptr) ? end : nl;
    const char* next = (nl == nullptr) ? end : nl + 1;
    if (eol > p && eol[-1] == '\r') --eol;
    if (eol == p) {  // a blank line
      p = next;
      continue;
    }
    std::size_t col = 0;
    const char* cell = p;
    while (true) {
      const char* q =
          static_cast<const char*>(std::memchr(cell, ',', static_cast<std::size_t>(eol - cell)));
      if (q == nullptr) q = eol;
      if (col >= n_cols) {
        throw InputError(path.string(), "line " + std::to_string(line_no),
                         "more cells than the " + std::to_string(n_cols) + " header columns");
      }
      if (slot[col] >= 0) {
        row[static_cast<std::size_t>(slot[col])] = parseCell(
            std::string_view(cell, static_cast<std::size_t>(q - cell)), path, line_no, names[col]);
      }
      ++col;
      if (q == eol) break;
      cell = q + 1;
    }
    if (col != n_cols) {
      throw InputError(
          path.string(), "line " + std::to_string(line_no),
          std::to_string(col) + " cells, the header has " + std::to_string(n_cols) + " columns");
    }
    for (std::size_t k = 0; k < cols.size(); ++k) cols[k].push_back(row[k]);
    p = next;
  }
  if (header != nullptr) *header = std::move(names);
  return cols;
}

CsvTable readCsv(const std::filesystem::path& path) {
  const std::vector<std::string> names = readCsvHeader(path);
  std::vector<std::size_t> all(names.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  CsvTable table;
  table.columns = readCsvColumns(path, all, &table.names);
  return table;
}

}  // namespace mocca::io
