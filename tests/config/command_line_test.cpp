// The value checks every executable's command line shares (swarmsweep/config/app.hpp).
#include "swarmsweep/config/app.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmsweep::config {
namespace {

// Parses `args` into one option checked by `validator`: nullopt when refused, with the message.
template <class T>
std::optional<T> parse(const std::vector<std::string>& args, const CLI::Validator& validator, std::string* error) {
  CLI::App app;
  T value{};
  app.add_option("--x", value)->transform(validator);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11's vector form is last-first
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    *error = e.what();
    return std::nullopt;
  }
  return value;
}

TEST(WholeNumberIn, ReadsDecimalWhereCli11AloneReadsOctalOrHex) {
  std::string error;
  EXPECT_EQ(parse<int>({"--x", "010"}, whole_number_in(0, 232), &error), 10);
  EXPECT_EQ(parse<int>({"--x", "0"}, whole_number_in(0, 232), &error), 0);
  EXPECT_EQ(parse<int>({"--x", "232"}, whole_number_in(0, 232), &error), 232);
  EXPECT_EQ(parse<int>({"--x", " 7 "}, whole_number_in(0, 232), &error), 7);
  EXPECT_EQ(parse<int>({"--x", "+7"}, whole_number_in(0, 232), &error), 7);
}

TEST(WholeNumberIn, RefusesByNameWhatIsNoWholeNumberInRange) {
  for (const std::string bad : {"ten", "0x10", "233", "-1", "1.5", "", " ", "+", "7 7", "99999999999999999999"}) {
    std::string error;
    EXPECT_FALSE(parse<int>({"--x", bad}, whole_number_in(0, 232), &error)) << bad;
    EXPECT_NE(error.find("must be a whole number from 0 to 232, got '" + bad + "'"), std::string::npos) << error;
  }
}

TEST(UnsignedInteger, RefusesANegativeSeedThatCli11WouldWrapAround) {
  std::string error;
  EXPECT_FALSE(parse<std::uint64_t>({"--x", "-1"}, unsigned_integer(), &error));
  EXPECT_NE(error.find("must be a whole number from 0 to 18446744073709551615, got '-1'"), std::string::npos) << error;
  EXPECT_EQ(parse<std::uint64_t>({"--x", "010"}, unsigned_integer(), &error), 10u);
}

}  // namespace
}  // namespace swarmsweep::config
