#pragma once
// Errors a user can cause (a bad file, field or value). The CLI prints what() on one line and
// exits with code 2. Programming errors are not InputError: a wrong size or argument at an API
// boundary throws std::invalid_argument in every build (mocca/common/check.hpp), and a module's
// internal invariants are assertions.

#include <stdexcept>
#include <string>

namespace mocca {

class InputError : public std::runtime_error {
 public:
  /// @param file   the file the bad input came from ("" if none, e.g. a command-line value)
  /// @param field  the field or key path inside that file, e.g. "feet[0].half_extents"
  /// @param message what is wrong, including the offending value
  InputError(std::string file, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  /// What is wrong, without the file and field prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string field_;
  std::string message_;
};

}  // namespace mocca
