#pragma once
// Each subcommand lives in cmd_<name>.cpp and registers itself on the root app here.
#include <CLI/CLI.hpp>

#include "bench/bench.hpp"

namespace vantage::cli {

void setup_audit(CLI::App& app);
/// `vantage batch`: many plans audited on one site (cmd_batch.cpp).
void setup_batch(CLI::App& app);
/// `vantage bench`: the benchmarks, in apps/bench/.
using bench::setup_bench;
void setup_report(CLI::App& app);
/// `vantage paper DIR`: the page of the paper's comparisons (cmd_paper.cpp).
void setup_paper(CLI::App& app);
/// `vantage mesh city|mountains|plane`: procedural meshes (cmd_mesh.cpp).
void setup_mesh(CLI::App& app);
/// `vantage mesh extrude`: prisms from GeoJSON footprints (cmd_mesh_extrude.cpp).
void setup_mesh_extrude(CLI::App& mesh);
/// `vantage plan waypoints|fill-gaps` (cmd_plan.cpp).
void setup_plan(CLI::App& app);
/// `vantage plan tour` (cmd_tour.cpp), added by setup_plan.
void setup_tour(CLI::App& plan);
/// `vantage plan trajectory` (cmd_trajectory.cpp), added by setup_plan.
void setup_trajectory(CLI::App& plan);
/// `vantage plan methods` (cmd_plan_methods.cpp), added by setup_plan.
void setup_plan_methods(CLI::App& plan);

/// `vantage optimize`: altitude refinement against measured coverage (cmd_optimize.cpp).
void setup_optimize(CLI::App& app);

}  // namespace vantage::cli
