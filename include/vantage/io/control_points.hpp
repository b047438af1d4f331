#pragma once
/// Ground control points (GCPs) of a survey: the marks a photogrammetry run ties its model to.
/// Each needs to be seen by at least three photos to be measured.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace vantage::io {

struct ControlPoint {
  std::string id;
  double x = 0.0, y = 0.0;  ///< as written (the file's CRS: local, projected or lon/lat)
  std::optional<double> z;  ///< as written; unset when the row has no z
  std::size_t line = 0;     ///< 1-based row of the file, for messages
};

/// Reads a GCP CSV: one point per row `id,x,y[,z]`, separated by commas, semicolons or tabs
/// (the first data row decides); blank lines and lines starting with # are skipped. A first row
/// whose x and y are not numbers is a header naming the columns (any case: id/name/label/gcp,
/// x/easting/e/lon/longitude, y/northing/n/lat/latitude, z/elevation/alt/altitude/height/h);
/// without one the columns are id,x,y[,z]. Throws kInput naming the file, the row and the field
/// for a bad or missing number, an empty id, a duplicate id, a header without x or y, and a file
/// without any point; kIo when it cannot be read.
std::vector<ControlPoint> read_control_points(const std::string& path);

}  // namespace vantage::io
