#include "ctxmap/core/semantics.hpp"

#include <gtest/gtest.h>

namespace ctxmap::core {
namespace {

TEST(Movability, ToStringAndParseRoundTrip) {
  for (Movability m :
       {Movability::kUnknown, Movability::kImmovable, Movability::kMovable, Movability::kMobile}) {
    const auto back = parse_movability(to_string(m));
    ASSERT_TRUE(back.has_value()) << to_string(m);
    EXPECT_EQ(*back, m);
  }
  EXPECT_EQ(to_string(Movability::kImmovable), "immovable");
  EXPECT_EQ(to_string(Movability::kMovable), "movable");
  EXPECT_EQ(to_string(Movability::kMobile), "mobile");
  EXPECT_EQ(to_string(Movability::kUnknown), "unknown");
  EXPECT_EQ(to_string(static_cast<Movability>(17)), "unknown");
}

TEST(Movability, ParseIsCaseInsensitiveAndStrict) {
  EXPECT_EQ(parse_movability("IMMOVABLE"), Movability::kImmovable);
  EXPECT_EQ(parse_movability("Movable"), Movability::kMovable);
  EXPECT_EQ(parse_movability("mObIlE"), Movability::kMobile);
  EXPECT_EQ(parse_movability("Unknown"), Movability::kUnknown);
  EXPECT_EQ(parse_movability(""), std::nullopt);
  EXPECT_EQ(parse_movability("movable "), std::nullopt);
  EXPECT_EQ(parse_movability(" mobile"), std::nullopt);
  EXPECT_EQ(parse_movability("move"), std::nullopt);
  EXPECT_EQ(parse_movability("immovable-ish"), std::nullopt);
  EXPECT_EQ(parse_movability("2"), std::nullopt);
}

}  // namespace
}  // namespace ctxmap::core
