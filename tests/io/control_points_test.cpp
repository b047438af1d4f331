// GCP CSVs as survey crews write them: with or without a header, comma, semicolon or tab,
// easting/northing or lon/lat names, z optional; bad rows name the file, the row and the field.
#include <gtest/gtest.h>

#include <string>

#include "support/errors.hpp"
#include "support/files.hpp"
#include "support/scenes.hpp"
#include "vantage/io/control_points.hpp"

using namespace vantage;
using vantage::testing::expect_error;
using vantage::testing::write_text;

namespace {

std::string file(const std::string& name, const std::string& text) {
  return write_text(vantage::testing::temp_dir("control_points") + "/" + name, text);
}

}  // namespace

TEST(ControlPoints, ReadsHeaderlessRowsWithAndWithoutZ) {
  const auto p = io::read_control_points(file("plain.csv", "G1,10.5,-20.25,3\nG2,11,12\n\n# a comment\nG3,1e2,2,\n"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].id, "G1");
  EXPECT_DOUBLE_EQ(p[0].x, 10.5);
  EXPECT_DOUBLE_EQ(p[0].y, -20.25);
  ASSERT_TRUE(p[0].z);
  EXPECT_DOUBLE_EQ(*p[0].z, 3.0);
  EXPECT_FALSE(p[1].z);
  EXPECT_FALSE(p[2].z);  // an empty z field: no z
  EXPECT_DOUBLE_EQ(p[2].x, 100.0);
  EXPECT_EQ(p[2].line, 5u);
}

TEST(ControlPoints, HeadersNameTheColumnsInAnyOrderAndSeparator) {
  const auto a = io::read_control_points(file("en.csv", "\xEF\xBB\xBFName;Northing;Easting;Elevation\r\nA;5200010;500020;431.5\r\n"));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].id, "A");
  EXPECT_DOUBLE_EQ(a[0].x, 500020.0);
  EXPECT_DOUBLE_EQ(a[0].y, 5200010.0);
  EXPECT_DOUBLE_EQ(*a[0].z, 431.5);
  const auto b = io::read_control_points(file("ll.tsv", "lat\tlon\tlabel\n46.95\t7.45\tP-1\n"));
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].id, "P-1");
  EXPECT_DOUBLE_EQ(b[0].x, 7.45);
  EXPECT_DOUBLE_EQ(b[0].y, 46.95);
  EXPECT_FALSE(b[0].z);
  // No id column: the points are numbered.
  const auto c = io::read_control_points(file("xy.csv", "x,y\n1,2\n3,4\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].id, "2");
}

TEST(ControlPoints, BadRowsNameFileRowAndField) {
  const std::string bad = file("bad.csv", "id,x,y,z\nG1,1,2,3\nG2,1,north,3\n");
  expect_error([&] { io::read_control_points(bad); }, {"bad.csv", ":3", "y 'north' is not a finite number"});
  const std::string nan = file("nan.csv", "G1,1,2,nan\n");
  expect_error([&] { io::read_control_points(nan); }, {"nan.csv", "z 'nan'"});
  const std::string dup = file("dup.csv", "G1,1,2\nG1,3,4\n");
  expect_error([&] { io::read_control_points(dup); }, {"dup.csv", ":2", "duplicate id 'G1'"});
  const std::string short_row = file("short.csv", "id,x,y\nG1,1\n");
  expect_error([&] { io::read_control_points(short_row); }, {"short.csv", ":2", "no y"});
  const std::string header = file("header.csv", "id,lat,height\nG1,1,2\n");
  expect_error([&] { io::read_control_points(header); }, {"header.csv", ":1", "no x column"});
  const std::string empty = file("empty.csv", "# nothing\n\n");
  expect_error([&] { io::read_control_points(empty); }, {"empty.csv", "no control point"});
  expect_error([&] { io::read_control_points("/no/such/gcps.csv"); }, {"/no/such/gcps.csv"});
}
