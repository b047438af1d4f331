// The commit's test hook (src/io/staged_directory.cpp calls it when it is defined): linked into
// vantage_tests, and built as libvantage_test_hooks.so that the CLI tests preload into the real
// binary. VANTAGE_TEST_COMMIT_HOOK=kill:N makes the commit SIGKILL itself after N renames (a
// crash between two renames); pause:MS makes it wait MS milliseconds, holding the lock, before
// the first. Unset: nothing.
#include <signal.h>

#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <thread>

extern "C" void vantage_test_commit_hook(std::size_t renamed) {
  const char* hook = std::getenv("VANTAGE_TEST_COMMIT_HOOK");
  if (!hook) return;
  const std::string h = hook;
  if (h.rfind("kill:", 0) == 0 && std::strtoul(h.c_str() + 5, nullptr, 10) == renamed) ::raise(SIGKILL);
  if (h.rfind("pause:", 0) == 0 && renamed == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(std::strtoul(h.c_str() + 6, nullptr, 10)));
}
