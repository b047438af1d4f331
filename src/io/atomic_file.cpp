#include "vantage/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "vantage/core/error.hpp"

namespace vantage::io {
namespace fs = std::filesystem;

namespace {
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const std::string tmp =
      "." + stem + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + p.extension().string();
  return (p.parent_path() / tmp).string();
}

void commit(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw_io_error(path, "cannot rename temporary file into place");
  }
}
}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  write_path_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw_io_error(path, "cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw_io_error(path, "write failed (disk full?)");
  });
}

void write_path_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_name(path);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throw_io_error(path, "writer produced no file");
  commit(tmp, path);
}

void check_writable_file_path(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw_io_error(path, option + " names a directory; give a file name");
  fs::path folder = fs::path(path).parent_path();
  while (!folder.empty() && !fs::exists(folder, ec) && folder != folder.parent_path()) folder = folder.parent_path();
  if (folder.empty()) folder = ".";  // the missing folders are created under the working directory
  if (fs::exists(folder, ec) && (!fs::is_directory(folder, ec) || ::access(folder.c_str(), W_OK | X_OK) != 0))
    throw_io_error(path, option + " cannot be written: " + folder.string() + " is not a writable directory");
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  if (dir.empty() || fs::is_directory(dir, ec)) return;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw_io_error(dir, "cannot create directory: " + ec.message());
}

}  // namespace vantage::io
