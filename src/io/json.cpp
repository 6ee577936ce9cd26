#include "mocca/io/json.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "mocca/common/error.hpp"

namespace mocca::io {

using nlohmann::json;

json toJson(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

json toJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(toJson(v[i]));
  return out;
}

json encodeNonFinite(const json& j) {
  switch (j.type()) {
    case json::value_t::number_float:
      return toJson(j.get<double>());
    case json::value_t::array: {
      json out = json::array();
      for (const json& e : j) out.push_back(encodeNonFinite(e));
      return out;
    }
    case json::value_t::object: {
      json out = json::object();
      for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = encodeNonFinite(it.value());
      return out;
    }
    default:
      return j;
  }
}

double toDouble(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw std::invalid_argument("expected a number or \"inf\", \"-inf\", \"nan\", got " + j.dump());
}

double numberOr(const json& j, const char* key, double fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  return toDouble(*it);
}

Eigen::VectorXd toVector(const json& j) {
  if (!j.is_array()) throw std::invalid_argument("expected an array of numbers, got " + j.dump());
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = toDouble(j[i]);
  return v;
}

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write JSON file " + path.string() + ": " + what + ": " +
                           std::strerror(err));
}

}  // namespace

void writeJsonFile(const std::filesystem::path& path, const json& j, int indent) {
  const std::string text = encodeNonFinite(j).dump(indent) + "\n";
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string tmpl = (dir / (std::string(".") + path.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) fail(path, "cannot create a temporary file in " + dir.string(), errno);
  const auto cleanup = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    fail(path, what, err);
  };
  // mkstemp creates 0600: keep the replaced file's permissions, or use rw-r--r-- for a new one
  // (reading the umask would need umask(), which races with other threads creating files).
  struct stat old_stat {};
  const mode_t mode = ::stat(path.c_str(), &old_stat) == 0 ? (old_stat.st_mode & 07777) : 0644;
  if (::fchmod(fd, mode) != 0) cleanup("fchmod", errno);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      cleanup("write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) cleanup("fsync", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    fail(path, "close", err);
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    fail(path, "rename", err);
  }
  // Make the rename itself durable (best effort).
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

json readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open JSON file for reading");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path.string(), "", std::string("malformed JSON: ") + e.what());
  }
}

namespace {

bool isSnakeCase(const std::string& key) {
  if (key.empty() || key.front() < 'a' || key.front() > 'z') return false;
  for (char c : key) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

void checkKeys(const json& j, const std::string& where, std::vector<std::string>& problems) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string path = where.empty() ? it.key() : where + "." + it.key();
      if (!isSnakeCase(it.key())) problems.push_back("key \"" + path + "\" is not snake_case");
      checkKeys(it.value(), path, problems);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      checkKeys(j[i], where + "[" + std::to_string(i) + "]", problems);
    }
  }
}

}  // namespace

std::vector<std::string> checkMetrics(const json& metrics) {
  std::vector<std::string> problems;
  if (!metrics.is_object()) {
    problems.push_back("metrics must be a JSON object, got " + std::string(metrics.type_name()));
    return problems;
  }
  if (!metrics.contains("success") || !metrics["success"].is_boolean()) {
    problems.push_back("\"success\" must be present and a boolean");
  }
  if (!metrics.contains("status") || !metrics["status"].is_string()) {
    problems.push_back("\"status\" must be present and a string");
  }
  checkKeys(metrics, "", problems);
  return problems;
}

}  // namespace mocca::io
