// The jobs' keys: SHA-256 (FIPS 180-4), of files, file trees and jobs; the code's version; the
// Wilson interval of the Monte-Carlo success rate.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "mocca/common/error.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/scenario/jobs.hpp"
#include "mocca_code_version.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::uint32_t, 64> kRound = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

// One 64-byte block into the state h.
void compress(std::array<std::uint32_t, 8>& h, const unsigned char* block) {
  std::array<std::uint32_t, 64> w{};
  for (int i = 0; i < 16; ++i) {
    w[i] = std::uint32_t(block[4 * i]) << 24 | std::uint32_t(block[4 * i + 1]) << 16 |
           std::uint32_t(block[4 * i + 2]) << 8 | std::uint32_t(block[4 * i + 3]);
  }
  for (int i = 16; i < 64; ++i) {
    const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
    const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  std::array<std::uint32_t, 8> v = h;
  for (int i = 0; i < 64; ++i) {
    const std::uint32_t S1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
    const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
    const std::uint32_t t1 = v[7] + S1 + ch + kRound[i] + w[i];
    const std::uint32_t S0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
    const std::uint32_t maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
    const std::uint32_t t2 = S0 + maj;
    v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
  }
  for (int i = 0; i < 8; ++i) h[i] += v[i];
}

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot be read (for the job's key)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string sha256Hex(std::string_view bytes) {
  std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                    0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const std::size_t full = bytes.size() / 64;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  for (std::size_t b = 0; b < full; ++b) compress(h, p + 64 * b);
  // The padding: 0x80, zeros, the message length in bits (big-endian, 64 bits).
  std::array<unsigned char, 128> tail{};
  const std::size_t rest = bytes.size() - 64 * full;
  for (std::size_t i = 0; i < rest; ++i) tail[i] = p[64 * full + i];
  tail[rest] = 0x80;
  const std::size_t tail_len = rest + 9 <= 64 ? 64 : 128;
  const std::uint64_t bits = static_cast<std::uint64_t>(bytes.size()) * 8;
  for (int i = 0; i < 8; ++i) tail[tail_len - 1 - i] = static_cast<unsigned char>(bits >> (8 * i));
  compress(h, tail.data());
  if (tail_len == 128) compress(h, tail.data() + 64);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::uint32_t x : h) {
    for (int s = 28; s >= 0; s -= 4) out += hex[(x >> s) & 0xf];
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
