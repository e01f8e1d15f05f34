#include <gtest/gtest.h>

#include "solver/error.hpp"

namespace {
void input_error_names_file_line_field() {
  liftoff::InputError e("case.toml", 12, "slider.crown_nm", "not a number: 'abc'");
  EXPECT_STREQ(e.what(), "case.toml:12: field 'slider.crown_nm': not a number: 'abc'");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "slider.crown_nm");
}
void require_throws_with_location() {
  try {
    LIFTOFF_REQUIRE(1 == 2, "one is not two");
    FAIL() << "LIFTOFF_REQUIRE did not throw";
  } catch (const liftoff::Error& e) {
    std::string s = e.what();
    EXPECT_NE(s.find("one is not two"), std::string::npos);
    EXPECT_NE(s.find("test_errors.cpp"), std::string::npos);
  }
}
}  // namespace

TEST(Errors, InputErrorNamesFileLineField) { input_error_names_file_line_field(); }
TEST(Errors, RequireThrowsWithLocation) { require_throws_with_location(); }
