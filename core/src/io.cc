#include "asv/core/io.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "asv/core/interrupt.h"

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

Result<std::string> ReadFile(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return Status::NotFound(fmt::format("{}: no such file", path.string()));
  if (fs::is_directory(st)) return Status::InvalidInput(fmt::format("{}: is a folder, not a file", path.string()));
  std::string out;
  if (fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) {
      return Status::InvalidInput(
          fmt::format("{}: {} bytes, over the limit of {} bytes for one input file", path.string(), size, max_bytes));
    }
    if (!ec) out.reserve(static_cast<std::size_t>(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError(fmt::format("{}: cannot open for reading", path.string()));
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    if (out.size() + n > max_bytes) {
      return Status::InvalidInput(
          fmt::format("{}: over the limit of {} bytes for one input file", path.string(), max_bytes));
    }
    out.append(buffer, n);
  }
  if (in.bad()) return Status::IoError(fmt::format("{}: read failed", path.string()));
  return out;
}

std::string SafeFileName(std::string_view text) {
  constexpr std::size_t kMaxLength = 80;
  std::string out;
  for (char c : text) {
    if (out.size() >= kMaxLength) break;
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    if (out.empty() && c == '.') continue;
    out += ok ? c : '_';
  }
  return out.empty() ? "unnamed" : out;
}

namespace {

// The absolute, normal path with the symbolic links of its existing part
// resolved; with `keep_last`, the last component is kept as it is (a symbolic
// link there is the output itself, not its target).
fs::path Resolved(const fs::path& p, bool keep_last = false) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec).lexically_normal();
  if (!abs.empty() && abs.filename().empty()) abs = abs.parent_path();
  if (keep_last && abs.has_parent_path() && abs != abs.root_path()) {
    const fs::path parent = fs::weakly_canonical(abs.parent_path(), ec);
    return ec ? abs : parent / abs.filename();
  }
  fs::path r = fs::weakly_canonical(abs, ec);
  return ec ? abs : r;
}

// True when `inner` is `outer` or lies inside it (both resolved).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end();
}

Status CheckOutputPath(const fs::path& final_path, const fs::path& abs, bool replace_existing,
                       const std::vector<fs::path>& inputs) {
  const std::string name = final_path.string();
  std::error_code ec;
  const fs::path cwd = Resolved(fs::current_path(ec));
  if (abs == abs.root_path() || (!ec && IsWithin(cwd, abs))) {
    return Status::InvalidInput(fmt::format(
        "{}: output folder is the working folder, contains it or is the root; choose a new folder", name));
  }
  for (const fs::path& in : inputs) {
    if (in.empty()) continue;
    if (IsWithin(Resolved(in), abs) || IsWithin(Resolved(in, /*keep_last=*/true), abs)) {
      return Status::InvalidInput(
          fmt::format("{}: output folder would replace the input {}; choose another folder", name, in.string()));
    }
  }
  const fs::file_status st = fs::symlink_status(abs, ec);
  if (ec || st.type() == fs::file_type::not_found || replace_existing) return Status::Ok();
  if (st.type() == fs::file_type::directory && fs::is_empty(abs, ec) && !ec) return Status::Ok();
  return Status::InvalidInput(fmt::format("{}: output {} exists; pass --force to replace it", name,
                                          st.type() == fs::file_type::directory ? "folder" : "path"));
}

}  // namespace

Result<StagedDirectory> StagedDirectory::Create(const fs::path& final_path, bool replace_existing,
                                                const std::vector<fs::path>& inputs) {
  if (final_path.empty()) return Status::InvalidInput("output folder: empty path");
  const fs::path abs = Resolved(final_path, /*keep_last=*/true);
  ASV_RETURN_IF_ERROR(CheckOutputPath(final_path, abs, replace_existing, inputs));
  const fs::path staging = abs.parent_path() / ("." + abs.filename().string() + UniqueSuffix());
  // The outermost missing parent: removed again when the command fails.
  fs::path created_root;
  std::error_code ec;
  for (fs::path p = abs.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_root = p;
    if (p == p.parent_path()) break;
  }
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec || access(staging.c_str(), W_OK) != 0) {
    const std::string why = ec ? ec.message() : "not writable";
    fs::remove_all(staging, ec);
    RemoveCreatedParents(staging.parent_path(), created_root);
    return Status::IoError(fmt::format("{}: output folder cannot be created: {}", final_path.string(), why));
  }
  RegisterStagingFolder(staging, created_root);
  return StagedDirectory(staging, abs, created_root);
}

StagedDirectory::StagedDirectory(StagedDirectory&& o) noexcept
    : staging_(std::move(o.staging_)),
      final_(std::move(o.final_)),
      created_root_(std::move(o.created_root_)),
      committed_(o.committed_) {
  o.committed_ = true;  // the moved-from object owns nothing
}

void StagedDirectory::RemoveStaging() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  RemoveCreatedParents(staging_.parent_path(), created_root_);
  UnregisterStagingFolder(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) RemoveStaging();
}

Status StagedDirectory::Commit() {
  std::error_code status_ec, ec;
  if (fs::exists(fs::symlink_status(final_, status_ec))) fs::remove_all(final_, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot replace: {}", final_.string(), ec.message()));
  fs::rename(staging_, final_, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot move output into place: {}", final_.string(), ec.message()));
  committed_ = true;
  UnregisterStagingFolder(staging_);
  return Status::Ok();
}

}  // namespace asv
