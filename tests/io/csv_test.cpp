// Tests of the CSV reader on the real 5514 captive-test file and on inline texts with one
// fault each; every error must name the line (and column, for numbers).
#include "dissel/io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "dissel/core/error.h"

namespace dissel {
namespace {

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

std::string error_of_parse(const std::string& text) {
  try {
    parse_csv(text, "t.csv");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "t.csv");
    return e.what();
  }
  ADD_FAILURE() << "parse_csv accepted: " << text;
  return "";
}

TEST(ReadCsv, Captive5514) {
  const std::string path = std::string(DISSEL_SHARED_DATA_DIR) + "/5514_captive.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "reference data not found at " << path;
  const CsvTable t = read_csv(path);
  EXPECT_EQ(t.source, path);
  ASSERT_EQ(t.comments.size(), 7u);
  EXPECT_EQ(t.comments[0].rfind("NSWCCD model 5514", 0), 0u) << t.comments[0];
  EXPECT_EQ(t.header_line, 8);
  const std::vector<std::string> expected_columns = {"run",
                                                     "beta_deg",
                                                     "delta_deg",
                                                     "heel_deg",
                                                     "speed_kn",
                                                     "surge_kN",
                                                     "sway_kN",
                                                     "yaw_kNm",
                                                     "roll_kNm",
                                                     "surge_dissel_kN",
                                                     "sway_dissel_kN",
                                                     "yaw_dissel_kNm",
                                                     "roll_dissel_kNm"};
  EXPECT_EQ(t.columns, expected_columns);
  ASSERT_EQ(t.rows.size(), 7u);
  EXPECT_EQ(t.rows.front().line, 9);
  EXPECT_EQ(t.rows.back().line, 15);
  const int run = t.column("run"), speed = t.column("speed_kn"), yaw = t.column("yaw_kNm");
  EXPECT_EQ(t.number(0, run), 1022.0);
  EXPECT_EQ(t.number(0, t.column("beta_deg")), -4.0);
  EXPECT_DOUBLE_EQ(t.number(0, speed), 18.01);
  EXPECT_DOUBLE_EQ(t.number(5, yaw), 108973.7);
  EXPECT_EQ(t.number(6, run), 1279.0);
  EXPECT_DOUBLE_EQ(t.number(6, t.column("roll_dissel_kNm")), -11107.5);
}

TEST(ParseCsv, CommentsBlankLinesCrlfAndBom) {
  const CsvTable t = parse_csv(
      "\xEF\xBB\xBF# units: m\r\n\r\n  a , b,c\r\n1, 2 ,3\r\n\r\n#x\r\n4,,6\r\n", "t.csv");
  EXPECT_EQ(t.comments, (std::vector<std::string>{"units: m", "x"}));
  EXPECT_EQ(t.columns, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(t.header_line, 3);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[1].line, 7);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(t.number(0, 1), 2.0);
  EXPECT_EQ(t.optional_number(1, 1), std::nullopt);
  EXPECT_EQ(t.optional_number(1, 2), 6.0);
  EXPECT_TRUE(t.has_column("c"));
  EXPECT_FALSE(t.has_column("d"));
}

TEST(ParseCsv, HeaderWithoutRowsAndNoFinalNewline) {
  EXPECT_TRUE(parse_csv("x,y", "t.csv").rows.empty());
  const CsvTable t = parse_csv("x,y\n1,2", "t.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.number(0, 1), 2.0);
}

TEST(ParseCsv, TrailingCommaIsAnEmptyCell) {
  const CsvTable t = parse_csv("x,y,z\n1,2,\n", "t.csv");
  ASSERT_EQ(t.rows[0].cells.size(), 3u);
  EXPECT_EQ(t.rows[0].cells[2], "");
  EXPECT_TRUE(
      Contains(error_of_parse("x,y\n1,2,\n"),
               "t.csv: line 2: expected 2 cells, as in the header on line 1, found 3 cells"));
}

TEST(ParseCsv, QuotedCells) {
  const CsvTable t =
      parse_csv("name,note\n\"Smith, J.\" , \" say \"\"hi\"\" \"\n\"\",x\n", "t.csv");
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"Smith, J.", " say \"hi\" "}));
  EXPECT_EQ(t.rows[1].cells, (std::vector<std::string>{"", "x"}));
  EXPECT_TRUE(
      Contains(error_of_parse("a\n\"open\n"), "line 2: expected a closing '\"' on the same line"));
  EXPECT_TRUE(Contains(error_of_parse("a,b\n\"x\"y,1\n"),
                       "line 2: expected ',' or the end of the line after a quoted cell (cell 1)"));
  EXPECT_TRUE(Contains(
      error_of_parse("a,b\n1,2\"\n"),
      "line 2: expected a '\"' only at the start and end of a quoted cell (cell 2), found '2\"'"));
}

TEST(ParseCsv, WrongCellCountNamesTheLine) {
  EXPECT_TRUE(
      Contains(error_of_parse("# c\na,b,c\n1,2,3\n\n1,2\n"),
               "t.csv: line 5: expected 3 cells, as in the header on line 2, found 2 cells"));
}

TEST(ParseCsv, BadHeaders) {
  EXPECT_TRUE(Contains(error_of_parse(""),
                       "t.csv: expected a header line naming the columns, found an empty file"));
  EXPECT_TRUE(Contains(error_of_parse("# only\n\n"), "found only comments and blank lines"));
  EXPECT_TRUE(Contains(
      error_of_parse("a,,c\n"),
      "line 1 (header): expected a non-empty name for every column, found column 2 unnamed"));
  EXPECT_TRUE(
      Contains(error_of_parse("a,b,a\n"), "expected distinct column names, found 'a' twice"));
}

TEST(CsvTable, NumberErrorsNameLineAndColumn) {
  const CsvTable t = parse_csv("# c\nx,speed_kn\n1,abc\n2,\n3,nan\n4,1e999\n", "t.csv");
  auto what = [&](std::size_t row) -> std::string {
    try {
      t.number(row, 1);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(what(0), "t.csv: line 3, column speed_kn: expected a finite number, found 'abc'");
  EXPECT_EQ(what(1),
            "t.csv: line 4, column speed_kn: expected a finite number, found an empty cell");
  EXPECT_EQ(what(2), "t.csv: line 5, column speed_kn: expected a finite number, found 'nan'");
  EXPECT_EQ(what(3), "t.csv: line 6, column speed_kn: expected a finite number, found '1e999'");
  EXPECT_THROW(t.optional_number(0, 1), InputError);
  EXPECT_THROW(t.number(9, 0), std::out_of_range);
  EXPECT_THROW(t.number(0, 5), std::out_of_range);
}

TEST(CsvTable, UnknownColumnListsTheAvailableOnes) {
  const CsvTable t = parse_csv("x_m,y_m\n", "t.csv");
  try {
    t.column("z_m");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "t.csv: line 1 (header): expected a column named 'z_m', found columns x_m, y_m");
  }
}

TEST(ParseNumber, AcceptsDecimalFormsOnly) {
  EXPECT_EQ(parse_number("1.5"), 1.5);
  EXPECT_EQ(parse_number("+2"), 2.0);
  EXPECT_EQ(parse_number("-3e-2"), -0.03);
  EXPECT_EQ(parse_number(".5"), 0.5);
  EXPECT_TRUE(std::isinf(*parse_number("-inf")));
  EXPECT_EQ(parse_number(""), std::nullopt);
  EXPECT_EQ(parse_number("+"), std::nullopt);
  EXPECT_EQ(parse_number("+-1"), std::nullopt);
  EXPECT_EQ(parse_number(" 1"), std::nullopt);
  EXPECT_EQ(parse_number("1 "), std::nullopt);
  EXPECT_EQ(parse_number("0x10"), std::nullopt);
  EXPECT_EQ(parse_number("1,5"), std::nullopt);
}

TEST(ReadCsv, MissingFileIsAnInputError) {
  EXPECT_THROW(read_csv("/nonexistent/table.csv"), InputError);
}

}  // namespace
}  // namespace dissel
