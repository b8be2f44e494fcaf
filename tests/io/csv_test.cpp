#include "ctxmap/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;

TEST(Csv, SplitsPlainAndQuotedFields) {
  using V = std::vector<std::string>;
  EXPECT_EQ(split_csv_line("a,b,,c", {}), (V{"a", "b", "", "c"}));
  EXPECT_EQ(split_csv_line("", {}), (V{""}));
  EXPECT_EQ(split_csv_line("\"x,y\",\"say \"\"hi\"\"\",", {}), (V{"x,y", "say \"hi\"", ""}));
  expect_error([] { split_csv_line("\"open", {}); });
  expect_error([] { split_csv_line("\"a\"b", {}); });
  expect_error([] { split_csv_line("a\"b", {}); });
}

TEST(Csv, EscapeRoundTrips) {
  for (std::string s : {"plain", "", "a,b", "q\"uote", " lead", "trail "}) {
    const auto fields = split_csv_line(csv_escape(s) + "," + csv_escape(s), {});
    ASSERT_EQ(fields.size(), 2u) << s;
    EXPECT_EQ(fields[0], s);
  }
  EXPECT_THROW(csv_escape("a\nb"), std::invalid_argument);
}

TEST(Csv, StrictNumbers) {
  EXPECT_EQ(parse_int64("123"), 123);
  EXPECT_EQ(parse_int64("-9223372036854775808"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(parse_int64("+7"), 7);
  for (const char* bad :
       {"", " 1", "1 ", "1.0", "1e3", "0x10", "12a", "-", "+", "+-1", "9223372036854775808"})
    EXPECT_FALSE(parse_int64(bad).has_value()) << bad;
  EXPECT_FALSE(parse_int("3000000000").has_value());

  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_EQ(parse_double("-2e-3"), -2e-3);
  EXPECT_EQ(parse_double("+.5"), 0.5);
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_EQ(parse_double("-INF"), -std::numeric_limits<double>::infinity());
  for (const char* bad :
       {"", " 1", "1.5x", "1,5", "--1", "+-1", "0x1p3", "nan(1)", "e5", ".", "1e", "inf1"})
    EXPECT_FALSE(parse_double(bad).has_value()) << bad;
}

TEST(Csv, FormatDoubleRoundTrips) {
  for (double v :
       {0.0, -0.0, 0.1, 1.0 / 3.0, 1e-300, 1.7976931348623157e308, -123456.789e12, 5e-324}) {
    const auto text = format_double(v);
    ASSERT_TRUE(parse_double(text).has_value()) << text;
    EXPECT_EQ(*parse_double(text), v) << text;
  }
  EXPECT_EQ(format_double(std::nan("")), "nan");
  EXPECT_EQ(format_float(-std::numeric_limits<float>::infinity()), "-inf");
  EXPECT_EQ(format_double(2.0), "2");
}

TEST(Csv, ReaderReportsFileLineAndColumn) {
  test::TempDir tmp;
  const auto p = tmp / "t.csv";
  test::spit(p,
             "\xEF\xBB\xBF"
             "a,b\r\n1,2.5\r\n3,x\r\n\r\n");
  CsvReader csv(p);
  csv.expect_header({"a", "b"});
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.get_int(0), 1);
  EXPECT_EQ(csv.get_double(1), 2.5);
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 3);
  const auto e = expect_error([&] { csv.get_double(1); });
  EXPECT_EQ(e.location().file, p.string());
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "b");
  EXPECT_FALSE(csv.next());  // trailing empty lines are fine
}

TEST(Csv, ReaderRejectsBadShapes) {
  test::TempDir tmp;
  const auto p = tmp / "t.csv";
  test::spit(p, "a,b\n1,2,3\n");
  {
    CsvReader csv(p);
    EXPECT_EQ(expect_error([&] { csv.next(); }).location().line, 2);
  }
  test::spit(p, "a,b\n1,2\n\n3,4\n");
  {
    CsvReader csv(p);
    ASSERT_TRUE(csv.next());
    EXPECT_EQ(expect_error([&] { csv.next(); }).location().line, 3);
  }
  test::spit(p, "a,c\n");
  {
    CsvReader csv(p);
    const auto e = expect_error([&] { csv.expect_header({"a", "b"}); });
    EXPECT_EQ(e.location().line, 1);
    EXPECT_EQ(e.location().field, "b");
    EXPECT_EQ(expect_error([&] { csv.expect_header({"a", "c", "d"}); }).location().field, "d");
    EXPECT_EQ(expect_error([&] { csv.expect_header({"a"}); }).location().field, "c");
  }
  test::spit(p, "");
  expect_error([&] { CsvReader csv(p); });
  expect_error([&] { CsvReader csv(tmp / "missing.csv"); });
}

}  // namespace
}  // namespace ctxmap::io
