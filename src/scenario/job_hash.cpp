// The jobs' keys: SHA-256 (FIPS 180-4, OpenSSL's libcrypto), of files, file trees and jobs; the
// code's version; the Wilson interval of the Monte-Carlo success rate.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include <openssl/sha.h>

#include "mocca/common/error.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/scenario/jobs.hpp"
#include "mocca_code_version.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot be read (for the job's key)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string sha256Hex(std::string_view bytes) {
  // OpenSSL's libcrypto (Debian's libssl-dev): a one-shot digest, no state kept.
  std::array<unsigned char, SHA256_DIGEST_LENGTH> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest.data());
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(2 * digest.size());
  for (unsigned char x : digest) {
    out += hex[x >> 4];
    out += hex[x & 0xf];
  }
  return out;
}

std::string fileSha256(const fs::path& file) { return sha256Hex(readBytes(file)); }

std::string treeSha256(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const auto& e :
       fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink)) {
    if (!e.is_regular_file()) continue;
    lines.push_back(fs::relative(e.path(), dir).generic_string() + " " + fileSha256(e.path()));
  }
  std::sort(lines.begin(), lines.end());
  std::string listing;
  for (const auto& l : lines) listing += l + "\n";
  return sha256Hex(listing);
}

nlohmann::json codeVersion() {
  return {{"commit", MOCCA_GIT_COMMIT}, {"diff_sha256", MOCCA_GIT_DIFF_SHA256}};
}

nlohmann::json scenarioInputs(const ScenarioSpec& spec) {
  nlohmann::json in;
  in["scenario_sha256"] = fileSha256(spec.file);
  in["robot_sha256"] = fileSha256(spec.robot_file);
  const robot::RobotDescription desc = robot::loadRobotDescription(spec.robot_file);
  in["model_tree_sha256"] = treeSha256(desc.model_file.parent_path());
  if (!desc.simulation_model_file.empty() &&
      desc.simulation_model_file.parent_path() != desc.model_file.parent_path()) {
    in["simulation_model_tree_sha256"] = treeSha256(desc.simulation_model_file.parent_path());
  }
  if (spec.controller_type == "wbc") {
    in["controller_sha256"] = fileSha256(spec.wbc_description);
  }
  if (spec.plan_file) in["plan_sha256"] = fileSha256(*spec.plan_file);
  in["code"] = codeVersion();
  return in;
}

nlohmann::json Job::toJson() const {
  return {{"kind", kind}, {"params", params}, {"inputs", inputs}, {"after", after}};
}

Job Job::fromJson(const nlohmann::json& j) {
  return {.kind = j.at("kind").get<std::string>(),
          .params = j.at("params"),
          .inputs = j.at("inputs"),
          .after = j.at("after").get<std::vector<std::string>>()};
}

std::string Job::key() const { return sha256Hex(toJson().dump()); }

WilsonInterval wilsonInterval(int successes, int n, double z) {
  if (n <= 0) return {};
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {.low = std::max(0.0, centre - half), .high = std::min(1.0, centre + half)};
}

}  // namespace mocca::scenario
