// The program's own surface: help, version, usage errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eocal/version.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/temp_dir.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;

TEST(Cli, HelpListsTheSubCommandsAndExitsZero) {
  const auto r = RunEocal({"--help"});
  EXPECT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("geolocate"));
}

// The help points to the repository's own description of the files and
// commands, each of which exists.
TEST(Cli, HelpPointsToTheDocsThatDescribeTheFormatsAndCommands) {
  const auto r = RunEocal({"--help"});
  for (const char* page : {"docs/geometry.md", "docs/formats.md", "docs/command_line.md"}) {
    EXPECT_THAT(r.out, HasSubstr(page));
    EXPECT_FALSE(testing::ReadFile(std::string(EOCAL_SOURCE_DIR) + "/" + page).empty()) << page;
  }
}

TEST(Cli, EverySubCommandHasItsOwnHelp) {
  const auto r = RunEocal({"geolocate", "--help"});
  EXPECT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("--measurements"));
  EXPECT_THAT(r.out, HasSubstr("--calibration"));
  EXPECT_THAT(r.out, HasSubstr("--output"));
}

TEST(Cli, EnumeratedOptionsShowTheirWordsAndDefaultNotCli11sMap) {
  // Every sub-command's help: no "ENUM:value in {both->2,...} OR {2,0,1}".
  for (const char* command : {"calibrate", "report", "geolocate", "locate", "sightings", "simulate", "montecarlo",
                              "plan", "validate", "compare"}) {
    const auto r = RunEocal({command, "--help"});
    EXPECT_THAT(r, testing::Succeeded()) << command;
    EXPECT_THAT(r.out, ::testing::Not(HasSubstr("->"))) << command;
    EXPECT_THAT(r.out, ::testing::Not(HasSubstr("ENUM"))) << command;
  }
  const auto calibrate = RunEocal({"calibrate", "--help"});
  EXPECT_THAT(calibrate.out, HasSubstr("--method {linear,nonlinear,both}=both"));
  EXPECT_THAT(calibrate.out, HasSubstr("--loss {none,huber,cauchy}=huber"));
  // And the words still work.
  EXPECT_THAT(RunEocal({"calibrate", "--method", "quadratic", "--measurements", "m.csv", "--control-points", "g.csv",
                        "-o", "c.yaml"}).err,
              HasSubstr("--method"));
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const auto r = RunEocal({"--version"});
  EXPECT_THAT(r, testing::Succeeded());
  EXPECT_EQ(r.out, std::string(kVersion) + "\n");
}

TEST(Cli, UsageErrorsExitTwoWithOneLineOnStandardError) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{},
        {"fly"},
        {"geolocate"},
        {"geolocate", "--measurements", "m.csv"},
        {"geolocate", "--measurements", "m.csv", "-o", "t.csv", "--frobnicate"},
        {"geolocate", "--measurements", "m.csv", "-o", "t.csv", "--lever-arm-m", "1,2"}}) {
    const auto r = RunEocal(args);
    EXPECT_THAT(r, testing::RefusedAsBadInput("")) << ::testing::PrintToString(args);
    EXPECT_EQ(r.out, "");
  }
}

TEST(ProgramMatchers, ARefusalIsExitTwoWithOneErrorLineHoldingTheText) {
  // The shared matcher every end-to-end refusal is checked with.
  testing::ProgramResult r;
  r.exit_status = 2;
  r.err = "eocal: error: m.csv:3:5: column 'range_m' value '-1': range must be > 0 metres\n";
  EXPECT_THAT(r, testing::RefusedAsBadInput("m.csv:3:5:"));
  EXPECT_THAT(r, ::testing::Not(testing::RefusedAsBadInput("m.csv:4:")));
  testing::ProgramResult two_lines = r;
  two_lines.err += "more\n";
  EXPECT_THAT(two_lines, ::testing::Not(testing::RefusedAsBadInput("m.csv:3:5:")));
  testing::ProgramResult exit_one = r;
  exit_one.exit_status = 1;
  EXPECT_THAT(exit_one, ::testing::Not(testing::RefusedAsBadInput("m.csv:3:5:")));
  testing::ProgramResult unprefixed = r;
  unprefixed.err = "m.csv:3:5: bad\n";
  EXPECT_THAT(unprefixed, ::testing::Not(testing::RefusedAsBadInput("m.csv:3:5:")));
  EXPECT_THAT(r, ::testing::Not(testing::Succeeded()));
  EXPECT_THAT(r, testing::ExitedWith(2));
}

}  // namespace
}  // namespace eocal
