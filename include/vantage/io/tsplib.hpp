#pragma once
/// TSPLIB symmetric TSP instances (Reinelt, "TSPLIB — a traveling salesman problem library",
/// ORSA J. Computing 3(4), 1991): the reader of the EUC_2D .tsp files the ETSP order is measured
/// on, the optima list of the shared data, and TSPLIB's tour length (each leg rounded to the
/// nearest integer, which is how the published optima are measured).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::io {

/// One instance: its NAME (the file's stem when the header has none) and its cities in node-id
/// order (node i at points[i − 1]), in the file's units.
struct TsplibInstance {
  std::string name;
  std::vector<Vec2> points;
};

/// Reads a .tsp file of TYPE TSP and EDGE_WEIGHT_TYPE EUC_2D. Header lines are `KEY : value`
/// (blanks around the colon optional; unknown keys ignored); NODE_COORD_SECTION holds
/// `id x y` lines with ids 1..DIMENSION, each once; the final EOF line is optional (some
/// published files lack it); CRLF line ends and a UTF-8 BOM are accepted. Throws vantage::Error
/// kIo when the file cannot be read and kInput naming the file, line and field for anything
/// else: another TYPE or EDGE_WEIGHT_TYPE (ATT, CEIL_2D, GEO … are refused, not approximated),
/// a section other than NODE_COORD_SECTION, a missing or non-integer DIMENSION, a missing
/// NODE_COORD_SECTION, a node line without three fields or with a non-numeric or non-finite
/// field, a node id outside 1..DIMENSION or repeated, a node count other than DIMENSION. O(size).
TsplibInstance read_tsplib(const std::string& path);

/// Reads a list of `name : length` lines (the shared data's optima.txt; blank lines and lines
/// starting with '#' skipped). Throws vantage::Error kIo when unreadable, kInput naming the line
/// for a line of another shape, a length that is not a non-negative integer or a name twice.
std::map<std::string, long> read_tsplib_optima(const std::string& path);

/// The closed tour's length by TSPLIB's EUC_2D metric: the sum over legs of nint(distance)
/// (nint(x) = ⌊x + 0.5⌋). `order` indexes `points` (throws vantage::Error kInternal otherwise).
/// O(n).
long tsplib_length(const std::vector<Vec2>& points, const std::vector<std::size_t>& order);

}  // namespace vantage::io
