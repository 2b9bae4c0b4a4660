#include "hitmap/common/Options.h"

#include <gtest/gtest.h>

#include "hitmap/common/Error.h"
#include "support/Expect.h"

using hitmap::Options;

using hitmap::test::errorOf;

TEST(Options, ParsesTypedValues) {
  const Options o = Options::parse("cell_size=0.5&seed=3&strict=true&name=abc", "maze.map");
  EXPECT_DOUBLE_EQ(o.getDouble("cell_size", 1.0), 0.5);
  EXPECT_EQ(o.getInt("seed", 0), 3);
  EXPECT_TRUE(o.getBool("strict", false));
  EXPECT_EQ(o.getString("name", ""), "abc");
  EXPECT_DOUBLE_EQ(o.getDouble("absent", 2.5), 2.5);
  EXPECT_NO_THROW(o.requireAllUsed());
}

TEST(Options, NamesTheKeyOfBadValues) {
  const Options o = Options::parse("cell_size=abc&seed=1.5&strict=maybe&r=nan", "maze.map");
  EXPECT_EQ(errorOf([&] { o.getDouble("cell_size", 1.0); }),
            "maze.map: option 'cell_size' must be a finite number, got 'abc'");
  EXPECT_NE(errorOf([&] { o.getInt("seed", 0); }).find("'seed' must be an integer"), std::string::npos);
  EXPECT_NE(errorOf([&] { o.getBool("strict", false); }).find("'strict'"), std::string::npos);
  EXPECT_NE(errorOf([&] { o.getDouble("r", 0.0); }).find("'r'"), std::string::npos);
}

TEST(Options, RefusesUnknownKeysAndMalformedItems) {
  const Options o = Options::parse("cel_size=0.5", "maze.map");
  EXPECT_EQ(errorOf([&] { o.requireAllUsed(); }), "maze.map: unknown option 'cel_size'");
  EXPECT_NE(errorOf([] { Options::parse("novalue", "x"); }).find("key=value"), std::string::npos);
}
