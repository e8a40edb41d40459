// The bundled example data is what examples/tools/make_example_flight makes,
// byte for byte: examples/README.md's account of it stays true.
#include <gtest/gtest.h>

#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using testing::ReadFile;
using testing::TempDir;

TEST(Examples, FlightIsReproducedByteForByteByItsGenerator) {
  TempDir dir;
  const auto r = testing::RunProgram(EOCAL_MAKE_EXAMPLE_FLIGHT, {dir.path()});
  ASSERT_THAT(r, testing::Succeeded());
  const std::string examples = eocal::testing::ExamplePath("flight/");
  for (const char* file : {"measurements.csv", "control_points.csv", "calibration_truth.yaml"}) {
    const std::string committed = ReadFile(examples + file);
    ASSERT_FALSE(committed.empty()) << file;
    EXPECT_EQ(ReadFile(dir / file), committed) << file << " differs from its generator's output";
  }
}

}  // namespace
}  // namespace eocal
