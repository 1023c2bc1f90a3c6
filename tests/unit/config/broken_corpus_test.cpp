// Every file in tests/data/broken has one defect and says on its first line
// what the loader must report: "# expect: <line>:<column>: <message part>".

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::config {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpus() {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(SMCPC_BROKEN_DIR)) {
    if (entry.path().extension() == ".yaml") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Expectation {
  int line = 0;
  int column = 0;
  std::string message;
};

Expectation expectation_of(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  static const std::regex pattern(R"(^# expect: (\d+):(\d+): (.+)$)");
  std::smatch m;
  if (!std::regex_match(first, m, pattern)) {
    ADD_FAILURE() << path << ": first line is not '# expect: <line>:<column>: <message>'";
    return {};
  }
  return {std::stoi(m[1]), std::stoi(m[2]), m[3]};
}

class BrokenCorpus : public testing::TestWithParam<std::string> {};

TEST_P(BrokenCorpus, ReportsTheExpectedDiagnostic) {
  const std::string& path = GetParam();
  const Expectation want = expectation_of(path);
  try {
    load_scenario(path);
    FAIL() << path << " loaded without error";
  } catch (const ConfigError& e) {
    const auto& ds = e.diagnostics();
    const bool found = std::any_of(ds.begin(), ds.end(), [&](const Diagnostic& d) {
      return d.mark.source == path && d.mark.line == want.line && d.mark.column == want.column &&
             d.message.find(want.message) != std::string::npos;
    });
    EXPECT_TRUE(found) << "wanted " << want.line << ":" << want.column << ": " << want.message
                       << "\ngot:\n"
                       << e.what();
    EXPECT_NE(std::string(e.what()).find("line " + std::to_string(want.line)), std::string::npos);
  }
}

std::string test_name(const testing::TestParamInfo<std::string>& info) {
  std::string name = fs::path(info.param).stem().string();
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
      '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, BrokenCorpus, testing::ValuesIn(corpus()), test_name);

TEST(BrokenCorpusSize, AtLeast35Files) {
  EXPECT_GE(corpus().size(), 35U);
}

}  // namespace
}  // namespace smcpc::config
