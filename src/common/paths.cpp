#include "mocca/common/paths.hpp"

#include <cstdlib>

namespace mocca {

std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("MOCCA_SOURCE_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return MOCCA_SOURCE_DIR;
}

std::optional<std::filesystem::path> sharedDir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("MOCCA_SHARED_DIR"); env != nullptr && *env != '\0') {
    dir = env;
  } else {
    dir = sourceDir() / ".." / "shared";
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return std::filesystem::weakly_canonical(dir, ec);
}

}  // namespace mocca
