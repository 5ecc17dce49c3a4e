// File output that never leaves half-written results behind (ARCHITECTURE.md:
// "write to a temporary name and rename").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "asv/core/status.h"

namespace asv {

// Writes `content` to `path` through a temporary file in the same folder and a
// rename, so readers see either the old file or the whole new one.
Status WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

// Reads a whole file; NotFound / IoError name the path.
Result<std::string> ReadFile(const std::filesystem::path& path);

// An output folder built under a temporary sibling name and moved into place by
// Commit(). If the object is destroyed before Commit() (an error path), the
// temporary folder is removed, so a failed command leaves nothing behind.
// A folder (or file) that already exists at the final path is replaced on
// Commit() only when Create was given `replace_existing` (a command's --force);
// otherwise Create refuses it, so a user's earlier results are never lost.
class StagedDirectory {
 public:
  // Creates the temporary folder; fails with InvalidInput naming `final_path`
  // when something exists there and `replace_existing` is false, with IoError
  // when the parent is not writable.
  static Result<StagedDirectory> Create(const std::filesystem::path& final_path, bool replace_existing = false);

  StagedDirectory(StagedDirectory&& other) noexcept;
  StagedDirectory& operator=(StagedDirectory&&) = delete;
  StagedDirectory(const StagedDirectory&) = delete;
  ~StagedDirectory();

  // Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  Status Commit();

 private:
  StagedDirectory(std::filesystem::path staging, std::filesystem::path final_path)
      : staging_(std::move(staging)), final_(std::move(final_path)) {}
  std::filesystem::path staging_;
  std::filesystem::path final_;
  bool committed_ = false;
};

}  // namespace asv
