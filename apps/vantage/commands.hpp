#pragma once
// Each subcommand lives in cmd_<name>.cpp and registers itself on the root app here.
#include <CLI/CLI.hpp>

namespace vantage::cli {


}  // namespace vantage::cli
