// Cutting a child's output into lines, and where the lines go: the log
// file (appended to) and the console with the child's name in front.

#include "child_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace smcpc::launch::test {
namespace {

std::vector<std::string> split(LineSplitter& s, const std::vector<std::string>& chunks,
                               bool finish = true) {
  std::vector<std::string> lines;
  const auto add = [&](std::string_view l) { lines.emplace_back(l); };
  for (const auto& c : chunks) s.feed(c, add);
  if (finish) s.finish(add);
  return lines;
}

TEST(LineSplitter, JoinsLinesAcrossChunksAndKeepsAFinalLineWithoutNewline) {
  LineSplitter s;
  EXPECT_EQ(split(s, {"on", "e\ntw", "o\n\nthr", "ee"}),
            (std::vector<std::string>{"one", "two", "", "three"}));
  EXPECT_EQ(split(s, {"a\n"}), (std::vector<std::string>{"a"}));  // nothing left over
}

TEST(LineSplitter, CutsLinesLongerThanTheLimit) {
  LineSplitter s(4);
  EXPECT_EQ(split(s, {"abcdefghij\n"}), (std::vector<std::string>{"abcd", "efgh", "ij"}));
  // Exactly the limit, then the newline (in one chunk or the next): one line.
  EXPECT_EQ(split(s, {"abcd\nxy"}), (std::vector<std::string>{"abcd", "xy"}));
  EXPECT_EQ(split(s, {"ab", "cd", "\n", "e"}), (std::vector<std::string>{"abcd", "e"}));
}

using ChildLogTest = LogDirTest;

TEST_F(ChildLogTest, WritesTheFileAndThePrefixedConsoleNotesInTheFileOnly) {
  std::filesystem::create_directories(dir_);
  const auto file = dir_ / "x.log";
  std::ostringstream console;
  {
    ChildLog log(file, "cloud/a", &console);
    log.note("start");
    log.output("one\ntw");
    log.output("o\nrest");
    log.end_of_output();
  }
  {
    ChildLog log(file, "cloud/a", nullptr);  // appended to
    log.output("again\n");
    EXPECT_EQ(log.write_errors(), 0u);
  }
  EXPECT_EQ(console.str(), "[cloud/a] one\n[cloud/a] two\n[cloud/a] rest\n");
  EXPECT_EQ(child_lines(file), (std::vector<std::string>{"one", "two", "rest", "again"}));
  const std::string text = read_text(file);
  EXPECT_EQ(text.rfind("-- supervisor ", 0), 0u) << text;
  EXPECT_NE(text.find("Z: start\n"), std::string::npos) << text;
}

TEST_F(ChildLogTest, AFileThatCannotBeOpenedIsNamed) {
  try {
    ChildLog log(dir_ / "missing-dir" / "x.log", "x", nullptr);
    FAIL() << "opened a file in a missing directory";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing-dir/x.log"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace smcpc::launch::test
