// Point-cloud files for `asv map build` (see map_io.h, ReadCloudFile): PCD,
// OctoMap scan graphs and x y z text, every size checked before allocating.
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "asv/core/io.h"
#include "asv/mapping/map_io.h"

namespace asv::mapping {

namespace {

std::string PathName(const std::filesystem::path& p) { return p.string(); }

Status LineError(const std::filesystem::path& p, int line, const std::string& msg) {
  return Status::InvalidInput(fmt::format("{}:{}: {}", PathName(p), line, msg));
}

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// A whole token as a number (NaN and inf spelled out are numbers here).
bool ToNumber(std::string_view tok, double* v) {
  const std::string s(tok);
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

bool ToCount(std::string_view tok, std::uint64_t* v) {
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), *v);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

// Calls f(line_number, line) for each line of b from `pos`; f returns false to stop.
template <typename F>
void ForEachLine(const std::string& b, std::size_t pos, int first_line, F f) {
  int line = first_line;
  while (pos < b.size()) {
    std::size_t eol = b.find('\n', pos);
    if (eol == std::string::npos) eol = b.size();
    if (!f(line, std::string_view(b).substr(pos, eol - pos), eol + 1)) return;
    pos = eol + 1;
    ++line;
  }
}

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<std::uint64_t> size, count;
  std::vector<char> type;
  std::uint64_t width = 0, height = 1, points = 0;
  bool has_width = false, has_points = false;
  std::string data;
  std::size_t data_offset = 0;  // first byte after the DATA line
  int data_line = 0;
  std::uint64_t PointBytes() const {
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < size.size(); ++i) n += size[i] * count[i];
    return n;
  }
};

Status ParsePcdEntry(const std::filesystem::path& path, int line, const std::vector<std::string_view>& t,
                     PcdHeader* h) {
  const std::string_view key = t[0];
  const std::size_t n = t.size() - 1;
  auto counts = [&](std::vector<std::uint64_t>* out, std::uint64_t max, const char* what) -> Status {
    for (std::size_t i = 1; i < t.size(); ++i) {
      std::uint64_t v = 0;
      if (!ToCount(t[i], &v) || v < 1 || v > max) {
        return LineError(path, line, fmt::format("{} '{}' is not an integer in [1, {}]", what, t[i], max));
      }
      out->push_back(v);
    }
    return Status::Ok();
  };
  if (key == "VERSION") return Status::Ok();
  if (key == "FIELDS") {
    if (n < 1 || n > 256) return LineError(path, line, "FIELDS needs 1 to 256 names");
    for (std::size_t i = 1; i < t.size(); ++i) h->fields.emplace_back(t[i]);
    return Status::Ok();
  }
  if (key == "SIZE") {
    ASV_RETURN_IF_ERROR(counts(&h->size, 8, "SIZE"));
    for (std::uint64_t s : h->size) {
      if (s != 1 && s != 2 && s != 4 && s != 8) return LineError(path, line, "SIZE entries must be 1, 2, 4 or 8");
    }
    return Status::Ok();
  }
  if (key == "COUNT") return counts(&h->count, 65536, "COUNT");
  if (key == "TYPE") {
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i] != "F" && t[i] != "I" && t[i] != "U") return LineError(path, line, "TYPE entries must be F, I or U");
      h->type.push_back(t[i][0]);
    }
    return Status::Ok();
  }
  if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
    std::uint64_t v = 0;
    if (n != 1 || !ToCount(t[1], &v) || v > kMaxCloudPoints) {
      return LineError(path, line, fmt::format("{} must be one integer in [0, {}] (the most points a cloud may hold)",
                                               key, kMaxCloudPoints));
    }
    if (key == "WIDTH") h->width = v, h->has_width = true;
    if (key == "HEIGHT") h->height = v;
    if (key == "POINTS") h->points = v, h->has_points = true;
    return Status::Ok();
  }
  if (key == "VIEWPOINT") {
    double v = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (!ToNumber(t[i], &v) || !std::isfinite(v)) return LineError(path, line, "VIEWPOINT needs finite numbers");
    }
    if (n != 7) return LineError(path, line, "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
    return Status::Ok();
  }
  return LineError(path, line, fmt::format("'{}' is not a PCD header entry", key.substr(0, 40)));
}

Result<PcdHeader> ParsePcdHeader(const std::filesystem::path& path, const std::string& b) {
  PcdHeader h;
  Status st = Status::Ok();
  ForEachLine(b, 0, 1, [&](int line, std::string_view l, std::size_t next) {
    const auto t = Tokens(l);
    if (t.empty() || t[0].front() == '#') return true;
    if (t[0] == "DATA") {
      if (t.size() != 2) st = LineError(path, line, "DATA needs one of ascii, binary, binary_compressed");
      h.data = t.size() > 1 ? std::string(t[1]) : "";
      h.data_offset = std::min(next, b.size());  // a DATA line without a newline ends the file
      h.data_line = line;
      return false;
    }
    st = ParsePcdEntry(path, line, t, &h);
    return st.ok();
  });
  ASV_RETURN_IF_ERROR(st);
  const std::string file = PathName(path);
  if (h.data_line == 0) return Status::InvalidInput(file + ": PCD header has no DATA line");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
    return LineError(path, h.data_line, "DATA '" + h.data.substr(0, 40) + "' is not ascii, binary or binary_compressed");
  }
  if (h.count.empty()) h.count.assign(h.fields.size(), 1);
  if (h.fields.empty() || h.size.size() != h.fields.size() || h.type.size() != h.fields.size() ||
      h.count.size() != h.fields.size()) {
    return Status::InvalidInput(file + ": PCD header needs FIELDS, SIZE, TYPE (and COUNT) with one entry per field");
  }
  if (!h.has_width) return Status::InvalidInput(file + ": PCD header has no WIDTH");
  if (h.height != 0 && h.width > kMaxCloudPoints / h.height) {
    return Status::InvalidInput(fmt::format("{}: WIDTH x HEIGHT is more than {} points", file, kMaxCloudPoints));
  }
  if (!h.has_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    return Status::InvalidInput(
        fmt::format("{}: POINTS {} is not WIDTH x HEIGHT = {} x {}", file, h.points, h.width, h.height));
  }
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
      if (h.fields[i] != axis) continue;
      found = h.type[i] == 'F' && (h.size[i] == 4 || h.size[i] == 8) && h.count[i] == 1;
      if (!found) return Status::InvalidInput(fmt::format("{}: PCD field {} must be F 4 or F 8, COUNT 1", file, axis));
    }
    if (!found) return Status::InvalidInput(file + ": PCD has no x y z fields");
  }
  return h;
}

// Byte offset (binary) and column (ascii) of each of x, y, z.
void AxisLayout(const PcdHeader& h, std::size_t offset[3], std::size_t column[3], std::uint64_t size[3]) {
  std::size_t off = 0, col = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int a = h.fields[i] == "x" ? 0 : h.fields[i] == "y" ? 1 : h.fields[i] == "z" ? 2 : -1;
    if (a >= 0) offset[a] = off, column[a] = col, size[a] = h.size[i];
    off += h.size[i] * h.count[i];
    col += h.count[i];
  }
}

Status ReadPcdAscii(const std::filesystem::path& path, const std::string& b, const PcdHeader& h, Scan* s) {
  std::size_t offset[3] = {0, 0, 0}, column[3] = {0, 0, 0};
  std::uint64_t size[3] = {4, 4, 4};
  AxisLayout(h, offset, column, size);
  std::size_t columns = 0;
  for (std::uint64_t c : h.count) columns += c;
  // A point takes at least two bytes of text ("0\n"): reserve no more than the file can hold.
  s->points_W.reserve(std::min<std::uint64_t>(h.points, (b.size() - h.data_offset) / 2));
  Status st = Status::Ok();
  ForEachLine(b, h.data_offset, h.data_line + 1, [&](int line, std::string_view l, std::size_t) {
    const auto t = Tokens(l);
    if (t.empty()) return true;
    if (s->points_W.size() >= h.points) {
      st = LineError(path, line, fmt::format("more data lines than the header's POINTS {}", h.points));
      return false;
    }
    if (t.size() != columns) {
      st = LineError(path, line, fmt::format("expected {} numbers (FIELDS x COUNT), got {}", columns, t.size()));
      return false;
    }
    double v[3] = {0, 0, 0};
    for (std::size_t k = 0; k < t.size(); ++k) {
      double x = 0;
      if (!ToNumber(t[k], &x)) {
        st = LineError(path, line, fmt::format("'{}' is not a number", t[k].substr(0, 40)));
        return false;
      }
      for (int a = 0; a < 3; ++a) {
        if (column[a] == k) v[a] = x;
      }
    }
    s->points_W.emplace_back(v[0], v[1], v[2]);
    return true;
  });
  ASV_RETURN_IF_ERROR(st);
  if (s->points_W.size() != h.points) {
    return Status::InvalidInput(
        fmt::format("{}: truncated PCD: {} data lines for POINTS {}", PathName(path), s->points_W.size(), h.points));
  }
  return Status::Ok();
}

Status ReadPcdBinary(const std::filesystem::path& path, const std::string& b, const PcdHeader& h, Scan* s) {
  std::size_t offset[3] = {0, 0, 0}, column[3] = {0, 0, 0};
  std::uint64_t size[3] = {4, 4, 4};
  AxisLayout(h, offset, column, size);
  const std::uint64_t step = h.PointBytes();
  if ((b.size() - h.data_offset) / step < h.points) {
    return Status::InvalidInput(fmt::format("{}: truncated PCD data: {} bytes for {} points of {} bytes",
                                            PathName(path), b.size() - h.data_offset, h.points, step));
  }
  s->points_W.reserve(h.points);
  for (std::uint64_t i = 0; i < h.points; ++i) {
    const char* p = b.data() + h.data_offset + i * step;
    double v[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      if (size[a] == 4) {
        float f;
        std::memcpy(&f, p + offset[a], 4);
        v[a] = f;
      } else {
        std::memcpy(&v[a], p + offset[a], 8);
      }
    }
    s->points_W.emplace_back(v[0], v[1], v[2]);
  }
  return Status::Ok();
}

Result<std::vector<Scan>> ReadPcd(const std::filesystem::path& path) {
  auto bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  auto h = ParsePcdHeader(path, *bytes);
  if (!h.ok()) return h.status();
  Scan s;
  if (h->data == "ascii") {
    ASV_RETURN_IF_ERROR(ReadPcdAscii(path, *bytes, *h, &s));
    return std::vector<Scan>{std::move(s)};
  }
  if (h->data == "binary") {
    ASV_RETURN_IF_ERROR(ReadPcdBinary(path, *bytes, *h, &s));
    return std::vector<Scan>{std::move(s)};
  }
  // binary_compressed: uint32 compressed size, uint32 uncompressed size, LZF data.
  const std::size_t left = bytes->size() - h->data_offset;
  std::uint32_t sizes[2] = {0, 0};
  if (left < 8) return Status::InvalidInput(PathName(path) + ": truncated PCD (no compressed block)");
  std::memcpy(sizes, bytes->data() + h->data_offset, 8);
  if (sizes[0] > left - 8 || sizes[1] != h->points * h->PointBytes()) {
    return Status::InvalidInput(fmt::format(
        "{}: PCD compressed block claims {} bytes ({} after decompression) where the file holds {} and the header "
        "promises {}",
        PathName(path), sizes[0], sizes[1], left - 8, h->points * h->PointBytes()));
  }
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(path.string(), blob) < 0) {
    return Status::InvalidInput(PathName(path) + ": cannot parse PCD (malformed or truncated)");
  }
  if (static_cast<std::size_t>(blob.width) * blob.height * blob.point_step > blob.data.size()) {
    return Status::InvalidInput(PathName(path) + ": truncated PCD data");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  s.points_W.reserve(cloud.size());
  for (const auto& p : cloud.points) s.points_W.emplace_back(p.x, p.y, p.z);
  return std::vector<Scan>{std::move(s)};
}

// octomap::ScanGraph binary, parsed here with every count checked against the
// bytes left (liboctomap's own reader asserts on a truncated file). Layout, as
// ScanGraph::writeBinary writes it: uint32 n_nodes, then per node: the scan
// (uint32 n_points, per point uint32 3 + 3 doubles), the pose (uint32 3 + 3 doubles
// translation, uint32 4 + 4 doubles quaternion w x y z), uint32 id; then edges.
Result<std::vector<Scan>> ReadGraph(const std::filesystem::path& path) {
  auto bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  const std::string& b = *bytes;
  std::size_t pos = 0;
  const Status truncated = Status::InvalidInput(PathName(path) + ": truncated or not an OctoMap scan graph");
  auto u32 = [&](std::uint32_t* v) {
    if (b.size() - pos < 4) return false;
    std::memcpy(v, b.data() + pos, 4);
    pos += 4;
    return true;
  };
  auto vec = [&](std::uint32_t dim, double* out) {
    std::uint32_t d = 0;
    if (!u32(&d) || d != dim || b.size() - pos < 8 * dim) return false;
    std::memcpy(out, b.data() + pos, 8 * dim);
    pos += 8 * dim;
    return true;
  };
  std::uint32_t n_nodes = 0;
  if (!u32(&n_nodes) || n_nodes == 0) return truncated;
  std::vector<Scan> scans;
  std::size_t total = 0;
  for (std::uint32_t k = 0; k < n_nodes; ++k) {
    std::uint32_t n_pts = 0;
    if (!u32(&n_pts) || (b.size() - pos) / 28 < n_pts) return truncated;
    Scan s;
    s.points_W.reserve(n_pts);
    for (std::uint32_t i = 0; i < n_pts; ++i) {
      double p[3];
      if (!vec(3, p)) return truncated;
      s.points_W.emplace_back(p[0], p[1], p[2]);
    }
    double t[3], q[4];
    std::uint32_t id = 0;
    if (!vec(3, t) || !vec(4, q) || !u32(&id)) return truncated;
    const Eigen::Vector4d q_wxyz(q[0], q[1], q[2], q[3]);
    const Eigen::Vector3d t_W_S(t[0], t[1], t[2]);
    if (!q_wxyz.allFinite() || q_wxyz.norm() < 1e-9 || !t_W_S.allFinite()) {
      return Status::InvalidInput(fmt::format("{}: node {}: the pose is not finite or its quaternion is zero",
                                              PathName(path), k));
    }
    const Eigen::Quaterniond R_W_S = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    // The scan is in the sensor frame S; the node pose is T_W_S.
    for (Eigen::Vector3d& p : s.points_W) p = R_W_S * p + t_W_S;
    s.origin_W = t_W_S;
    s.has_origin = true;
    total += s.points_W.size();
    scans.push_back(std::move(s));
  }
  if (total > kMaxCloudPoints) {
    return Status::InvalidInput(fmt::format("{}: {} points; at most {}", PathName(path), total, kMaxCloudPoints));
  }
  return scans;
}

Result<std::vector<Scan>> ReadText(const std::filesystem::path& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  std::vector<Scan> scans(1);
  std::size_t total = 0;
  Status st = Status::Ok();
  ForEachLine(*text, 0, 1, [&](int line, std::string_view l, std::size_t) {
    const auto t = Tokens(l);
    if (t.empty() || t[0].front() == '#') return true;
    const bool node = t[0] == "NODE";
    const std::size_t first = node ? 1 : 0, needed = node ? 6 : 3;
    std::vector<double> v;
    for (std::size_t k = first; k < t.size(); ++k) {
      double x = 0;
      if (!ToNumber(t[k], &x)) {
        st = LineError(path, line,
                       fmt::format("'{}' is not a number (expected {})", t[k].substr(0, 40),
                                   node ? "NODE x y z roll pitch yaw" : "x y z [more numeric columns]"));
        return false;
      }
      v.push_back(x);
    }
    if (v.size() < needed || (node && v.size() != needed)) {
      st = LineError(path, line, node ? "expected NODE x y z roll pitch yaw" : "expected x y z");
      return false;
    }
    if (node) {
      const Eigen::Vector3d o(v[0], v[1], v[2]);
      if (!o.allFinite()) {
        st = LineError(path, line, "the NODE origin is not finite");
        return false;
      }
      if (!scans.back().points_W.empty() || scans.back().has_origin) scans.emplace_back();
      scans.back().origin_W = o;
      scans.back().has_origin = true;
      return true;
    }
    if (++total > kMaxCloudPoints) {
      st = LineError(path, line, fmt::format("more than {} points", kMaxCloudPoints));
      return false;
    }
    scans.back().points_W.emplace_back(v[0], v[1], v[2]);
    return true;
  });
  ASV_RETURN_IF_ERROR(st);
  return scans;
}

}  // namespace

Result<std::vector<Scan>> ReadCloudFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::NotFound(PathName(path) + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) return Status::InvalidInput(PathName(path) + ": empty file");
  const std::string ext = path.extension().string();
  Result<std::vector<Scan>> r = ext == ".pcd" ? ReadPcd(path) : ext == ".graph" ? ReadGraph(path) : ReadText(path);
  if (!r.ok()) return r;
  std::size_t n = 0;
  for (const Scan& s : *r) n += s.points_W.size();
  if (n == 0) return Status::InvalidInput(PathName(path) + ": no points");
  return r;
}

Status CheckCloudExtent(const std::vector<Scan>& scans, const Eigen::Vector3d& default_origin_W, double resolution_m,
                        const std::string& file, const std::string& origin_flag) {
  const double limit = OctoMapExtentM(resolution_m) - resolution_m;
  const auto outside = [&](const Eigen::Vector3d& p) { return !(p.cwiseAbs().maxCoeff() < limit); };
  const std::string why = fmt::format(
      "is beyond the map's extent of +-{:.1f} m at {} m cubes (OctoMap's 16-bit keys); shift the cloud towards the "
      "origin",
      limit, resolution_m);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const Scan& s = scans[k];
    const Eigen::Vector3d o = s.has_origin ? s.origin_W : default_origin_W;
    if (outside(o)) {
      return Status::InvalidInput(fmt::format("{}: the origin ({}, {}, {}) {}", s.has_origin ? file : origin_flag,
                                              o.x(), o.y(), o.z(), why));
    }
    for (std::size_t i = 0; i < s.points_W.size(); ++i) {
      const Eigen::Vector3d& p = s.points_W[i];
      if (p.allFinite() && outside(p)) {
        return Status::InvalidInput(
            fmt::format("{}: point {} of scan {} ({}, {}, {}) {}", file, i + 1, k + 1, p.x(), p.y(), p.z(), why));
      }
    }
  }
  return Status::Ok();
}

}  // namespace asv::mapping
