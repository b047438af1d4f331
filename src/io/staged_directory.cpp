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
#include <iterator>
#include <set>
#include <system_error>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

// Called after each rename of a commit (0 before the first); defined only by the tests.
extern "C" void vantage_test_commit_hook(std::size_t renamed) __attribute__((weak));

namespace vantage::io {
namespace fs = std::filesystem;

namespace {
constexpr const char* kManifest = ".vantage-files";

// The tests' crash and pause points inside a commit. The shipped library and CLI define no hook:
// this weak reference stays null unless the test binary links tests/support/commit_hook.cpp or a
// CLI test preloads it (libvantage_test_hooks.so, tests/cli/commit_cli_test.cpp).
void commit_hook(std::size_t renamed) {
  if (vantage_test_commit_hook) vantage_test_commit_hook(renamed);
}

// What a commit does, written down before it starts. On disk: a header line, then NUL-terminated
// fields (paths hold any byte but NUL): 'O' out, 'M' staged final backup, 'R' name backup, 'K'
// name, 'E'. A backup is where the file a move replaces (or a removal takes away) is set aside
// until the whole set is in place, so that a commit that cannot finish puts the previous set back.
struct Journal {
  struct Move {
    std::string staged, final_path, backup;  // absolute; backup empty in a version-1 journal
  };
  struct Removal {
    std::string name, backup;  // the previous run's name this run did not write; its backup
  };
  std::string out;
  std::vector<Move> moves;
  std::vector<Removal> remove;
  std::vector<std::string> manifest;  // this run's names
};
constexpr const char* kJournalHeader = "vantage commit journal 2\n";
constexpr const char* kJournalHeaderV1 = "vantage commit journal 1\n";  // no backups: finished forward only

std::string to_bytes(const Journal& j) {
  std::string b = kJournalHeader;
  const auto field = [&](const std::string& v) { b += v, b += '\0'; };
  field("O" + j.out);
  for (const auto& m : j.moves) field("M" + m.staged), field(m.final_path), field(m.backup);
  for (const auto& r : j.remove) field("R" + r.name), field(r.backup);
  for (const auto& n : j.manifest) field("K" + n);
  field("E");
  return b;
}

// False for anything but a complete journal.
bool parse(const std::string& b, Journal& j) {
  const std::string header = kJournalHeader, header_v1 = kJournalHeaderV1;
  const bool v1 = b.compare(0, header_v1.size(), header_v1) == 0;
  if (!v1 && b.compare(0, header.size(), header) != 0) return false;
  std::size_t at = header.size();
  const auto next = [&](std::string& v) {
    const std::size_t end = b.find('\0', at);
    if (end == std::string::npos) return false;
    v = b.substr(at, end - at);
    at = end + 1;
    return true;
  };
  std::string f, to, backup;
  while (next(f)) {
    if (f.empty()) return false;
    const char tag = f[0];
    f.erase(0, 1);
    if (tag == 'E') return !j.out.empty() && at == b.size();
    if (tag == 'O') j.out = f;
    else if (tag == 'M' && next(to) && (v1 || next(backup))) j.moves.push_back({f, to, v1 ? std::string() : backup});
    else if (tag == 'R' && (v1 || next(backup))) j.remove.push_back({f, v1 ? std::string() : backup});
    else if (tag == 'K') j.manifest.push_back(f);
    else return false;
  }
  return false;
}

// Where the file at `path` is set aside during a commit: a hidden name beside it (same folder,
// so the same file system and a rename that cannot fail for want of space).
std::string backup_name(const std::string& path) {
  const fs::path p(path);
  std::string hidden = ".";  // appended, not chained: see the staging name below
  hidden += p.filename().string();
  hidden += ".vantage-prev-";
  hidden += std::to_string(::getpid());
  return (p.parent_path() / hidden).string();
}

// A file a commit may set aside and put back: a regular file or a link, never a directory (a
// directory in the way of a result is the user's, and blocks the commit instead).
bool replaceable(const std::string& path) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(path, ec);
  return !ec && (fs::is_regular_file(s) || fs::is_symlink(s));
}

bool present(const std::string& path) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(path, ec));
}

// A step of a commit that could not be carried out: the path that blocked it and why.
struct Blocked {
  std::string path, why;
};

// Puts the previous set back after a commit that could not finish: every new file this run put
// in place removed, every file set aside renamed back. Returns the paths it could not restore.
std::vector<std::string> roll_back(const Journal& j) {
  std::vector<std::string> failed;
  const fs::path out = j.out;
  std::error_code ec;
  for (auto r = j.remove.rbegin(); r != j.remove.rend(); ++r)
    if (!r->backup.empty() && present(r->backup)) {
      fs::rename(r->backup, out / r->name, ec);
      if (ec) failed.push_back((out / r->name).string());
    }
  for (auto m = j.moves.rbegin(); m != j.moves.rend(); ++m) {
    if (m->backup.empty()) continue;
    if (present(m->backup)) {
      fs::rename(m->backup, m->final_path, ec);  // over this run's file, when it got there
      if (ec) failed.push_back(m->final_path);
    } else if (!present(m->staged) && replaceable(m->final_path)) {
      fs::remove(m->final_path, ec);  // this run's file where the previous set had none
      if (ec) failed.push_back(m->final_path);
    }
  }
  return failed;
}

// Carries out a journal: every staged file still there renamed into place (what it replaces set
// aside first), the previous run's leftovers set aside, the manifest written; then the set-aside
// files and the journal removed. Each step can be repeated, so a run killed half-way is finished
// by the next one. Throws Blocked, with nothing removed yet, when a step cannot be carried out.
void roll_forward(const Journal& j) {
  const fs::path out = j.out;
  try {
    ensure_directory(out.string());
  } catch (const Error& e) {
    throw Blocked{out.string(), e.what()};
  }
  std::size_t renamed = 0;
  for (const auto& m : j.moves) {
    commit_hook(renamed);
    std::error_code ec;
    if (!present(m.staged)) continue;  // moved before the crash
    const fs::path parent = fs::path(m.final_path).parent_path();
    try {
      if (!parent.empty()) ensure_directory(parent.string());
    } catch (const Error& e) {
      throw Blocked{parent.string(), e.what()};
    }
    if (!m.backup.empty() && replaceable(m.final_path) && !present(m.backup)) {
      fs::rename(m.final_path, m.backup, ec);
      if (ec) throw Blocked{m.final_path, "cannot set the previous file aside: " + ec.message()};
    }
    fs::rename(m.staged, m.final_path, ec);
    if (ec == std::errc::cross_device_link) {
      // Across file systems (--out-plan elsewhere) a rename fails: copy, then rename in place.
      // (A named copy: clang 14 cannot capture a structured binding.)
      const std::string& from = m.staged;
      try {
        write_path_atomically(m.final_path, [&](const std::string& tmp) { fs::copy_file(from, tmp); });
      } catch (const std::exception& e) {
        throw Blocked{m.final_path, e.what()};
      }
      fs::remove(m.staged, ec);
    } else if (ec) {
      std::error_code dir_ec;
      throw Blocked{m.final_path, fs::is_directory(m.final_path, dir_ec) ? "a directory is in the way" : ec.message()};
    }
    ++renamed;
  }
  commit_hook(renamed);
  for (const auto& r : j.remove) {
    const std::string path = (out / r.name).string();
    std::error_code ec;
    if (r.backup.empty()) {
      fs::remove(path, ec);
    } else if (replaceable(path) && !present(r.backup)) {
      fs::rename(path, r.backup, ec);
      if (ec) throw Blocked{path, "cannot set the previous run's file aside: " + ec.message()};
    }
  }
  try {
    write_file_atomically((out / kManifest).string(), [&](std::ostream& o) {
      for (const auto& n : j.manifest) o << n << '\n';
    });
  } catch (const Error& e) {
    throw Blocked{(out / kManifest).string(), e.what()};
  }
}

// The set is whole: what was set aside goes, then the journal.
void finish(const std::string& journal_path, const Journal& j) {
  std::error_code ec;
  for (const auto& m : j.moves)
    if (!m.backup.empty()) fs::remove(m.backup, ec);
  for (const auto& r : j.remove)
    if (!r.backup.empty()) fs::remove(r.backup, ec);
  fs::remove(journal_path, ec);
}

// Carries out `j` to the end, or, when a step is refused (a directory in the way of a result, a
// folder that cannot be written), puts the previous set back and removes the journal, so that no
// later run finds anything to repair; then throws kIo naming the path that blocked the commit.
void apply_journal(const std::string& journal_path, const Journal& j, const std::string& out_option) {
  try {
    roll_forward(j);
  } catch (const Blocked& b) {
    const std::vector<std::string> stuck = roll_back(j);
    std::string what = "`out` " + out_option + ": cannot put " + b.path + " in place (" + b.why + "); ";
    const bool kept_copies = std::all_of(j.moves.begin(), j.moves.end(), [](const auto& m) { return !m.backup.empty(); });
    if (stuck.empty()) {
      std::error_code ec;
      fs::remove(journal_path, ec);
      what += kept_copies ? "the previous set of files was restored and nothing was changed"
                          : "the commit was given up (a journal of an earlier vantage keeps no copies to restore)";
    } else {
      // The journal stays, so the next run tries again to finish or restore.
      what += "and could not restore " + stuck.front() +
              (stuck.size() > 1 ? " and " + std::to_string(stuck.size() - 1) + " more" : "");
    }
    throw Error(ErrorCategory::kIo, what, b.path);
  }
  finish(journal_path, j);
}

// A commit that a killed run left half done: finished now, before this run changes anything; when
// it cannot be finished, the set before it is put back, and this run goes on from there.
void recover(const std::string& journal_path, const std::string& out) {
  std::error_code ec;
  if (!fs::exists(journal_path, ec)) return;
  std::ifstream in(journal_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Journal j;
  // Written atomically, so never truncated: anything else is not ours. Leave it for the user.
  if (!parse(bytes, j))
    throw Error(ErrorCategory::kIo,
                "`out` " + out + ": " + journal_path + " is not a vantage commit journal; remove it and run again", out);
  try {
    apply_journal(journal_path, j, out);
  } catch (const Error& e) {
    // Rolled back, the journal gone: the folder holds the set before the interrupted run, and
    // this run's own commit will say what is in the way if it still is.
    if (!fs::exists(journal_path, ec)) return;
    throw Error(ErrorCategory::kIo, "cannot finish the interrupted commit of an earlier run: " + std::string(e.what()), out);
  }
}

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
                  "`out` " + out + " is in use by another vantage run" + (n > 0 ? " (pid " + std::string(buf) + ")" : "") +
                      "; wait for it to finish or choose another `out`",
                  out);
    }
    struct stat a {
    }, b{};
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
  if (out_.empty()) throw_usage_error("`out` is empty");
  if (fs::exists(out_) && !fs::is_directory(out_)) throw_usage_error("`out` " + out_ + " exists and is not a directory");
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
  std::string journal_name = ".";  // appended, not chained: see the staging name above
  journal_name += name.string();
  journal_name += ".commit";
  journal_ = (parent / journal_name).string();
  try {
    recover(journal_, out_);
  } catch (...) {
    ::unlink(lock_.c_str());
    ::close(lock_fd_);
    std::error_code ec;
    for (const auto& dir : created_) fs::remove(dir, ec);
    throw;
  }
  // Holding the lock, no other run writes here: staging folders and temporaries whose pid is not
  // alive are what a killed run left (they can be hundreds of MB).
  std::error_code ec;
  const std::string prefix = hidden.substr(0, hidden.size() - std::to_string(::getpid()).size());
  // write_file_atomically's temporary of `.<name>.commit` is `..<name>.tmp<pid>_<n>.commit`.
  std::string journal_tmp = ".";  // appended, not chained: see the staging name above
  journal_tmp += journal_name.substr(0, journal_name.size() - 7);
  journal_tmp += ".tmp";
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(prefix, 0) == 0 && !alive(pid_in(n, prefix))) fs::remove_all(it->path(), ec);
    // The journal's own temporary (write_file_atomically of `.<name>.commit`).
    if (n.rfind(journal_tmp, 0) == 0 && !alive(pid_in(n, ".tmp"))) fs::remove(it->path(), ec);
  }
  ec.clear();
  if (fs::is_directory(out_, ec))
    for (fs::directory_iterator it(out_, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string n = it->path().filename().string();
      if (!n.empty() && n[0] == '.' && n.find(".tmp") != std::string::npos && !alive(pid_in(n, ".tmp")))
        fs::remove(it->path(), ec);
      // A file a dead run's commit set aside, once its journal is dealt with (recover above).
      if (!n.empty() && n[0] == '.' && n.find(".vantage-prev-") != std::string::npos && !alive(pid_in(n, ".vantage-prev-")))
        fs::remove(it->path(), ec);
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
  // A commit that failed half-way keeps its staged files: the next run finishes it from the journal.
  if (!fs::exists(journal_, ec)) fs::remove_all(stage_, ec);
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
  const std::string staged = (fs::path(stage_) / (std::to_string(files_.size()) + "_" + f.filename().string())).string();
  files_.emplace_back(staged, final_path);
  return staged;
}

void StagedDirectory::commit() {
  ensure_directory(out_);
  // The whole commit is written down first (a journal beside the lock), then carried out: a run
  // killed between two renames leaves the journal, and the next run on this --out finishes the
  // renames before it starts, so the folder never stays a mix of two runs' files.
  Journal j;
  j.out = fs::absolute(out_).lexically_normal().string();
  std::error_code ec;
  std::set<std::string> staged_finals, written;
  for (const auto& [staged, final_path] : files_)
    if (fs::exists(staged, ec)) {  // optional outputs the command did not write are skipped
      const std::string final_abs = fs::absolute(final_path).lexically_normal().string();
      j.moves.push_back({fs::absolute(staged).string(), final_abs, backup_name(final_abs)});
      staged_finals.insert(final_path);
    }
  // One run's set: what the previous run here wrote and this one did not goes (a stale
  // samples.csv beside a new coverage.json would describe another run).
  for (const auto& n : names_)
    if (staged_finals.count((fs::path(out_) / n).string())) written.insert(n);
  {
    std::ifstream previous(fs::path(out_) / kManifest);
    for (std::string n; std::getline(previous, n);)
      if (!n.empty() && n.find('/') == std::string::npos && n[0] != '.' && written.count(n) == 0)
        j.remove.push_back({n, backup_name((fs::path(j.out) / n).string())});
  }
  j.manifest.assign(written.begin(), written.end());
  const std::string bytes = to_bytes(j);
  write_file_atomically(journal_, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
  apply_journal(journal_, j, out_);
  files_.clear();
  committed_ = true;
}

}  // namespace vantage::io
