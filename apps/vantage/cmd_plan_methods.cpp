// vantage plan methods: every planning method of the library, once, with its family and a
// one-line description (plan::planner_methods), as a table or as JSON for scripts and the
// QGIS provider.
#include <fmt/core.h>

#include <memory>
#include <string>

#include "commands.hpp"
#include "vantage/plan/planner.hpp"

namespace vantage::cli {
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void run_methods(bool json) {
  const auto& methods = plan::planner_methods();
  if (json) {
    fmt::print("[\n");
    for (std::size_t k = 0; k < methods.size(); ++k)
      fmt::print("  {{\"name\": {}, \"family\": {}, \"description\": {}}}{}\n", json_string(methods[k].name),
                 json_string(plan::family_name(methods[k].family)), json_string(methods[k].description),
                 k + 1 < methods.size() ? "," : "");
    fmt::print("]\n");
    return;
  }
  for (const auto& m : methods) fmt::print("{:<12} {:<11} {}\n", m.name, plan::family_name(m.family), m.description);
}

}  // namespace

void setup_plan_methods(CLI::App& plan) {
  auto json = std::make_shared<bool>(false);
  auto* sub = plan.add_subcommand("methods",
                                  "List every planning method: its name, family (waypoints, tour, trajectory) and what it does");
  sub->add_flag("--json", *json, "Print [{name, family, description}, ...] as JSON");
  sub->callback([json] { run_methods(*json); });
}

}  // namespace vantage::cli
