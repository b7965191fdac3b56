#include <gtest/gtest.h>

#include "solver/common/error.hpp"
#include "solver/common/progress.hpp"

namespace rwmi {
namespace {

TEST(Errors, InputErrorNamesKeyValueAndRange) {
  const InputError e("solute.diffusion", "-1", "a number > 0 [m^2/s]");
  const std::string what = e.what();
  EXPECT_NE(what.find("solute.diffusion"), std::string::npos);
  EXPECT_NE(what.find("-1"), std::string::npos);
  EXPECT_NE(what.find("> 0"), std::string::npos);
}

TEST(Errors, FormatNumberRoundTrips) {
  EXPECT_EQ(format_number(2e-4), "0.0002");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(std::stod(format_number(1.0 / 3.0)), 1.0 / 3.0);
}

TEST(Progress, LineShowsStepTimeRateAndEta) {
  ProgressReporter p(1000, 2e-4);
  const std::string line = p.format_line(250, 5.0);
  EXPECT_NE(line.find("step 250/1000"), std::string::npos) << line;
  EXPECT_NE(line.find("t = 0.05 s"), std::string::npos) << line;
  EXPECT_NE(line.find("50.0 steps/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 15.0s"), std::string::npos) << line;
}

}  // namespace
}  // namespace rwmi
