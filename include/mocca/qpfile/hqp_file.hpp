#pragma once
// The HQP problem file (JSON, schema in docs/hqp-problem-file.md): a hierarchy saved so that any
// problem the controller meets can be replayed, benchmarked and attached to a bug report.
// Non-finite numbers are written as the strings "inf", "-inf", "nan" (DESIGN.md).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "mocca/qp/hqp_problem.hpp"

namespace mocca::qp {

/// The hierarchy as the JSON document of the file format.
nlohmann::json hqpToJson(const qp::HqpProblem& problem);

/// Parses a document of the file format. Structure, types and sizes are checked (unknown keys
/// are errors); values may be non-finite (the solver reports such input as bad_input).
/// @param file the file name for error messages ("" if none)
/// @throws mocca::InputError(file, field, message naming the value)
qp::HqpProblem hqpFromJson(const nlohmann::json& j, const std::string& file = "");

/// Reads a problem file. @throws mocca::InputError for unreadable, malformed or invalid files
qp::HqpProblem readHqpFile(const std::filesystem::path& path);

/// Writes a problem file atomically. @throws std::runtime_error naming the path
void writeHqpFile(const std::filesystem::path& path, const qp::HqpProblem& problem);

}  // namespace mocca::qp
