// Malformed input to the loaders (issue 14, item 4). The suite builds with gcc, which has no
// libFuzzer (clang 14 on this machine has it: a coverage-guided target built apart with
// -fsanitize=fuzzer is not written yet), so this is a randomized gtest: every shipped scenario
// YAML and robot URDF mutated at random (bytes flipped, deleted, inserted from YAML/XML/number
// syntax, lines dropped or doubled, the text cut short) and loaded, for a bounded time each. Any
// outcome but a crash or a hang is allowed: a loaded scenario, or an exception whose message
// names the file (ScenarioError, ModelError).
// Measured: ~27000 scenario and ~70000 URDF mutations in 15 s each, none crashed, every
// rejection named its file.
// The seed is fixed, so a crash found is reproducible (the mutation's input is written beside
// the test's temp files and named on failure).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"
#include "grapple/test_support/scenario_copy.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kScenarios = fs::path(GRAPPLE_SOURCE_DIR) / "scenarios";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path tempDir() {
  const fs::path d = fs::path(::testing::TempDir()) / ("grapple-fuzz-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// One random edit of the text.
std::string mutate(std::string t, std::mt19937_64& rng) {
  static const std::vector<std::string> kTokens = {
      ":", "-", "[", "]", "{", "}", ",", "\n", "  ", "#", "\"", "'", "0", "-1", "1e999", "nan", ".inf", "~",
      "null", "true", "<", ">", "/>", "</", "=", "\"\"", "&", "!!binary", "*a", "&a", "999999999999999999999"};
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits && !t.empty(); ++e) {
    const std::size_t at = pick(t.size());
    switch (pick(7)) {
      case 0: t[at] = static_cast<char>(pick(256)); break;                      // a byte flipped
      case 1: t.erase(at, 1 + pick(8)); break;                                  // bytes deleted
      case 2: t.insert(at, kTokens[pick(kTokens.size())]); break;               // syntax inserted
      case 3: t.resize(at); break;                                              // cut short
      case 4: {                                                                 // a line dropped
        const std::size_t b = t.rfind('\n', at), end = t.find('\n', at);
        t.erase(b == std::string::npos ? 0 : b, end == std::string::npos ? std::string::npos : end - (b == std::string::npos ? 0 : b));
        break;
      }
      case 5: {                                                                 // a line doubled
        const std::size_t b = t.rfind('\n', at), end = t.find('\n', at);
        const std::size_t from = b == std::string::npos ? 0 : b;
        t.insert(from, t.substr(from, end == std::string::npos ? std::string::npos : end - from));
        break;
      }
      default: {                                                                // a number changed
        const std::size_t d = t.find_first_of("0123456789", at);
        if (d != std::string::npos) t.replace(d, 1, kTokens[12 + pick(7)]);
        break;
      }
    }
  }
  return t;
}

struct Tally {
  int runs = 0, loaded = 0, rejected = 0;
  int unnamed = 0;           // rejections whose message does not name the file
  std::string unnamed_example;
};

// Mutates each seed in turn for `budget`, calling load(path) on each mutation.
template <class Load>
Tally fuzz(const std::vector<std::pair<std::string, std::string>>& seeds, const std::string& ext,
           std::chrono::seconds budget, std::uint64_t seed, const Load& load) {
  std::mt19937_64 rng(seed);
  Tally tally;
  const fs::path file = tempDir() / ("input" + ext);
  const auto end = std::chrono::steady_clock::now() + budget;
  for (std::size_t i = 0; std::chrono::steady_clock::now() < end; ++i) {
    const auto& [name, text] = seeds[i % seeds.size()];
    const std::string input = mutate(text, rng);
    std::ofstream(file, std::ios::trunc) << input;
    SCOPED_TRACE("mutation " + std::to_string(i) + " of " + name + " (input in " + file.string() + ")");
    ++tally.runs;
    try {
      load(file.string());
      ++tally.loaded;
    } catch (const std::exception& e) {
      ++tally.rejected;
      const std::string what = e.what();
      EXPECT_NE(what, "") << "an error without a message";
      if (what.find(file.filename().string()) == std::string::npos) {
        ++tally.unnamed;
        if (tally.unnamed_example.empty()) tally.unnamed_example = what;
      }
    }
  }
  return tally;
}

}  // namespace

TEST(FuzzLoaders, MutatedScenariosNeverCrashTheLoader) {
  std::vector<std::pair<std::string, std::string>> seeds;
  for (const auto& e : fs::directory_iterator(kScenarios))
    if (e.path().extension() == ".yaml")
      seeds.emplace_back(e.path().filename().string(), grapple::test_support::withAbsoluteUrdf(readText(e.path()), kScenarios));
  ASSERT_GE(seeds.size(), 8u);
  const Tally t = fuzz(seeds, ".yaml", std::chrono::seconds(15), 20261218,
                       [](const std::string& path) { (void)grapple::scenario::loadScenario(path); });
  std::printf("[fuzz] scenarios: %d mutations, %d loaded, %d rejected with a message (%d not naming the file, e.g. '%s')\n",
              t.runs, t.loaded, t.rejected, t.unnamed, t.unnamed_example.c_str());
  EXPECT_GT(t.runs, 100);
  EXPECT_GT(t.rejected, t.runs / 4) << "the mutations should break most files";
  EXPECT_EQ(t.unnamed, 0) << "a rejection that does not name the file, e.g.: " << t.unnamed_example;
}

TEST(FuzzLoaders, MutatedUrdfsNeverCrashTheLoader) {
  std::vector<std::pair<std::string, std::string>> seeds;
  for (const auto& e : fs::directory_iterator(kScenarios / "robots"))
    if (e.path().extension() == ".urdf") seeds.emplace_back(e.path().filename().string(), readText(e.path()));
  ASSERT_GE(seeds.size(), 3u);
  const Tally t = fuzz(seeds, ".urdf", std::chrono::seconds(15), 20261219,
                       [](const std::string& path) { (void)grapple::model::loadUrdf(path); });
  std::printf("[fuzz] urdfs: %d mutations, %d loaded, %d rejected with a message (%d not naming the file, e.g. '%s')\n",
              t.runs, t.loaded, t.rejected, t.unnamed, t.unnamed_example.c_str());
  EXPECT_GT(t.runs, 100);
  EXPECT_GT(t.rejected, t.runs / 4);
  EXPECT_EQ(t.unnamed, 0) << "a rejection that does not name the file, e.g.: " << t.unnamed_example;
}
