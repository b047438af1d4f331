#include "vantage/io/staged_directory.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::io {
namespace fs = std::filesystem;

namespace {
constexpr const char* kManifest = ".vantage-files";

// The pid a staging folder or temporary name ends with (".x.staging-123", ".x.tmp123_4.png"), or 0.
long pid_in(const std::string& name, const std::string& marker) {
  const auto at = name.find(marker);
  if (at == std::string::npos) return 0;
  std::size_t k = at + marker.size();
  long pid = 0;
  while (k < name.size() && name[k] >= '0' && name[k] <= '9' && pid < 1'000'000'000) pid = pid * 10 + (name[k++] - '0');
  return pid;
}

bool alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// Takes an exclusive flock on `path`, created when missing; the file is re-checked after locking
// because an unlocking run unlinks it (a lock on an unlinked file would lock nothing).
int take_lock(const std::string& path, const std::string& out) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw_io_error(out, "cannot create the lock file " + path);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      throw Error(ErrorCategory::kIo,
                  "--out " + out + " is in use by another vantage run" + (n > 0 ? " (pid " + std::string(buf) + ")" : "") +
                      "; wait for it to finish or choose another --out",
                  out);
    }
    struct stat a {}, b {};
    if (::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        // The pid is only for the message of a second run.
      }
      return fd;
    }
    ::close(fd);
  }
  throw_io_error(out, "cannot take the lock file " + path);
}
}  // namespace

StagedDirectory::StagedDirectory(std::string out) : out_(std::move(out)) {
  if (out_.empty()) throw_usage_error("--out is empty");
  if (fs::exists(out_) && !fs::is_directory(out_)) throw_usage_error("--out " + out_ + " exists and is not a directory");
  const fs::path abs = fs::absolute(out_).lexically_normal();
  const fs::path name = abs.filename().empty() ? abs.parent_path().filename() : abs.filename();
  const fs::path parent = abs.filename().empty() ? abs.parent_path().parent_path() : abs.parent_path();
  // (Appending, not `"." + s + …`: GCC 12 warns falsely on that chain under -O2 -Wrestrict.)
  std::string hidden = ".";
  hidden += name.string();
  hidden += ".staging-";
  hidden += std::to_string(::getpid());
  stage_ = (parent / hidden).string();
  // Folders above --out that do not exist yet are made for the staging folder; a run that
  // fails removes them again (when empty), so it leaves nothing at all.
  for (fs::path p = parent; !p.empty() && !fs::exists(p); p = p.parent_path()) created_.push_back(p.string());
  ensure_directory(parent.string());
  std::string lock_name = ".";  // appended, not chained: see the staging name above
  lock_name += name.string();
  lock_name += ".lock";
  lock_ = (parent / lock_name).string();
  try {
    lock_fd_ = take_lock(lock_, out_);
  } catch (...) {
    std::error_code ec;
    for (const auto& dir : created_) fs::remove(dir, ec);
    throw;
  }
  // Holding the lock, no other run writes here: staging folders and temporaries whose pid is not
  // alive are what a killed run left (they can be hundreds of MB).
  std::error_code ec;
  const std::string prefix = hidden.substr(0, hidden.size() - std::to_string(::getpid()).size());
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(prefix, 0) == 0 && !alive(pid_in(n, prefix))) fs::remove_all(it->path(), ec);
  }
  ec.clear();
  if (fs::is_directory(out_, ec))
    for (fs::directory_iterator it(out_, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string n = it->path().filename().string();
      if (!n.empty() && n[0] == '.' && n.find(".tmp") != std::string::npos && !alive(pid_in(n, ".tmp"))) fs::remove(it->path(), ec);
    }
  fs::remove_all(stage_, ec);
  ensure_directory(stage_);
  // Named as the output directory, so that a page written over it names the folder as the
  // committed one would be named.
  mirror_ = (fs::path(stage_) / name).string();
  out_abs_ = (parent / name).string();
  ensure_directory(mirror_);
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  fs::remove_all(stage_, ec);
  // Unlinked while still held, so that a run waiting on it re-checks and takes a fresh file.
  ::unlink(lock_.c_str());
  ::close(lock_fd_);
  if (!committed_)
    for (const auto& dir : created_) fs::remove(dir, ec);  // deepest first; only when empty
}

std::string StagedDirectory::path(const std::string& name) {
  names_.push_back(name);
  return path_for((fs::path(out_) / name).string());
}

std::string StagedDirectory::path_for(const std::string& final_path) {
  // A numbered name keeps two outputs with one file name (out/x.plan and --out-plan x.plan) apart
  // and keeps the extension that format-by-extension writers look at.
  const fs::path f(final_path);
  const fs::path abs = fs::absolute(f).lexically_normal();
  if (abs.parent_path() == fs::path(out_abs_) && !abs.filename().empty()) {
    const std::string mirrored = (fs::path(mirror_) / abs.filename()).string();
    const bool taken = std::any_of(files_.begin(), files_.end(), [&](const auto& e) { return e.first == mirrored; });
    if (!taken) {
      files_.emplace_back(mirrored, final_path);
      return mirrored;
    }
  }
  const std::string staged =
      (fs::path(stage_) / (std::to_string(files_.size()) + "_" + f.filename().string())).string();
  files_.emplace_back(staged, final_path);
  return staged;
}

void StagedDirectory::commit() {
  ensure_directory(out_);
  for (const auto& [staged, final_path] : files_) {
    if (!fs::exists(staged)) continue;  // an optional output the command did not write
    const fs::path parent = fs::path(final_path).parent_path();
    if (!parent.empty()) ensure_directory(parent.string());
    std::error_code ec;
    fs::rename(staged, final_path, ec);
    if (ec) {
      // Across file systems (--out-plan elsewhere) a rename fails: copy, then rename in place.
      // (A named copy: clang 14 cannot capture a structured binding.)
      const std::string& from = staged;
      write_path_atomically(final_path, [&](const std::string& tmp) { fs::copy_file(from, tmp); });
    }
  }
  // One run's set: what the previous run here wrote and this one did not goes (a stale
  // samples.csv beside a new coverage.json would describe another run).
  const fs::path manifest = fs::path(out_) / kManifest;
  std::set<std::string> written;
  for (const auto& n : names_)
    if (fs::exists(fs::path(out_) / n)) written.insert(n);
  {
    std::ifstream previous(manifest);
    std::error_code ec;
    for (std::string n; std::getline(previous, n);)
      if (!n.empty() && n.find('/') == std::string::npos && n[0] != '.' && written.count(n) == 0) fs::remove(fs::path(out_) / n, ec);
  }
  write_file_atomically(manifest.string(), [&](std::ostream& o) {
    for (const auto& n : written) o << n << '\n';
  });
  files_.clear();
  committed_ = true;
}

}  // namespace vantage::io
