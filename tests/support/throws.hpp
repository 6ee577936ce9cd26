#pragma once
// EXPECT_THROW_WITH(statement, Exception, "a", "b", ...): the statement throws Exception and its
// what() contains every listed fragment (the checks of mocca/common/check.hpp name the function,
// the argument and both sizes).

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

namespace mocca::test {

inline ::testing::AssertionResult containsAll(const std::string& what,
                                              std::initializer_list<const char*> fragments) {
  for (const char* f : fragments) {
    if (what.find(f) == std::string::npos) {
      return ::testing::AssertionFailure() << "\"" << what << "\" lacks \"" << f << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace mocca::test

#define EXPECT_THROW_WITH(statement, Exception, ...)                     \
  do {                                                                   \
    bool thrown_ = false;                                                \
    try {                                                                \
      statement;                                                         \
    } catch (const Exception& e_) {                                      \
      thrown_ = true;                                                    \
      EXPECT_TRUE(::mocca::test::containsAll(e_.what(), {__VA_ARGS__})); \
    }                                                                    \
    EXPECT_TRUE(thrown_) << #statement " did not throw " #Exception;     \
  } while (false)
