#include "mission_file.hpp"

#include <fstream>
#include <string_view>

#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::cli {
namespace {
std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return std::string(s);
}

[[noreturn]] void fail(const std::string& path, long line, const std::string& message) {
  throw Error(ErrorCategory::kUsage, path + ":" + std::to_string(line) + ": " + message, path, line);
}
}  // namespace

std::string mission_file_argument(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (a == "--config" && i + 1 < argc) return argv[i + 1];
    if (a.rfind("--config=", 0) == 0) return std::string(a.substr(9));
  }
  return {};
}

void check_mission_file(const CLI::App& app, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io_error(path, "cannot open the mission file");
  const CLI::App* section = &app;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno > 100000 || line.size() > 100000) fail(path, lineno, "not a mission file (too long)");
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#' || s[0] == ';') continue;
    if (s[0] == '[') {
      if (s.back() != ']') fail(path, lineno, "section header needs a closing ']'");
      const std::string name = trim(std::string_view(s).substr(1, s.size() - 2));
      section = &app;
      std::size_t from = 0;
      while (true) {
        const std::size_t dot = name.find('.', from);
        const std::string part = name.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        const CLI::App* sub = nullptr;
        for (const CLI::App* c : section->get_subcommands({}))
          if (c->get_name() == part) sub = c;
        if (sub == nullptr) fail(path, lineno, "[" + printable_excerpt(name) + "] is not a subcommand");
        section = sub;
        if (dot == std::string::npos) break;
        from = dot + 1;
      }
      continue;
    }
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos) fail(path, lineno, "expected key = value, got '" + printable_excerpt(s) + "'");
    const std::string key = trim(std::string_view(s).substr(0, eq));
    if (key.empty()) fail(path, lineno, "key missing before '='");
    bool known = false;
    for (const CLI::Option* o : section->get_options())
      for (const auto& n : o->get_lnames()) known = known || n == key;
    if (!known) {
      const std::string where = section == &app ? "vantage" : "'" + section->get_name() + "'";
      fail(path, lineno,
           "unknown key '" + printable_excerpt(key) + "': " + where + " has no --" + printable_excerpt(key) + " option");
    }
  }
}

}  // namespace vantage::cli
