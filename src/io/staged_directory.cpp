#include "vantage/io/staged_directory.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::io {
namespace fs = std::filesystem;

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
  std::error_code ec;
  fs::remove_all(stage_, ec);
  ensure_directory(stage_);
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  fs::remove_all(stage_, ec);
  if (!committed_)
    for (const auto& dir : created_) fs::remove(dir, ec);  // deepest first; only when empty
}

std::string StagedDirectory::path(const std::string& name) { return path_for((fs::path(out_) / name).string()); }

std::string StagedDirectory::path_for(const std::string& final_path) {
  // A numbered name keeps two outputs with one file name (out/x.plan and --out-plan x.plan) apart
  // and keeps the extension that format-by-extension writers look at.
  const fs::path f(final_path);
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
      write_path_atomically(final_path, [&](const std::string& tmp) { fs::copy_file(staged, tmp); });
    }
  }
  files_.clear();
  committed_ = true;
}

}  // namespace vantage::io
