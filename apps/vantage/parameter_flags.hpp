#pragma once
// Library errors name the parameter they are about in backquotes ("`uavs` must be at least 1",
// issue 26): a library caller sees its own field names. The CLI shows its users its flags
// instead ("--uavs must be at least 1"), the messages it printed before.
#include <string>

namespace vantage::cli {

/// `message` with every backquoted parameter of the table replaced by its flag; other text and
/// backquoted words the table does not hold are kept as they are. O(message).
std::string with_cli_flags(const std::string& message);

/// The flag of a library parameter ("uavs" -> "--uavs"), or "" when the table has none.
std::string flag_of_parameter(const std::string& parameter);

}  // namespace vantage::cli
