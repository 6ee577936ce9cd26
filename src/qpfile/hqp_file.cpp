#include "mocca/qpfile/hqp_file.hpp"

#include <set>

#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"

namespace mocca::qp {

using io::readJsonFile;
using io::toDouble;
using io::toJson;
using io::writeJsonFile;

namespace {

constexpr const char* kFormat = "mocca-hqp";
constexpr int kVersion = 1;

nlohmann::json matrixJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    rows.push_back(toJson(Eigen::VectorXd(M.row(i).transpose())));
  return rows;
}

std::string shortDump(const nlohmann::json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void checkKeys(const nlohmann::json& j, const std::set<std::string>& allowed,
               const std::string& file, const std::string& field) {
  if (!j.is_object()) throw InputError(file, field, "expected an object, got " + shortDump(j));
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key()))
      throw InputError(file, field.empty() ? it.key() : field + "." + it.key(),
                       "unknown key \"" + it.key() + "\"");
}

double number(const nlohmann::json& j, const std::string& file, const std::string& field) {
  try {
    return toDouble(j);
  } catch (const std::exception&) {
    throw InputError(file, field,
                     "expected a number or \"inf\", \"-inf\", \"nan\", got " + shortDump(j));
  }
}

Eigen::VectorXd vector(const nlohmann::json& j, long size, const std::string& file,
                       const std::string& field) {
  if (!j.is_array()) throw InputError(file, field, "expected an array, got " + shortDump(j));
  if (size >= 0 && static_cast<long>(j.size()) != size)
    throw InputError(
        file, field,
        "expected " + std::to_string(size) + " entries, got " + std::to_string(j.size()));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = number(j[i], file, field + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::MatrixXd matrix(const nlohmann::json& j, int n, const std::string& file,
                       const std::string& field) {
  if (!j.is_array())
    throw InputError(file, field, "expected an array of rows, got " + shortDump(j));
  Eigen::MatrixXd M(static_cast<Eigen::Index>(j.size()), n);
  for (size_t i = 0; i < j.size(); ++i)
    M.row(static_cast<Eigen::Index>(i)) =
        vector(j[i], n, file, field + "[" + std::to_string(i) + "]").transpose();
  return M;
}

}  // namespace

nlohmann::json hqpToJson(const qp::HqpProblem& p) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["n"] = p.n;
  nlohmann::json levels = nlohmann::json::array();
  for (const qp::HqpLevel& L : p.levels) {
    nlohmann::json l;
    l["name"] = L.name;
    if (L.A.rows() > 0) {
      l["equalities"]["A"] = matrixJson(L.A);
      l["equalities"]["b"] = toJson(L.b);
      if (L.wA.size()) l["equalities"]["weights"] = toJson(L.wA);
    }
    if (L.C.rows() > 0) {
      l["inequalities"]["C"] = matrixJson(L.C);
      l["inequalities"]["lower"] = toJson(L.l);
      l["inequalities"]["upper"] = toJson(L.u);
      if (L.wC.size()) l["inequalities"]["weights"] = toJson(L.wC);
    }
    levels.push_back(l);
  }
  j["levels"] = levels;
  return j;
}

qp::HqpProblem hqpFromJson(const nlohmann::json& j, const std::string& file) {
  checkKeys(j, {"format", "version", "n", "levels"}, file, "");
  if (!j.contains("format") || j["format"] != kFormat)
    throw InputError(file, "format",
                     std::string("expected \"") + kFormat + "\", got " +
                         (j.contains("format") ? shortDump(j["format"]) : "nothing"));
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"] != kVersion)
    throw InputError(
        file, "version",
        "expected 1, got " + (j.contains("version") ? shortDump(j["version"]) : "nothing"));
  if (!j.contains("n") || !j["n"].is_number_integer() || j["n"].get<long>() <= 0 ||
      j["n"].get<long>() > 100000)
    throw InputError(
        file, "n",
        "expected a positive integer, got " + (j.contains("n") ? shortDump(j["n"]) : "nothing"));
  if (!j.contains("levels") || !j["levels"].is_array())
    throw InputError(file, "levels", "expected an array of levels");
  qp::HqpProblem p;
  p.n = j["n"].get<int>();
  for (size_t k = 0; k < j["levels"].size(); ++k) {
    const nlohmann::json& l = j["levels"][k];
    const std::string f = "levels[" + std::to_string(k) + "]";
    checkKeys(l, {"name", "equalities", "inequalities"}, file, f);
    qp::HqpLevel L;
    if (l.contains("name")) {
      if (!l["name"].is_string())
        throw InputError(file, f + ".name", "expected a string, got " + shortDump(l["name"]));
      L.name = l["name"].get<std::string>();
    }
    L.A.resize(0, p.n);
    L.C.resize(0, p.n);
    if (l.contains("equalities")) {
      const nlohmann::json& e = l["equalities"];
      const std::string fe = f + ".equalities";
      checkKeys(e, {"A", "b", "weights"}, file, fe);
      if (!e.contains("A") || !e.contains("b"))
        throw InputError(file, fe, "needs both \"A\" and \"b\"");
      L.A = matrix(e["A"], p.n, file, fe + ".A");
      L.b = vector(e["b"], L.A.rows(), file, fe + ".b");
      if (e.contains("weights")) L.wA = vector(e["weights"], L.A.rows(), file, fe + ".weights");
    }
    if (l.contains("inequalities")) {
      const nlohmann::json& c = l["inequalities"];
      const std::string fc = f + ".inequalities";
      checkKeys(c, {"C", "lower", "upper", "weights"}, file, fc);
      if (!c.contains("C")) throw InputError(file, fc, "needs \"C\"");
      L.C = matrix(c["C"], p.n, file, fc + ".C");
      const long m = L.C.rows();
      L.l = c.contains("lower") ? vector(c["lower"], m, file, fc + ".lower")
                                : Eigen::VectorXd::Constant(m, -INFINITY);
      L.u = c.contains("upper") ? vector(c["upper"], m, file, fc + ".upper")
                                : Eigen::VectorXd::Constant(m, INFINITY);
      if (c.contains("weights")) L.wC = vector(c["weights"], m, file, fc + ".weights");
    }
    p.levels.push_back(std::move(L));
  }
  return p;
}

qp::HqpProblem readHqpFile(const std::filesystem::path& path) {
  return hqpFromJson(readJsonFile(path), path.string());
}

void writeHqpFile(const std::filesystem::path& path, const qp::HqpProblem& problem) {
  writeJsonFile(path, hqpToJson(problem), 1);
}

}  // namespace mocca::qp
