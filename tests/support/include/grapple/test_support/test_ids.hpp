// A DDS domain and a run id per test process and test name, so ctest -j runs multi-process
// tests side by side without one test's participants seeing another's.
#pragma once

#include <string>

namespace grapple::test_support {

// The running GoogleTest case's name (e.g. "Name/0" for a parameterized one).
std::string currentTestName();
// A domain in first..first+count-1 from the test name and this process's pid.
int testDomain(const std::string& test_name, int first = 100, int count = 100);
// prefix + pid + "-" + the test name with every non-alphanumeric character as '-'.
std::string testRunId(const std::string& test_name, const std::string& prefix = "t");

}  // namespace grapple::test_support
