// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/pcd.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include "line_reader.h"

namespace scanfeat {
namespace io {

namespace {

struct FieldReader {
  int offset = -1;
  std::uint8_t type = 0;
  bool present() const { return offset >= 0; }
  double read(const std::uint8_t* p) const {
    using F = pcl::PCLPointField;
    switch (type) {
      case F::FLOAT32: {
        float v;
        std::memcpy(&v, p + offset, 4);
        return v;
      }
      case F::FLOAT64: {
        double v;
        std::memcpy(&v, p + offset, 8);
        return v;
      }
      case F::INT8: {
        std::int8_t v;
        std::memcpy(&v, p + offset, 1);
        return v;
      }
      case F::UINT8: {
        std::uint8_t v;
        std::memcpy(&v, p + offset, 1);
        return v;
      }
      case F::INT16: {
        std::int16_t v;
        std::memcpy(&v, p + offset, 2);
        return v;
      }
      case F::UINT16: {
        std::uint16_t v;
        std::memcpy(&v, p + offset, 2);
        return v;
      }
      case F::INT32: {
        std::int32_t v;
        std::memcpy(&v, p + offset, 4);
        return v;
      }
      case F::UINT32: {
        std::uint32_t v;
        std::memcpy(&v, p + offset, 4);
        return v;
      }
      default: return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

int typeSize(std::uint8_t t) {
  using F = pcl::PCLPointField;
  switch (t) {
    case F::INT8:
    case F::UINT8: return 1;
    case F::INT16:
    case F::UINT16: return 2;
    case F::INT32:
    case F::UINT32:
    case F::FLOAT32: return 4;
    case F::FLOAT64: return 8;
    default: return 0;
  }
}

// PCL's reader trusts the header (a missing FIELDS line or a huge POINTS count makes it crash
// or allocate without bound), so the header is checked here first.
Status checkHeader(const std::string& path) {
  auto bad = [](int line, const std::string& why) {
    return Status::error(StatusCode::io_error,
                         "PCD header line " + std::to_string(line) + ": " + why);
  };
  LineReader f(65536, 65536);  // a header is a few hundred bytes
  if (!f.open(path)) return Status::error(StatusCode::io_error, "cannot open file");
  std::string_view view;
  bool too_long;
  int lineno = 0;
  std::size_t nfields = 0, nsize = 0, ntype = 0, ncount = 0;
  bool has_width = false, has_height = false, has_points = false;
  std::uint64_t width = 0, height = 0, points = 0;
  std::vector<std::string> types, sizes;
  std::vector<std::uint64_t> counts;
  auto integer = [](const std::string& v, std::uint64_t& out) {
    if (v.empty() || v.size() > 19 || v.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::stoull(v);
    return true;
  };
  while (f.next(view, too_long)) {
    ++lineno;
    if (lineno > 200 || too_long) return bad(lineno, "header too long (no DATA line)");
    const std::string line(view);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string key, v;
    is >> key;
    std::vector<std::string> vals;
    while (is >> v) vals.push_back(v);
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      nfields = vals.size();
    else if (key == "SIZE")
      nsize = vals.size(), sizes = vals;
    else if (key == "TYPE")
      ntype = vals.size(), types = vals;
    else if (key == "COUNT") {
      ncount = vals.size();
      counts.clear();
      for (const auto& c : vals) {
        std::uint64_t k;
        if (!integer(c, k) || k < 1 || k > 1024)
          return bad(lineno, "COUNT values must be integers in [1, 1024]");
        counts.push_back(k);
      }
    } else if (key == "WIDTH") {
      if (vals.size() != 1 || !integer(vals[0], width))
        return bad(lineno, "WIDTH must be one non-negative integer");
      has_width = true;
    } else if (key == "HEIGHT") {
      if (vals.size() != 1 || !integer(vals[0], height))
        return bad(lineno, "HEIGHT must be one non-negative integer");
      has_height = true;
    } else if (key == "POINTS") {
      if (vals.size() != 1 || !integer(vals[0], points))
        return bad(lineno, "POINTS must be one non-negative integer");
      has_points = true;
    } else if (key == "DATA") {
      if (vals.size() != 1 ||
          (vals[0] != "ascii" && vals[0] != "binary" && vals[0] != "binary_compressed"))
        return bad(lineno, "DATA must be ascii, binary or binary_compressed");
      if (nfields == 0) return bad(lineno, "no FIELDS line before DATA");
      if (nsize != nfields || ntype != nfields || (ncount != 0 && ncount != nfields))
        return bad(lineno, "FIELDS, SIZE, TYPE and COUNT do not list the same number of fields");
      for (std::size_t i = 0; i < nfields; ++i) {
        const std::string& t = types[i];
        const std::string& z = sizes[i];
        const bool ok = (t == "F" && (z == "4" || z == "8")) ||
                        ((t == "I" || t == "U") && (z == "1" || z == "2" || z == "4" || z == "8"));
        if (!ok)
          return bad(lineno,
                     "field " + std::to_string(i + 1) + " has TYPE " + t + " with SIZE " + z);
      }
      if (!has_width || !has_height) return bad(lineno, "no WIDTH or HEIGHT line before DATA");
      if (!has_points) points = width * height;
      if (height != 0 && width > kMaxScanPoints / height)
        return bad(lineno, "claims " + std::to_string(width) + " x " + std::to_string(height) +
                               " points, more than a scan may have (" +
                               std::to_string(kMaxScanPoints) + ")");
      if (width * height != points)
        return bad(lineno, "POINTS (" + std::to_string(points) + ") is not WIDTH x HEIGHT (" +
                               std::to_string(width * height) + ")");
      if (points > kMaxScanPoints)
        return bad(lineno, "claims " + std::to_string(points) +
                               " points, more than a scan may have (" +
                               std::to_string(kMaxScanPoints) + ")");
      // PCL's header reader allocates POINTS x the point's size before reading any data: the
      // file must be able to hold that (binary), or one character and a separator for every
      // value (ASCII); compressed data is checked against its own size words later.
      {
        std::uint64_t values = 0, bytes = 0;
        for (std::size_t i = 0; i < nfields; ++i) {
          const std::uint64_t k = i < counts.size() ? counts[i] : 1;
          values += k;
          bytes += k * std::stoull(sizes[i]);
        }
        std::error_code ec;
        const std::uint64_t file_size = std::filesystem::file_size(path, ec);
        const bool ascii = vals[0] == "ascii", compressed = vals[0] == "binary_compressed";
        if (!ec && !compressed &&
            (ascii ? points * values > (file_size + 1) / 2 : points * bytes > file_size))
          return bad(lineno, "claims " + std::to_string(points) + " points of " +
                                 std::to_string(ascii ? values : bytes) +
                                 (ascii ? " values" : " bytes") + ", more than the file's " +
                                 std::to_string(file_size) + " bytes can hold (truncated PCD)");
      }
      // PCL's header parser goes on past DATA while lines start with a header keyword or '#',
      // and would read a keyword there (say a POINTS line with a huge count) as part of the
      // header. A '#' line it skips as a comment: binary data may well begin with that byte,
      // while in ASCII data it is not a number.
      const int data_line = lineno;
      const bool binary = vals[0] != "ascii";
      while (f.next(view, too_long)) {
        ++lineno;
        if (too_long) break;
        std::size_t b = 0;
        while (b < view.size() && (view[b] == ' ' || view[b] == '\t' || view[b] == '\r')) ++b;
        if (b == view.size()) continue;  // PCL skips blank lines too
        const std::string_view w = view.substr(b);
        if (binary && w[0] == '#') continue;
        for (const char* k : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH",
                              "HEIGHT", "VIEWPOINT", "POINTS", "DATA"})
          if (w.substr(0, std::strlen(k)) == k)
            return bad(lineno, "the data after DATA (line " + std::to_string(data_line) +
                                   ") starts with the header keyword " + k);
        break;
      }
      return Status::success();
    } else {
      return bad(lineno, "unexpected '" + key.substr(0, 40) + "' (not a PCD header keyword)");
    }
  }
  return Status::error(StatusCode::io_error, "not a PCD file (its header has no DATA line)");
}

}  // namespace

Status readScanPcd(const std::string& path, pcl::PointCloud<PointLaser>& cloud) {
  cloud.clear();
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) return Status::error(StatusCode::io_error, "cannot open file");
    char magic[64] = {0};
    f.read(magic, sizeof(magic) - 1);
    const std::string head(magic, static_cast<std::size_t>(f.gcount()));
    // A PCD starts with comments or a VERSION/FIELDS header line.
    if (head.rfind("#", 0) != 0 && head.rfind("VERSION", 0) != 0 && head.rfind("FIELDS", 0) != 0)
      return Status::error(StatusCode::io_error, "not a PCD file (no PCD header)");
    Status s = checkHeader(path);
    if (!s.ok()) return s;
  }
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  // The header is read separately so that a header that claims more points than the file
  // holds is rejected before any allocation.
  int data_type = 0;
  unsigned int data_idx = 0;
  // PCL reports some malformed files by throwing (std::length_error, bad_alloc, ...).
  try {
    if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) < 0)
      return Status::error(StatusCode::io_error, "malformed PCD header");
  } catch (const std::exception& e) {
    return Status::error(StatusCode::io_error,
                         std::string("malformed PCD header (") + e.what() + ")");
  }
  const std::uint64_t npts = static_cast<std::uint64_t>(blob.width) * blob.height;
  std::ifstream sz(path, std::ios::binary | std::ios::ate);
  const std::uint64_t file_size = static_cast<std::uint64_t>(sz.tellg());
  // Every allocation PCL makes is sized by the header: check the sizes against the file first.
  const std::uint64_t data_bytes = file_size > data_idx ? file_size - data_idx : 0;
  const std::uint64_t need = npts * blob.point_step;
  if (data_type == 1 && need > data_bytes) {
    std::ostringstream os;
    os << "truncated PCD: header declares " << npts << " points (" << need
       << " bytes of data) but the file has " << data_bytes << " bytes after the header";
    return Status::error(StatusCode::io_error, os.str());
  }
  if (data_type == 2) {
    // binary_compressed: two 32-bit words (compressed and uncompressed size), then LZF data.
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(data_idx));
    if (data_bytes < 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
      return Status::error(StatusCode::io_error, "truncated PCD: no compressed data after the header");
    if (sizes[0] > data_bytes - 8) {
      std::ostringstream os;
      os << "truncated PCD: " << sizes[0] << " bytes of compressed data declared but the file has "
         << data_bytes - 8 << " after the header";
      return Status::error(StatusCode::io_error, os.str());
    }
    if (sizes[1] != need) {
      std::ostringstream os;
      os << "malformed PCD: the compressed data unpacks to " << sizes[1] << " bytes, but "
         << npts << " points of " << blob.point_step << " bytes need " << need;
      return Status::error(StatusCode::io_error, os.str());
    }
  }
  if (data_type == 0) {
    // ASCII: every value of every point takes at least one character and a separator.
    std::uint64_t values = 0;
    for (const auto& fd : blob.fields) values += fd.count;
    if (npts * std::max<std::uint64_t>(values, 1) > (data_bytes + 1) / 2) {
      std::ostringstream os;
      os << "truncated PCD: header declares " << npts << " points of " << values
         << " values but the file has only " << data_bytes << " bytes of data";
      return Status::error(StatusCode::io_error, os.str());
    }
  }
  try {
    if (reader.read(path, blob) < 0)
      return Status::error(StatusCode::io_error, "malformed or truncated PCD data");
  } catch (const std::exception& e) {
    return Status::error(StatusCode::io_error,
                         std::string("malformed PCD data (") + e.what() + ")");
  }
  if (blob.data.size() < npts * blob.point_step)
    return Status::error(StatusCode::io_error, "truncated PCD data");
  FieldReader fx, fy, fr, fb, fi;
  for (const auto& f : blob.fields) {
    FieldReader* t = nullptr;
    if (f.name == "x")
      t = &fx;
    else if (f.name == "y")
      t = &fy;
    else if (f.name == "range")
      t = &fr;
    else if (f.name == "bearing")
      t = &fb;
    else if (f.name == "intensity")
      t = &fi;
    if (!t) continue;
    if (typeSize(f.datatype) == 0 || f.offset + typeSize(f.datatype) > blob.point_step)
      return Status::error(StatusCode::io_error,
                           "field '" + f.name + "' has an unsupported type or layout");
    t->offset = static_cast<int>(f.offset);
    t->type = f.datatype;
  }
  if (!fx.present() || !fy.present())
    return Status::error(StatusCode::io_error, "PCD has no x and y fields");
  cloud.resize(npts);
  cloud.width = static_cast<std::uint32_t>(npts);
  cloud.height = 1;
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint64_t i = 0; i < npts; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    PointLaser& q = cloud[i];
    q.x = static_cast<float>(fx.read(p));
    q.y = static_cast<float>(fy.read(p));
    q.z = 0.f;
    const bool valid = std::isfinite(q.x) && std::isfinite(q.y);
    if (!valid) q.x = q.y = q.z = nan;
    q.range = fr.present() ? static_cast<float>(fr.read(p)) : (valid ? std::hypot(q.x, q.y) : nan);
    if (!valid) q.range = nan;
    q.bearing = fb.present() ? static_cast<float>(fb.read(p)) : nan;
    q.intensity = fi.present() ? static_cast<float>(fi.read(p)) : 0.f;
  }
  cloud.header.frame_id = blob.header.frame_id;
  return Status::success();
}

Status writeScanPcd(const std::string& path, const pcl::PointCloud<PointLaser>& cloud,
                    bool binary) {
  pcl::PCDWriter w;
  const int rc = binary ? w.writeBinary(path, cloud) : w.writeASCII(path, cloud, 8);
  if (rc != 0) return Status::error(StatusCode::io_error, "cannot write " + path);
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat
