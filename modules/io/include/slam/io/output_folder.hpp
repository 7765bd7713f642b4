#pragma once
#include <cstddef>
#include <string>

namespace slam::io {

/// The folder a run writes its outputs into, with all-or-nothing replacement.
/// Construction checks the folder before any work is done (created if
/// absent, writable) and removes what killed runs left there. The run writes
/// into staging(), a hidden folder inside it; commit() then moves every
/// staged file into the folder and removes the files of the previous run that
/// this run did not write (listed in the ".slam_outputs" manifest each commit
/// leaves), so the folder holds one run's outputs, never a mix. Destroyed
/// without commit() (an error, a stop while loading), the staging folder is
/// removed and the previous outputs stay as they were. Files the manifest
/// does not list (the user's own) are never touched.
class OutputFolder {
 public:
  /// Throws InputError "<dir>: ..." when the folder cannot be created or written.
  explicit OutputFolder(std::string dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  /// Where this run writes: "<dir>/.staging.<pid>".
  const std::string& staging() const { return staging_; }
  /// Staging folders and temporaries of killed runs removed at construction.
  std::size_t stale_removed() const { return stale_; }
  /// Moves the staged outputs into dir() as the current set (see above).
  void commit();

 private:
  std::string dir_, staging_;
  std::size_t stale_ = 0;
  bool committed_ = false;
};

}  // namespace slam::io
