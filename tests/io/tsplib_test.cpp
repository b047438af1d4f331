// The TSPLIB reader: the variants real files come in (blanks around ':', CRLF, no EOF), every
// malformed input refused with the file, line and field named, and TSPLIB's rounded length.
#include "vantage/io/tsplib.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;
using vantage::testing::temp_dir;

namespace {

std::string write_text(const std::string& name, const std::string& text) {
  static const std::string dir = temp_dir("tsplib");
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kHeader = "NAME : tri\nCOMMENT : a right triangle\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n";

// The message of the vantage::Error that reading `text` throws ("no error" when none).
std::string error_of(const std::string& name, const std::string& text) {
  const std::string path = write_text(name, text);
  try {
    io::read_tsplib(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // the message starts with the file
    return what.substr(path.size());
  }
  return "no error";
}

}  // namespace

TEST(Tsplib, ReadsNodesInIdOrderWithOrWithoutEof) {
  const std::string body = "NODE_COORD_SECTION\n1 0 0\n3 0 4\n2 3.0 0.0e0\n";
  for (const std::string& tail : {std::string("EOF\n"), std::string(), std::string("\nEOF\n\n")}) {
    const io::TsplibInstance t = io::read_tsplib(write_text("tri.tsp", std::string(kHeader) + body + tail));
    EXPECT_EQ(t.name, "tri");
    ASSERT_EQ(t.points.size(), 3u);
    EXPECT_EQ(t.points[1], Vec2(3, 0));  // node 2, listed third
    EXPECT_EQ(t.points[2], Vec2(0, 4));
  }
}

TEST(Tsplib, AcceptsCrlfColonsWithoutBlanksAndNoName) {
  const io::TsplibInstance t = io::read_tsplib(write_text(
      "square.tsp", "TYPE: TSP\r\nDIMENSION:4\r\nEDGE_WEIGHT_TYPE:EUC_2D\r\nNODE_COORD_SECTION\r\n 1 0 0\r\n2 10 0\r\n"
                    "3\t10 10\r\n4 0 10\r\nEOF\r\n"));
  EXPECT_EQ(t.name, "square");  // the file's stem
  ASSERT_EQ(t.points.size(), 4u);
  EXPECT_EQ(t.points[3], Vec2(0, 10));
  EXPECT_EQ(io::tsplib_length(t.points, {0, 1, 2, 3}), 40);
  EXPECT_EQ(io::tsplib_length(t.points, {0, 2, 1, 3}), 10 + 14 + 10 + 14);  // nint(14.142)
}

TEST(Tsplib, LengthRoundsEachLegToTheNearestInteger) {
  // Legs 2.5 (halves round up), 2.4 and 4.9 → 3 + 2 + 5. Two points 0.5 apart: each of the
  // two legs rounds to 1, so the tour is 2 where the rounded true length would be 1.
  EXPECT_EQ(io::tsplib_length({{0, 0}, {2.5, 0}, {4.9, 0}}, {0, 1, 2}), 3 + 2 + 5);
  EXPECT_EQ(io::tsplib_length({{0, 0}, {0.5, 0}}, {0, 1}), 2);
  EXPECT_THROW(io::tsplib_length({{0, 0}}, {0, 1}), Error);
}

TEST(Tsplib, MalformedFilesNameTheLineAndField) {
  const std::string h = kHeader;
  EXPECT_EQ(error_of("x.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 zero 0\n3 0 4\n"),
            ":8: node coordinate 'x' is not a number");
  EXPECT_EQ(error_of("y.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 3 nan\n3 0 4\n"), ":8: node coordinate 'y' is not finite");
  EXPECT_EQ(error_of("f.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 3\n3 0 4\n"),
            ":8: node line needs 'id x y', found 2 fields");
  EXPECT_EQ(error_of("id.tsp", h + "NODE_COORD_SECTION\n1 0 0\nb 3 0\n3 0 4\n"), ":8: node id 'b' is not an integer");
  EXPECT_EQ(error_of("range.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 3 0\n4 0 4\n"),
            ":9: node id 4 is outside 1..3 (DIMENSION)");
  EXPECT_EQ(error_of("twice.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 3 0\n2 0 4\n"), ":9: node id 2 appears twice");
  EXPECT_EQ(error_of("few.tsp", h + "NODE_COORD_SECTION\n1 0 0\n2 3 0\nEOF\n"),
            ":4: DIMENSION is 3 but NODE_COORD_SECTION has 2 nodes");
  EXPECT_EQ(error_of("nosec.tsp", h + "1 0 0\n"), ":6: expected 'KEY : value' or a section name, found '1 0 0'");
  EXPECT_EQ(error_of("nosec2.tsp", h + "EOF\n"), ": no NODE_COORD_SECTION");
  EXPECT_EQ(error_of("dim.tsp", "DIMENSION : three\n"), ":1: DIMENSION 'three' is not a positive integer");
  EXPECT_EQ(error_of("nodim.tsp", "EDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n"),
            ":2: NODE_COORD_SECTION before DIMENSION");
  EXPECT_EQ(error_of("att.tsp", "DIMENSION : 3\nEDGE_WEIGHT_TYPE : ATT\n"),
            ":2: EDGE_WEIGHT_TYPE ATT is not supported (only EUC_2D)");
  EXPECT_EQ(error_of("atsp.tsp", "TYPE : ATSP\n"), ":1: TYPE ATSP is not supported (only TSP)");
  EXPECT_EQ(error_of("ew.tsp", "DIMENSION : 3\nEDGE_WEIGHT_SECTION\n"),
            ":2: EDGE_WEIGHT_SECTION is not supported (only NODE_COORD_SECTION)");
}

TEST(Tsplib, MissingFileIsAnIoError) {
  try {
    io::read_tsplib(temp_dir("tsplib_missing") + "/none.tsp");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kIo);
  }
}

TEST(Tsplib, OptimaListReadsNamesAndRefusesBadLines) {
  const auto optima = io::read_tsplib_optima(write_text("optima.txt", "# proven optima\nberlin52 : 7542\r\n\neil51: 426\n"));
  ASSERT_EQ(optima.size(), 2u);
  EXPECT_EQ(optima.at("berlin52"), 7542);
  EXPECT_EQ(optima.at("eil51"), 426);
  for (const auto& [text, message] :
       {std::pair<std::string, std::string>{"a : 1\nb 2\n", ":2: expected 'name : length'"},
        {"a : -1\n", ":1: length '-1' of a is not a non-negative integer"},
        {"a : 1\na : 2\n", ":2: a is listed twice"}}) {
    const std::string path = write_text("bad_optima.txt", text);
    try {
      io::read_tsplib_optima(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), path + message);
    }
  }
}
