#pragma once
// Where mocca finds its shipped files and the team's shared folder.

#include <filesystem>
#include <optional>

namespace mocca {

/// The mocca source tree (compiled in; overridden by the environment variable MOCCA_SOURCE_DIR).
std::filesystem::path sourceDir();

/// The shared folder beside the project (../shared: the TALOS model), or nullopt when absent.
/// Overridden by the environment variable MOCCA_SHARED_DIR.
std::optional<std::filesystem::path> sharedDir();

}  // namespace mocca
