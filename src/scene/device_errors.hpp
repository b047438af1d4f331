#pragma once
/// Private to scene/: the last error Embree reported on one device, kept for the text of the
/// vantage::Error that follows. Embree calls a device's error function on whichever thread hit
/// the error (its BVH build threads too), so recording and reading are serialised. std only, so
/// that the tests can check it without Embree.
#include <mutex>
#include <string>

namespace vantage::scene::detail {

class DeviceErrors {
 public:
  /// Keeps `text` as the last error (replacing an earlier one). Thread-safe.
  void record(std::string text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    last_ = std::move(text);
  }
  /// "Embree: <what> (<the last error>)", or "(no message from Embree)" when none was recorded;
  /// forgets the error, so that a later failure does not repeat it. Thread-safe.
  std::string describe(const std::string& what) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::string text = "Embree: " + what + " (" + (last_.empty() ? std::string("no message from Embree") : last_) + ")";
    last_.clear();
    return text;
  }

 private:
  std::mutex mutex_;
  std::string last_;
};

}  // namespace vantage::scene::detail
