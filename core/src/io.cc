#include "asv/core/io.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

namespace asv {

namespace fs = std::filesystem;

namespace {
std::string UniqueSuffix() { return fmt::format(".tmp-{}", static_cast<long>(::getpid())); }
}  // namespace

Status WriteFileAtomic(const fs::path& path, std::string_view content) {
  const fs::path tmp = path.string() + UniqueSuffix();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::IoError(fmt::format("{}: cannot open for writing", path.string()));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      return Status::IoError(fmt::format("{}: write failed", path.string()));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::IoError(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
  return Status::Ok();
}

Result<std::string> ReadFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::NotFound(fmt::format("{}: no such file", path.string()));
  if (fs::is_directory(path, ec)) return Status::InvalidInput(fmt::format("{}: is a folder, not a file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError(fmt::format("{}: cannot open for reading", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result<StagedDirectory> StagedDirectory::Create(const fs::path& final_path, bool replace_existing) {
  fs::path abs = fs::absolute(final_path).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();
  std::error_code exists_ec;
  if (!replace_existing && fs::symlink_status(abs, exists_ec).type() != fs::file_type::not_found && !exists_ec) {
    return Status::InvalidInput(
        fmt::format("{}: output folder exists; pass --force to replace it", final_path.string()));
  }
  const fs::path staging = abs.parent_path() / ("." + abs.filename().string() + UniqueSuffix());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec || access(staging.c_str(), W_OK) != 0) {
    fs::remove_all(staging, ec);
    return Status::IoError(fmt::format("{}: output folder cannot be created: {}", final_path.string(),
                                       ec ? ec.message() : "not writable"));
  }
  return StagedDirectory(staging, abs);
}

StagedDirectory::StagedDirectory(StagedDirectory&& o) noexcept
    : staging_(std::move(o.staging_)), final_(std::move(o.final_)), committed_(o.committed_) {
  o.committed_ = true;  // the moved-from object owns nothing
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

Status StagedDirectory::Commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) fs::remove_all(final_, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot replace: {}", final_.string(), ec.message()));
  fs::rename(staging_, final_, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot move output into place: {}", final_.string(), ec.message()));
  committed_ = true;
  return Status::Ok();
}

}  // namespace asv
