#include "mocca/robot/model_cache.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace mocca::robot {

namespace {

/// 128-bit hash (two independent 64-bit lanes of multiply–xorshift mixing over 8-byte words):
/// a cache key, not a cryptographic digest.
class Hasher {
 public:
  void add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      mix(w);
    }
    std::uint64_t tail = 0;
    if (size > i) std::memcpy(&tail, p + i, size - i);
    mix(tail ^ (static_cast<std::uint64_t>(size - i) << 56));
    mix(static_cast<std::uint64_t>(size));
  }
  void add(const std::string& s) { add(s.data(), s.size()); }
  std::string hex() const {
    char out[33];
    std::snprintf(out, sizeof(out), "%016llx%016llx", static_cast<unsigned long long>(a_),
                  static_cast<unsigned long long>(b_));
    return out;
  }

 private:
  void mix(std::uint64_t w) {
    a_ = (a_ ^ w) * 0x9E3779B97F4A7C15ull;
    a_ ^= a_ >> 29;
    b_ = (b_ + w) * 0xC2B2AE3D27D4EB4Full;
    b_ ^= b_ >> 31;
    b_ = b_ * 0x165667B19E3779F9ull + a_;
  }
  std::uint64_t a_ = 0x243F6A8885A308D3ull, b_ = 0x13198A2E03707344ull;
};

bool readAll(const fs::path& file, std::string& out) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return static_cast<bool>(in) || in.eof();
}

/// A file reference that leaves the model's folder (its contents would not be in the key).
bool referencesOutside(const std::string& xml) {
  static const std::regex attr(R"re(\b(?:file|meshdir|texturedir|assetdir)\s*=\s*"([^"]*)")re");
  for (std::sregex_iterator it(xml.begin(), xml.end(), attr), end; it != end; ++it) {
    const std::string value = (*it)[1].str();
    if (value.empty()) continue;
    if (value.front() == '/' || value.front() == '~' || value.find("..") != std::string::npos)
      return true;
  }
  return false;
}

constexpr std::uintmax_t kCacheBytes = 256ull << 20;  // entries beyond this: oldest removed
constexpr std::uintmax_t kFreeBytes = 1ull << 30;     // no new entry when the disk has less free

/// Removes the least recently used entries (by modification time, which a load refreshes) until
/// the folder's entries total at most kCacheBytes.
void evict(const fs::path& folder) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::uintmax_t total = 0;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".mjb" || !it->is_regular_file(ec)) continue;
    total += it->file_size(ec);
    entries.emplace_back(it->last_write_time(ec), it->path());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& [time, path] : entries) {
    if (total <= kCacheBytes) break;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (fs::remove(path, ec)) total -= size;
  }
}

}  // namespace

fs::path modelCacheFolder() {
  if (const char* v = std::getenv("MOCCA_MODEL_CACHE")) {
    if (std::string(v) == "off") return {};
    if (*v != '\0') return fs::path(v);
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x != '\0')
    return fs::path(x) / "mocca" / "models";
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0')
    return fs::path(h) / ".cache" / "mocca" / "models";
  return {};
}

std::optional<fs::path> modelCacheFile(const fs::path& xml_file) {
  const fs::path folder = modelCacheFolder();
  if (folder.empty()) return std::nullopt;
  std::error_code ec;
  const fs::path root = fs::absolute(xml_file, ec).parent_path();
  if (ec) return std::nullopt;
  // Every file of the tree, in a fixed order, by its path relative to the root and its contents.
  std::vector<fs::path> files;
  const auto opts = fs::directory_options::follow_directory_symlink |
                    fs::directory_options::skip_permission_denied;
  for (fs::recursive_directory_iterator it(root, opts, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->is_regular_file(ec)) files.push_back(fs::relative(it->path(), root, ec));
  }
  if (ec) return std::nullopt;
  std::sort(files.begin(), files.end());
  Hasher h;
  h.add(std::string(mj_versionString()) + " mjtNum " + std::to_string(sizeof(mjtNum)));
  h.add(xml_file.filename().string());  // which file of the tree is the model
  std::string content;
  for (const fs::path& f : files) {
    if (!readAll(root / f, content)) return std::nullopt;
    if (f.extension() == ".xml" && referencesOutside(content)) return std::nullopt;
    h.add(f.string());
    h.add(content);
  }
  return folder / (h.hex() + ".mjb");
}

std::shared_ptr<mjModel> loadCachedModel(const fs::path& xml_file) {
  return loadCacheEntry(modelCacheFile(xml_file));
}

void storeCachedModel(const fs::path& xml_file, const mjModel* model) {
  storeCacheEntry(modelCacheFile(xml_file), model);
}

std::shared_ptr<mjModel> loadCacheEntry(const std::optional<fs::path>& file) {
  std::error_code ec;
  if (!file || !fs::is_regular_file(*file, ec)) return nullptr;
  mjModel* m = mj_loadModel(file->string().c_str(), nullptr);
  if (m == nullptr) {
    fs::remove(*file, ec);  // unreadable (truncated, another MuJoCo build): compile again
    return nullptr;
  }
  fs::last_write_time(*file, fs::file_time_type::clock::now(), ec);  // recently used
  return std::shared_ptr<mjModel>(m, mj_deleteModel);
}

void storeCacheEntry(const std::optional<fs::path>& file, const mjModel* model) {
  if (!file || model == nullptr) return;
  std::error_code ec;
  fs::create_directories(file->parent_path(), ec);
  if (ec) return;
  const fs::space_info space = fs::space(file->parent_path(), ec);
  if (ec || space.available < kFreeBytes) return;
  const fs::path tmp = file->string() + ".tmp" + std::to_string(::getpid());
  mj_saveModel(model, tmp.string().c_str(), nullptr, 0);  // reports no failure: read it back
  mjModel* check = mj_loadModel(tmp.string().c_str(), nullptr);
  const bool ok = check != nullptr && check->nq == model->nq && check->nv == model->nv &&
                  check->ngeom == model->ngeom && check->nmeshvert == model->nmeshvert;
  if (check != nullptr) mj_deleteModel(check);
  if (!ok) {
    fs::remove(tmp, ec);
    return;
  }
  fs::rename(tmp, *file, ec);
  if (ec) fs::remove(tmp, ec);
  evict(file->parent_path());
}

}  // namespace mocca::robot
