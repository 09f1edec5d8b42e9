#include "scanfeat/io/pcd.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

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
      case F::FLOAT32: { float v; std::memcpy(&v, p + offset, 4); return v; }
      case F::FLOAT64: { double v; std::memcpy(&v, p + offset, 8); return v; }
      case F::INT8: { std::int8_t v; std::memcpy(&v, p + offset, 1); return v; }
      case F::UINT8: { std::uint8_t v; std::memcpy(&v, p + offset, 1); return v; }
      case F::INT16: { std::int16_t v; std::memcpy(&v, p + offset, 2); return v; }
      case F::UINT16: { std::uint16_t v; std::memcpy(&v, p + offset, 2); return v; }
      case F::INT32: { std::int32_t v; std::memcpy(&v, p + offset, 4); return v; }
      case F::UINT32: { std::uint32_t v; std::memcpy(&v, p + offset, 4); return v; }
      default: return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

int typeSize(std::uint8_t t) {
  using F = pcl::PCLPointField;
  switch (t) {
    case F::INT8: case F::UINT8: return 1;
    case F::INT16: case F::UINT16: return 2;
    case F::INT32: case F::UINT32: case F::FLOAT32: return 4;
    case F::FLOAT64: return 8;
    default: return 0;
  }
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
  if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) < 0)
    return Status::error(StatusCode::io_error, "malformed PCD header");
  const std::uint64_t npts = static_cast<std::uint64_t>(blob.width) * blob.height;
  std::ifstream sz(path, std::ios::binary | std::ios::ate);
  const std::uint64_t file_size = static_cast<std::uint64_t>(sz.tellg());
  if (data_type != 0 && npts * blob.point_step > file_size) {
    std::ostringstream os;
    os << "truncated PCD: header declares " << npts << " points (" << npts * blob.point_step
       << " bytes) but the file has " << file_size << " bytes";
    return Status::error(StatusCode::io_error, os.str());
  }
  if (data_type == 0 && npts > file_size) {
    std::ostringstream os;
    os << "truncated PCD: header declares " << npts << " points but the file has only " << file_size << " bytes";
    return Status::error(StatusCode::io_error, os.str());
  }
  if (reader.read(path, blob) < 0) return Status::error(StatusCode::io_error, "malformed or truncated PCD data");
  if (blob.data.size() < npts * blob.point_step)
    return Status::error(StatusCode::io_error, "truncated PCD data");
  FieldReader fx, fy, fr, fb, fi;
  for (const auto& f : blob.fields) {
    FieldReader* t = nullptr;
    if (f.name == "x") t = &fx;
    else if (f.name == "y") t = &fy;
    else if (f.name == "range") t = &fr;
    else if (f.name == "bearing") t = &fb;
    else if (f.name == "intensity") t = &fi;
    if (!t) continue;
    if (typeSize(f.datatype) == 0 || f.offset + typeSize(f.datatype) > blob.point_step)
      return Status::error(StatusCode::io_error, "field '" + f.name + "' has an unsupported type or layout");
    t->offset = static_cast<int>(f.offset);
    t->type = f.datatype;
  }
  if (!fx.present() || !fy.present()) return Status::error(StatusCode::io_error, "PCD has no x and y fields");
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

Status writeScanPcd(const std::string& path, const pcl::PointCloud<PointLaser>& cloud, bool binary) {
  pcl::PCDWriter w;
  const int rc = binary ? w.writeBinary(path, cloud) : w.writeASCII(path, cloud, 8);
  if (rc != 0) return Status::error(StatusCode::io_error, "cannot write " + path);
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat
