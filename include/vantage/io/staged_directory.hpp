#pragma once
/// A command's output set, written as a whole or not at all: every file goes to a private
/// staging folder beside the output directory and is renamed into place by commit(), so that a
/// failed run leaves nothing under the final names (nor a new empty output directory).
#include <string>
#include <utility>
#include <vector>

namespace vantage::io {

class StagedDirectory {
 public:
  /// `out` must be a directory or not exist (usage error naming it otherwise). Takes the lock
  /// `.<name>.lock` next to it (flock: a second run on the same --out fails at once with a line
  /// naming the first run's pid), finishes a commit a killed run left half done (its journal,
  /// see commit()) or, when it cannot be finished, puts back the set before it (kIo only when neither can), removes the staging
  /// folders, set-aside files and hidden temporaries that dead runs left, and creates the staging folder `.<name>.staging-<pid>`
  /// (kIo error when that fails).
  explicit StagedDirectory(std::string out);
  /// Removes the staging folder and whatever was not committed (and, without a commit, the
  /// folders above the output directory that the constructor had to create).
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Where to write result `name` (a file name) now; it ends up as out/name. The staged file
  /// has that name too, in staged_out().
  std::string path(const std::string& name);
  /// Where to write a file whose final place is `final_path` (anywhere, e.g. --out-plan). A file
  /// of the output directory itself is staged under its own name in staged_out() (the first
  /// one of a name; a second one of the same final path gets a numbered name beside it).
  std::string path_for(const std::string& final_path);
  /// The staging copy of the output directory: the run's files of out/ under their final names,
  /// so that what reads the folder (the command's report.html) can read the set before commit().
  const std::string& staged_out() const { return mirror_; }
  /// Creates the output directory when missing and renames every staged file into place, in
  /// the order they were asked for; then removes the files the previous run in this directory
  /// wrote (its manifest `.vantage-files`) that this run did not, so the directory holds one
  /// run's set. All of it is first written to a journal `.<name>.commit` beside the lock, so a
  /// run killed half-way through is finished by the next run on this directory (the
  /// constructor), which then sees one run's complete set. Each file replaced or removed is first set aside
  /// (`.<file>.vantage-prev-<pid>`) until the set is whole; a commit that cannot complete (a rename refused) puts the previous
  /// set back, removes its journal and throws kIo naming the path that blocked it.
  void commit();
  /// The output directory.
  const std::string& out() const { return out_; }

 private:
  std::string out_;
  std::string stage_;
  std::string mirror_;                                      // stage_/<name of out>: the output directory as it will be
  std::string out_abs_;                                     // out_, absolute and normalised, to tell its files from others
  std::vector<std::pair<std::string, std::string>> files_;  // staged path, final path
  std::vector<std::string> created_;                        // missing parents, deepest first
  bool committed_ = false;
  std::vector<std::string> names_;  // result names asked for through path()
  std::string lock_;                // the lock file
  std::string journal_;             // the commit journal, beside the lock
  int lock_fd_ = -1;
};

}  // namespace vantage::io
