// The `ridgeline` command line: every command's --help (exit 0, its options,
// an example), the README's synopsis agreeing with it, `--opt=value`, and the
// malformed option uses refused with exit 64.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

namespace fs = std::filesystem;

/// The options each command accepted before it had --help (the sets its
/// parser was given), written out independently of the option tables.
const std::map<std::string, std::vector<std::string>> kOptions = {
    {"fly", {"variant", "seed", "flight", "trace", "ulog", "json", "force", "set"}},
    {"run",
     {"out", "threads", "flights", "variants", "shard", "shard-count", "max-attempts", "flight-time-limit", "force",
      "resume", "dry-run", "no-progress", "until-decided", "batch", "max-flights", "gates"}},
    {"validate", {}},
    {"replay", {"flight", "variant", "trace", "ulog", "json", "force"}},
    {"merge", {"out", "force"}},
    {"gate", {"gates", "junit", "markdown", "floor", "json", "force"}},
    {"compare", {"baseline", "json", "markdown", "resamples", "confidence", "force"}},
    {"report", {"out", "gates", "worst", "assets", "floor", "points", "ulog", "force"}},
    {"world", {"seed", "flight", "out", "force"}},
    {"tune",
     {"method", "loop", "controller", "decay-ratio", "time-base", "derivative", "inner-kp", "inner-ti-s", "inner-td-s",
      "thrust-gain-n", "mass-kg", "motor-time-constant-s", "plant", "spec", "variant", "step", "clearance-m"}},
    {"paper", {"spec", "flights", "json", "no-flights"}},
    {"bench", {"spec", "flights", "campaign-flights", "variant", "json", "smoke", "scan"}},
};

/// The option names of a help text: the first word of each line "  --name ...".
std::set<std::string> ListedOptions(const std::string& help) {
  std::set<std::string> names;
  std::istringstream lines(help);
  const std::regex option_line(R"(^  --([a-z0-9-]+)( |$).*)");
  for (std::string line; std::getline(lines, line);) {
    std::smatch match;
    if (std::regex_match(line, match, option_line)) names.insert(match[1].str());
  }
  return names;
}

TEST(CommandLineTest, EveryCommandHasAHelpListingItsOptionsWithAnExample) {
  for (const auto& [command, options] : kOptions) {
    for (const std::string& form : {command + " --help", command + " -h", "help " + command}) {
      const test::CommandResult result = test::Ridgeline(form);
      EXPECT_EQ(result.exit_code, 0) << form << "\n" << result.output;
      EXPECT_EQ(result.output.rfind("usage: ridgeline " + command + " ", 0), 0u) << form << "\n" << result.output;
      std::set<std::string> expected(options.begin(), options.end());
      expected.insert("help");
      EXPECT_EQ(ListedOptions(result.output), expected) << form << "\n" << result.output;
      EXPECT_NE(result.output.find("\nexample:\n  ridgeline " + command), std::string::npos) << result.output;
    }
  }
}

TEST(CommandLineTest, GivenHelpAmongOtherArgumentsThenOnlyTheHelpIsPrintedAndNothingIsWritten) {
  const test::TempPath out("help_out");
  const test::CommandResult result =
      test::Ridgeline("run " + test::SmallCampaign() + " --out " + out.str() + " --flights 2 --help");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("--flight-time-limit S"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out.path()));
}

TEST(CommandLineTest, TheReadmeSynopsisNamesOnlyOptionsTheHelpLists) {
  std::ifstream readme(test::SourcePath("README.md"));
  std::string line, command;
  bool in_section = false;
  std::map<std::string, std::set<std::string>> documented;
  const std::regex option(R"(--([a-z0-9-]+))");
  while (std::getline(readme, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## The command line";
    if (!in_section || line.rfind("    ", 0) != 0 || line.rfind("    ridgeline COMMAND", 0) == 0) continue;
    if (line.rfind("    ridgeline ", 0) == 0) command = line.substr(14, line.find(' ', 14) - 14);
    for (std::sregex_iterator it(line.begin(), line.end(), option), end; it != end; ++it) {
      documented[command].insert((*it)[1].str());
    }
  }
  ASSERT_GE(documented.size(), 10u);
  for (const auto& [name, options] : documented) {
    const std::set<std::string> listed = ListedOptions(test::Ridgeline(name + " --help").output);
    for (const std::string& documented_option : options) {
      EXPECT_TRUE(listed.contains(documented_option)) << "README: ridgeline " << name << " --" << documented_option;
    }
  }
}

TEST(CommandLineTest, GivenOptionEqualsValueThenTheSameAsTheSeparateValue) {
  const std::string& spec = test::SmallCampaign();
  const test::CommandResult separate = test::Ridgeline("fly " + spec + " --variant cascade --seed 7 --flight 2 --json");
  const test::CommandResult joined = test::Ridgeline("fly " + spec + " --variant=cascade --seed=7 --flight=2 --json");
  ASSERT_EQ(separate.exit_code, 0) << separate.output;
  EXPECT_EQ(joined.exit_code, 0) << joined.output;
  EXPECT_EQ(joined.output, separate.output);
  const test::TempPath out("equals_out");
  const test::CommandResult run =
      test::Ridgeline("run " + spec + " --out=" + out.str() + " --flights=1 --variants=pid,cascade --no-progress");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(out.path() / "flights" / "cascade" / "000000.json"));
}

TEST(CommandLineTest, GivenMalformedOptionsThenUsageErrorsNamingTheOption) {
  const test::TempPath scratch("malformed");
  fs::create_directories(scratch.path());
  const std::string& spec = test::SmallCampaign();
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"fly " + spec + " --variant pid --json=yes",
       "option --json is a switch and takes no value (found \"--json=yes\")"},
      {"run " + spec + " --out --force", "option --out needs a value (--out DIR)"},
      {"run " + spec + " --out= --flights 1", "option --out needs a value (--out DIR)"},
      {"fly " + spec + " --variant pid --seed 1 --seed 2", "option --seed given twice"},
      {"gate camp --gate gates.json", "unknown option --gate (ridgeline gate --help lists them)"},
      {"run " + spec + " --out x --threads 0", "--threads expects an integer in [1, 1024], found \"0\""},
  };
  for (const Case& c : cases) {
    const test::CommandResult result =
        test::Run("cd " + scratch.str() + " && " + test::RidgelineBinary() + " " + c.arguments);
    EXPECT_EQ(result.exit_code, 64) << c.arguments << "\n" << result.output;
    EXPECT_NE(result.output.find("ridgeline: " + c.message + "\n"), std::string::npos) << c.arguments << "\n"
                                                                                       << result.output;
  }
  EXPECT_TRUE(fs::is_empty(scratch.path()));  // no directory named "--force", nothing flown
}

}  // namespace
}  // namespace ridgeline
