#include "grapple/test_support/test_ids.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <functional>

namespace grapple::test_support {

std::string currentTestName() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

int testDomain(const std::string& test_name, int first, int count) {
  const std::size_t h = std::hash<std::string>{}(test_name + "/" + std::to_string(getpid()));
  return first + static_cast<int>(h % static_cast<std::size_t>(count));
}

std::string testRunId(const std::string& test_name, const std::string& prefix) {
  std::string id = prefix + std::to_string(getpid()) + "-";
  for (char c : test_name) id += (std::isalnum(static_cast<unsigned char>(c)) != 0) ? c : '-';
  return id;
}

}  // namespace grapple::test_support
