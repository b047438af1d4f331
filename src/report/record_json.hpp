#pragma once
// JSON of the records shared by several result files.
#include "json_file.hpp"
#include "vantage/report/camera_record.hpp"

namespace vantage::report::detail {

nlohmann::ordered_json camera_json(const CameraRecord& c);
CameraRecord camera_from_json(const nlohmann::json& j, const std::string& path);

}  // namespace vantage::report::detail
