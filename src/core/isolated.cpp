#include "vantage/core/isolated.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/process_memory.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define VANTAGE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define VANTAGE_SANITIZED 1
#endif
#endif
#ifdef VANTAGE_SANITIZED
#include <sanitizer/common_interface_defs.h>
#endif

namespace vantage {
namespace {

// Child → parent message: status byte, category byte, 8-byte line, then the payload (the result,
// or the error message for the other statuses).
enum Status : std::uint8_t { kOk = 0, kVantageError = 1, kOutOfMemory = 2, kOtherError = 3 };

bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

[[noreturn]] void child_main(int fd, const std::function<std::string()>& work, std::size_t memory_bytes) {
  // A crash inside the library must not leave a core file of a multi-GB address space behind.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
#ifndef VANTAGE_SANITIZED
  // The sanitizers reserve terabytes of shadow address space: an address-space limit would stop
  // them, so sanitized builds rely on the parent's resident-memory watch alone.
  const std::size_t limit = process_memory("self").size_bytes + memory_bytes;
  const rlimit as{limit, limit};
  ::setrlimit(RLIMIT_AS, &as);
#else
  (void)memory_bytes;
  // ASan aborts a throwing operator new it cannot satisfy (a hostile file declaring 48 GB of
  // vertices) with a report on stderr, where the release build gets std::bad_alloc under the
  // address-space limit. The parent turns either exit into one line; the report goes to a file
  // (<tmp>/vantage-isolated.<pid>) so that stderr stays that one line and the report is kept.
  static const std::string report_path = (std::filesystem::temp_directory_path() / "vantage-isolated").string();
  __sanitizer_set_report_path(report_path.c_str());
#endif
  std::string header(10, '\0');
  std::string payload;
  try {
    payload = work();
    header[0] = static_cast<char>(kOk);
  } catch (const Error& e) {
    header[0] = static_cast<char>(kVantageError);
    header[1] = static_cast<char>(e.category());
    const std::int64_t line = e.line();
    std::memcpy(&header[2], &line, sizeof line);
    payload = e.what();
  } catch (const std::bad_alloc&) {
    header[0] = static_cast<char>(kOutOfMemory);
  } catch (const std::exception& e) {
    header[0] = static_cast<char>(kOtherError);
    payload = e.what();
  } catch (...) {
    header[0] = static_cast<char>(kOtherError);
    payload = "unknown exception";
  }
  const bool ok = write_all(fd, header.data(), header.size()) && write_all(fd, payload.data(), payload.size());
  ::close(fd);
  // _exit: no atexit handlers or static destructors of the parent's libraries (TBB, GDAL) in the child.
  ::_exit(ok ? 0 : 3);
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGABRT: return "SIGABRT";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    default: return "signal " + std::to_string(sig);
  }
}

}  // namespace

std::string printable_excerpt(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= max_chars) return out + "…";
    const auto u = static_cast<unsigned char>(c);
    // Control bytes (and DEL) go; bytes of UTF-8 sequences stay, so "°" and "é" survive.
    out += (u >= 0x20 && u != 0x7f) ? c : '?';
  }
  return out;
}

std::string run_isolated(const std::function<std::string()>& work, const std::string& file, const std::string& what,
                         const IsolationLimits& limits) {
  std::size_t memory = limits.memory_bytes;
  if (memory == 0) {
    const std::size_t budget = limits.budget.memory_bytes(), used = resident_memory_bytes();
    memory = budget > used + (std::size_t(64) << 20) ? budget - used : std::size_t(64) << 20;
  }
  double seconds = limits.seconds;
  if (!(seconds > 0.0)) seconds = std::min(kDefaultIsolatedSeconds, std::max(1.0, limits.budget.seconds_left()));

  int fds[2];
  if (::pipe(fds) != 0) throw Error(ErrorCategory::kInternal, "cannot create a pipe for the " + what + " import");
  std::fflush(nullptr);  // nothing buffered twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(ErrorCategory::kInternal, "cannot fork for the " + what + " import: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], work, memory);
  }
  ::close(fds[1]);

  std::string data;
  bool timed_out = false, over_memory = false;
  // The parent also watches the child's resident memory: the address-space limit cannot be set
  // under the sanitizers, and it does not see memory the child maps outside malloc either.
  const std::string child = std::to_string(pid);
  const std::size_t resident_limit = resident_memory_bytes() + memory;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  char buf[1 << 16];
  while (true) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) {
      timed_out = true;
      break;
    }
    if (process_memory(child).resident_bytes > resident_limit) {
      over_memory = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min(left * 1000.0 + 1.0, 50.0)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child wrote everything or died
    data.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out || over_memory) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  const std::string prefix = file.empty() ? "" : file + ": ";
  if (timed_out)
    throw Error(ErrorCategory::kInput,
                prefix + what + " did not finish reading it within " + std::to_string(static_cast<long>(std::ceil(seconds))) +
                    " s (a malformed file, or raise `max_seconds`)",
                file);
  const auto out_of_memory = [&] {
    const std::string limit = limits.memory_rule.empty() ? "; `max_memory` is " + size_text(double(limits.budget.memory_bytes()))
                                                         : "; " + size_text(double(memory)) + " is " + limits.memory_rule +
                                                               "; raise it with `max_memory`";
    return Error(ErrorCategory::kInput, prefix + "reading it needs more than " + size_text(double(memory)) + " of memory" + limit,
                 file);
  };
  if (over_memory) throw out_of_memory();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || data.size() < 10) {
    // A child at its address-space limit can also die inside an allocator that aborts.
    const std::string how = WIFSIGNALED(status) ? signal_name(WTERMSIG(status)) : "exit " + std::to_string(WEXITSTATUS(status));
    throw Error(ErrorCategory::kInput,
                prefix + what + " crashed on it (" + how + "): the file is malformed or needs more than " +
                    size_text(double(memory)) + " of memory",
                file);
  }
  const auto st = static_cast<Status>(data[0]);
  std::string payload = data.substr(10);
  switch (st) {
    case kOk: return payload;
    case kVantageError: {
      std::int64_t line = 0;
      std::memcpy(&line, &data[2], sizeof line);
      throw Error(static_cast<ErrorCategory>(data[1]), payload, file, static_cast<long>(line));
    }
    case kOutOfMemory: throw out_of_memory();
    default: throw Error(ErrorCategory::kInput, prefix + what + " cannot read it: " + printable_excerpt(payload), file);
  }
}

}  // namespace vantage
