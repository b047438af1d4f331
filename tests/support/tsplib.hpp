#pragma once
// TSPLIB EUC_2D instances (../shared/data/tsplib) for the ETSP tests and the throwaway benchmark:
// the reader and TSPLIB's length (each leg rounded to the nearest integer, as its optima are).
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::testing {

/// The NODE_COORD_SECTION of an EUC_2D .tsp file (empty when the file cannot be read).
inline std::vector<Vec2> read_tsplib_euc2d(const std::string& path) {
  std::ifstream in(path);
  std::vector<Vec2> pts;
  std::string line;
  bool coords = false;
  while (std::getline(in, line)) {
    if (line.rfind("NODE_COORD_SECTION", 0) == 0) {
      coords = true;
      continue;
    }
    if (!coords) continue;
    if (line.rfind("EOF", 0) == 0) break;
    std::istringstream row(line);
    long id;
    double x, y;
    if (row >> id >> x >> y) pts.emplace_back(x, y);
  }
  return pts;
}

/// optima.txt: "name : length" per line.
inline std::map<std::string, long> read_tsplib_optima(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, long> out;
  std::string name, colon;
  long value;
  while (in >> name >> colon >> value) out[name] = value;
  return out;
}

/// The closed tour's length by TSPLIB's EUC_2D metric: nint of each leg.
template <class Order>
long tsplib_length(const std::vector<Vec2>& pts, const Order& order) {
  long s = 0;
  for (std::size_t i = 0; i < order.size(); ++i)
    s += std::lround((pts[order[i]] - pts[order[(i + 1) % order.size()]]).norm());
  return s;
}

}  // namespace vantage::testing
