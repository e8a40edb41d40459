// The program's own surface: help, version, usage errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eocal/version.h"
#include "testing/run_program.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;

TEST(Cli, HelpListsTheSubCommandsAndExitsZero) {
  const auto r = RunEocal({"--help"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_THAT(r.out, HasSubstr("geolocate"));
}

TEST(Cli, EverySubCommandHasItsOwnHelp) {
  const auto r = RunEocal({"geolocate", "--help"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_THAT(r.out, HasSubstr("--measurements"));
  EXPECT_THAT(r.out, HasSubstr("--calibration"));
  EXPECT_THAT(r.out, HasSubstr("--output"));
}

TEST(Cli, EnumeratedOptionsShowTheirWordsAndDefaultNotCli11sMap) {
  // Every sub-command's help: no "ENUM:value in {both->2,...} OR {2,0,1}".
  for (const char* command : {"calibrate", "report", "geolocate", "locate", "sightings", "simulate", "montecarlo",
                              "plan", "validate", "compare"}) {
    const auto r = RunEocal({command, "--help"});
    EXPECT_EQ(r.exit_status, 0) << command;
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
  EXPECT_EQ(r.exit_status, 0);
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
    EXPECT_EQ(r.exit_status, 2) << ::testing::PrintToString(args);
    EXPECT_THAT(r.err, ::testing::StartsWith("eocal: error: "));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

}  // namespace
}  // namespace eocal
