// File output that never leaves half-written results behind (ARCHITECTURE.md:
// "write to a temporary name and rename").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"

namespace asv {

// Writes `content` to `path` through a temporary file in the same folder and a
// rename, so readers see either the old file or the whole new one.
Status WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

// The largest file ReadFile reads by default: 1 GiB. Scenario files and command
// scripts are kilobytes; the largest cloud file (mapping's kMaxCloudPoints, 2e7
// points) is about 0.3 GB binary or 0.6 GB as text.
inline constexpr std::uintmax_t kMaxReadFileBytes = std::uintmax_t{1} << 30;

// Reads a whole file. NotFound / IoError name the path; InvalidInput names it and
// the limit when it holds more than `max_bytes`: a regular file is checked by its
// size before anything is read, anything else (a pipe, a device) while reading,
// so neither /dev/zero nor a huge file is read into memory.
Result<std::string> ReadFile(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxReadFileBytes);

// `text` made safe as one file name: characters other than ASCII letters,
// digits, '-', '_' and '.' become '_', leading dots are dropped (no "..", no
// hidden file), at most 80 characters; "unnamed" when nothing is left. For
// names that come from input files (a scenario's `name`), never a path.
std::string SafeFileName(std::string_view text);

// An output folder built under a temporary sibling name and moved into place by
// Commit(). If the object is destroyed before Commit() (an error path), the
// temporary folder is removed, and so is every parent folder Create made for it,
// so a failed command leaves nothing behind. While it exists its temporary
// folder is registered with the interrupt handler (asv/core/interrupt.h), which
// removes it on SIGINT / SIGTERM.
//
// What Create refuses (InvalidInput naming `final_path`), so that a user's data
// is never lost:
// - an existing file or non-empty folder at `final_path`, unless
//   `replace_existing` (a command's --force); an existing empty folder is used;
// - the working folder or any folder that contains it (`--out .`, `--out ..`),
//   and the filesystem root, even with `replace_existing`;
// - a `final_path` that is one of `inputs` or contains one of them (the command
//   would replace its own input), even with `replace_existing`.
// Paths are compared after resolving symbolic links of their existing parts.
class StagedDirectory {
 public:
  // Creates the temporary folder (and the missing parents); IoError when the
  // parent is not writable.
  static Result<StagedDirectory> Create(const std::filesystem::path& final_path, bool replace_existing = false,
                                        const std::vector<std::filesystem::path>& inputs = {});

  StagedDirectory(StagedDirectory&& other) noexcept;
  StagedDirectory& operator=(StagedDirectory&&) = delete;
  StagedDirectory(const StagedDirectory&) = delete;
  ~StagedDirectory();

  // Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  Status Commit();

 private:
  StagedDirectory(std::filesystem::path staging, std::filesystem::path final_path,
                  std::filesystem::path created_root)
      : staging_(std::move(staging)), final_(std::move(final_path)), created_root_(std::move(created_root)) {}
  void RemoveStaging();
  std::filesystem::path staging_;
  std::filesystem::path final_;
  std::filesystem::path created_root_;  // the outermost parent Create made (empty: none)
  bool committed_ = false;
};

}  // namespace asv
