#pragma once
// JSON helpers over nlohmann::json for metrics and benchmark files. JSON has no Inf/NaN, so, as
// DESIGN.md pins, non-finite doubles are written as the strings "inf", "-inf" and "nan" and read
// back with toDouble(). Files are written atomically: a reader never sees a half-written file.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace mocca::io {

/// A JSON number for a finite `x`, else the string "inf", "-inf" or "nan".
nlohmann::json toJson(double x);

/// A JSON array of the entries of `v`, each converted as by toJson(double).
nlohmann::json toJson(const Eigen::Ref<const Eigen::VectorXd>& v);

/// A copy of `j` in which every non-finite floating-point number, at any depth (objects and
/// arrays), is replaced by "inf", "-inf" or "nan". Everything else is unchanged.
nlohmann::json encodeNonFinite(const nlohmann::json& j);

/// The double held by `j`: a JSON number, or one of the strings "inf", "-inf", "nan" (also
/// "+inf"). @throws std::invalid_argument for anything else (the message shows the value)
double toDouble(const nlohmann::json& j);

/// The double at `j[key]` (as by toDouble()) if `j` is an object holding `key` with a non-null
/// value, else `fallback` (NaN unless given): a result file's optional number.
/// @throws std::invalid_argument if the value is neither a number nor one of the three strings
double numberOr(const nlohmann::json& j, const char* key,
                double fallback = std::numeric_limits<double>::quiet_NaN());

/// An array of numbers (or the three strings) as a vector, each entry as by toDouble().
/// @throws std::invalid_argument if `j` is not such an array
Eigen::VectorXd toVector(const nlohmann::json& j);

/// Writes `j` (after encodeNonFinite) to `path` atomically: into a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. On failure the temporary file is removed and
/// any previous file at `path` is left intact.
/// @param indent pretty-print indentation in spaces (negative: one line)
/// @throws std::runtime_error naming the path and the system error
void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& j, int indent = 2);

/// Parses the JSON file at `path`. Non-finite strings stay strings; convert with toDouble().
/// @throws mocca::InputError naming the file for unreadable or malformed JSON
nlohmann::json readJsonFile(const std::filesystem::path& path);

/// Checks a metrics object against DESIGN.md's rules: a JSON object with a boolean "success" and a
/// string "status", and every key (at any depth) snake_case ([a-z][a-z0-9_]*). Unit suffixes
/// cannot be checked mechanically and are not. Returns one message per problem (empty: valid).
std::vector<std::string> checkMetrics(const nlohmann::json& metrics);

}  // namespace mocca::io
