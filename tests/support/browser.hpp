#pragma once
// Headless Chromium for the tests that render pages (skipped by them when it is absent).
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/cli.hpp"

namespace vantage::testing {

/// The JSON spec inside a view3d.html's text (null when it has none).
inline nlohmann::json view3d_page_spec(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"v3d-spec\">";
  const auto a = page.find(open), b = page.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) return {};
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

/// The Chromium binary, or "" when none is installed.
inline std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

/// What one headless start printed.
struct BrowserRun {
  int exit_code = -1;
  std::string dom;  ///< --dump-dom: the page's DOM after its scripts ran
  std::string log;  ///< stderr: console messages, script errors, failed loads
};

/// Opens `url` in a `width` × `height` window with WebGL on SwiftShader (the CPU: no GPU on a
/// build machine), no network (every host name fails to resolve), writes a screenshot to
/// `screenshot` and returns the DOM and the log. Output into files, not a pipe: Chromium's
/// crash handler outlives the browser and would hold a pipe open.
inline BrowserRun open_with_webgl(const std::string& browser, const std::string& url, int width, int height,
                                  const std::string& scratch, const std::string& screenshot) {
  const std::string cmd = browser + " --headless --no-sandbox --no-first-run --hide-scrollbars" +
                          " --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader" +
                          " --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir=" + scratch + "/chromium-profile" +
                          " --window-size=" + std::to_string(width) + "," + std::to_string(height) +
                          " --virtual-time-budget=4000 --enable-logging=stderr --v=0 --screenshot=" + screenshot +
                          " --dump-dom '" + url + "' >" + scratch + "/dom.html 2>" + scratch + "/chromium.log";
  BrowserRun r;
  r.exit_code = std::system(cmd.c_str());
  r.dom = slurp(scratch + "/dom.html");
  r.log = slurp(scratch + "/chromium.log");
  return r;
}

}  // namespace vantage::testing
