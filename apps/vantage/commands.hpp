#pragma once
// Each subcommand lives in cmd_<name>.cpp and registers itself on the root app here.
#include <CLI/CLI.hpp>

namespace vantage::cli {

void setup_audit(CLI::App& app);
void setup_bench(CLI::App& app);
/// `vantage mesh city|mountains|plane`: procedural meshes (cmd_mesh.cpp).
void setup_mesh(CLI::App& app);


}  // namespace vantage::cli
