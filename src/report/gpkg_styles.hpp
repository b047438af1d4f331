#pragma once
// The default QGIS style of each coverage.gpkg layer, stored in the GeoPackage's
// `layer_styles` table (the table QGIS itself writes and reads when a layer is loaded: the row
// of its f_table_name with useAsDefault = 1 styles it). Private to src/report.
#include <string>
#include <vector>

class GDALDataset;  // gdal_priv.h, included by the .cpp files that write packages

namespace vantage::report {

// The QML document of layer `layer` ("waypoints", "legs", "holes", "footprints", "path",
// "photos"); empty for another name.
std::string layer_style_qml(const std::string& layer);

// Adds the layer_styles table with the default style of each of `layers`. Throws kIo naming
// `path` when GDAL cannot.
void write_layer_styles(GDALDataset& ds, const std::string& path, const std::vector<std::string>& layers);

}  // namespace vantage::report
