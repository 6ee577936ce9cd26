#include "mocca/common/check.hpp"

#include <stdexcept>

namespace mocca {

void throwSizeMismatch(const char* where, const char* what, long got, long expected) {
  throw std::invalid_argument(std::string(where) + ": " + what + " has " + std::to_string(got) +
                              " entries, expected " + std::to_string(expected));
}

void throwInvalidArgument(const char* where, const std::string& message) {
  throw std::invalid_argument(std::string(where) + ": " + message);
}

}  // namespace mocca
