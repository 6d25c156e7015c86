#include "axzb/core/option_names.h"

#include <gtest/gtest.h>

namespace axzb {
namespace {

TEST(OptionNames, EachInterfaceInItsOwnWords) {
  EXPECT_EQ(FlagName("invert_B", Caller::kCli), "--invert-B");
  EXPECT_EQ(FlagName("invert_B", Caller::kPython), "invert_B=True");
  EXPECT_EQ(FlagName("refine_camera", Caller::kCpp), "refine_camera = true");
  EXPECT_EQ(OptionWithValue("intrinsics", "hold", Caller::kCli), "--intrinsics hold");
  EXPECT_EQ(OptionWithValue("intrinsics", "hold", Caller::kPython), "intrinsics=\"hold\"");
  EXPECT_EQ(OptionWithValue("holdout", "4", Caller::kPython, false), "holdout=4");
  EXPECT_EQ(OptionWithValue("method", "ml", Caller::kCpp), "method = \"ml\"");
}

}  // namespace
}  // namespace axzb
