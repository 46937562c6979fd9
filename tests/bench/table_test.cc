#include "tools/bench/table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace csrbf::bench {
namespace {

// Parses RFC 4180 CSV (LF line ends) back into rows, to check the writer.
std::vector<std::vector<std::string>> ParseCsv(const std::string& s) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, in_quotes = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < s.size() && s[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty() && !quoted) {
      in_quotes = quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
      quoted = false;
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      quoted = false;
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(Table, CsvRoundTripsAwkwardCells) {
  Table t{"id", "title", {"a", "b,c", "d"}, {}};
  t.AddRow({"plain", "with, comma", "with \"quote\""});
  t.AddRow({"line\nbreak", "", "x"});
  const auto rows = ParseCsv(t.ToCsv());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a", "b,c", "d"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"plain", "with, comma", "with \"quote\""}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"line\nbreak", "", "x"}));
}

TEST(Table, RowsAreNormalizedToTheColumnCount) {
  Table t{"id", "", {"a", "b"}, {}};
  t.AddRow({"1"});
  t.AddRow({"1", "2", "3"});
  for (const auto& r : ParseCsv(t.ToCsv())) EXPECT_EQ(r.size(), 2u);
}

TEST(Table, CsvFieldQuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("abc"), "abc");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("a\"b"), "\"a\"\"b\"");
  EXPECT_EQ(CsvField("a\rb"), "\"a\rb\"");
}

TEST(Table, MarkdownHasOneLinePerRowAndEscapesPipes) {
  Table t{"id", "", {"x", "y"}, {}};
  t.AddRow({"a|b", "c\nd"});
  t.AddRow({"", "e"});
  const std::string md = t.ToMarkdown();
  EXPECT_EQ(md, "| x | y |\n|---|---|\n| a\\|b | c d |\n|   | e |\n");
}

TEST(FormatNumber, FixedDigitsAndSpecialValues) {
  EXPECT_EQ(FormatNumber(3.14159, 2), "3.14");
  EXPECT_EQ(FormatNumber(-0.5, 0), "-0");
  EXPECT_EQ(FormatNumber(NAN, 2), "nan");
  EXPECT_EQ(FormatNumber(INFINITY, 2), "inf");
  EXPECT_EQ(FormatNumber(-INFINITY, 2), "-inf");
}

}  // namespace
}  // namespace csrbf::bench
