#pragma once
// Cache of compiled MuJoCo models (MJB files), so that a model is compiled once per content
// rather than once per run: TALOS's compile (meshes, convex hulls) takes ≈ 0.3 s, loading its
// MJB ≈ 6 ms. See docs/scenario.md, "Compiled-model cache".

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace mocca::robot {

/// Where cached models go: $MOCCA_MODEL_CACHE if set (the value `off` disables the cache), else
/// $XDG_CACHE_HOME/mocca/models, else $HOME/.cache/mocca/models. Empty when disabled or when no
/// folder can be named.
std::filesystem::path modelCacheFolder();

/// The cache file for an MJCF file: a hash of the MuJoCo version and of every file in the
/// model's folder tree (paths and contents, symbolic links followed), so that any edit of the
/// model, an included file or a mesh selects another entry. Empty (not cacheable) when the cache
/// is disabled or when a file reference of the model leaves its folder (an absolute path or
/// `..` in an `include`, `file`, `meshdir`, `texturedir` or `assetdir` attribute).
std::optional<std::filesystem::path> modelCacheFile(const std::filesystem::path& xml_file);

/// Loads the cached model of `xml_file` if there is one; nullptr otherwise (also for an entry
/// MuJoCo cannot read, which is then removed).
std::shared_ptr<mjModel> loadCachedModel(const std::filesystem::path& xml_file);

/// Stores a model compiled from `xml_file` (written to a temporary file, then renamed: readers
/// never see a partial entry), then removes the least recently used entries beyond 256 MB in
/// all. Nothing is stored when the disk has less than 1 GB free; failures (read-only folder) are
/// ignored: the cache is an optimisation.
void storeCachedModel(const std::filesystem::path& xml_file, const mjModel* model);

/// loadCachedModel() and storeCachedModel() for an entry from modelCacheFile() (computing it,
/// which reads the whole folder tree, once for both; nullopt: nothing is loaded or stored).
std::shared_ptr<mjModel> loadCacheEntry(const std::optional<std::filesystem::path>& entry);
void storeCacheEntry(const std::optional<std::filesystem::path>& entry, const mjModel* model);

}  // namespace mocca::robot
