#pragma once
// Private: the 3D view's page template and script (src/report/assets/view3d.html, view3d.js),
// embedded at build time.

namespace vantage::report::detail {

/// The page with its placeholders @TITLE@, @SPEC@, @BUFFER@, @THREE@ and @VIEWER@, in that order.
extern const char* const kView3dHtml;
/// The viewer script.
extern const char* const kView3dJs;

}  // namespace vantage::report::detail
