#pragma once
// Preconditions at API boundaries that hold in every build type. `assert` is compiled out in
// Release, the only build CI runs, so a size a caller got wrong would read or write out of
// bounds there. These checks cost one comparison; they throw std::invalid_argument (a programming
// error of the caller, not an InputError of a user's file) with a message that names the function,
// the argument and both sizes, e.g. "World::step: tau (na) has 29 entries, expected 30".
// Internal invariants of a module stay `assert`s. The 1 kHz path does not call these per tick
// where its sizes were fixed at construction: it checks once, at construction or at its public
// entry (and the whole-body controller reports a wrong size as a fallback instead of throwing).

#include <string>

namespace mocca {

/// Throws std::invalid_argument "<where>: <what> has <got> entries, expected <expected>".
[[noreturn]] void throwSizeMismatch(const char* where, const char* what, long got, long expected);

/// Throws std::invalid_argument "<where>: <message>".
[[noreturn]] void throwInvalidArgument(const char* where, const std::string& message);

/// Checks that an argument has the size the callee needs; see throwSizeMismatch. `what` names the
/// argument and, in parentheses, the dimension it must have: "tau (na)" gives
/// "World::step: tau (na) has 29 entries, expected 30".
inline void checkSize(const char* where, const char* what, long got, long expected) {
  if (got != expected) throwSizeMismatch(where, what, got, expected);
}

}  // namespace mocca
