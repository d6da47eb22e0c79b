// Every command's `--help` example names input files that exist in the
// repository, so the example runs from the repository root as it says.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

std::vector<std::string> Commands() {
  const test::CommandResult help = test::Ridgeline("--help");
  std::vector<std::string> commands;
  std::istringstream lines(help.output);
  std::string line;
  while (std::getline(lines, line)) {
    // "  NAME ..." lines list the commands; their descriptions are indented further.
    if (line.size() > 2 && line[0] == ' ' && line[1] == ' ' && line[2] != ' ') {
      commands.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return commands;
}

TEST(HelpExamplesTest, EveryExampleNamesInputFilesThatExist) {
  const std::vector<std::string> commands = Commands();
  ASSERT_GE(commands.size(), 15U);
  int files = 0;
  for (const std::string& command : commands) {
    if (command == "version") continue;
    const test::CommandResult help = test::Ridgeline("help " + command);
    ASSERT_EQ(help.exit_code, 0) << command << ": " << help.output;
    const std::size_t example = help.output.find("example:\n");
    ASSERT_NE(example, std::string::npos) << command << " has no example";
    std::istringstream words(help.output.substr(example + 9));
    std::string word;
    while (words >> word) {
      const bool input =
          word.starts_with("campaigns/") || word.starts_with("benchmarks/") || word.starts_with("tests/");
      if (!input) continue;
      ++files;
      EXPECT_TRUE(std::filesystem::exists(test::SourcePath(word))) << command << ": its example names " << word;
    }
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace ridgeline
