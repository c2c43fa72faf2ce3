#include "perception/cloud.h"

#include <pcl/common/io.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/error.h"

namespace declutter::perception {

namespace {

template <typename PointT>
inline void SetColour(const DepthFrame&, std::size_t, PointT*) {}
inline void SetColour(const DepthFrame& frame, std::size_t i, pcl::PointXYZRGB* p) {
  if (frame.rgb.empty()) {
    p->r = p->g = p->b = 255;
  } else {
    p->r = frame.rgb[3 * i];
    p->g = frame.rgb[3 * i + 1];
    p->b = frame.rgb[3 * i + 2];
  }
}
inline void SetColour(const DepthFrame& frame, std::size_t i, pcl::PointXYZRGBA* p) {
  if (frame.rgb.empty()) {
    p->r = p->g = p->b = 255;
  } else {
    p->r = frame.rgb[3 * i];
    p->g = frame.rgb[3 * i + 1];
    p->b = frame.rgb[3 * i + 2];
  }
  p->a = 255;
}

}  // namespace

template <typename PointT>
void ToPointCloud(const DepthFrame& frame, const CloudOptions& options, pcl::PointCloud<PointT>* cloud,
                  std::vector<int>* pixel_index) {
  const CameraIntrinsics& K = frame.intrinsics;
  const int W = K.width, H = K.height;
  DECLUTTER_THROW_UNLESS(cloud != nullptr, "ToPointCloud: null output");
  DECLUTTER_THROW_UNLESS(W > 0 && H > 0 && frame.depth_m.size() == frame.size(),
                         "ToPointCloud: depth size does not match the intrinsics", frame.depth_m.size(), W, H);
  DECLUTTER_THROW_UNLESS(frame.rgb.empty() || frame.rgb.size() == 3 * frame.size(), "ToPointCloud: rgb size",
                         frame.rgb.size());
  // p = z (a_u c0 + b_v c1 + c2) + t, with (c0 c1 c2) = R_BC (identity in the camera frame).
  const Eigen::Matrix3d R = options.base_frame ? Eigen::Matrix3d(frame.X_BC.linear()) : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t = options.base_frame ? Eigen::Vector3d(frame.X_BC.translation()) : Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> column(W);
  for (int u = 0; u < W; ++u) column[u] = (R.col(0) * ((u - K.cx) / K.fx)).cast<float>();
  const Eigen::Vector3f tf = t.cast<float>();
  const float nan = std::numeric_limits<float>::quiet_NaN();

  cloud->clear();
  if (options.organized) {
    cloud->resize(static_cast<std::size_t>(W) * H);
    cloud->width = W;
    cloud->height = H;
    cloud->is_dense = false;
  } else {
    cloud->reserve(static_cast<std::size_t>(W) * H);
  }
  if (pixel_index) {
    pixel_index->clear();
    pixel_index->reserve(static_cast<std::size_t>(W) * H);
  }
  for (int v = 0; v < H; ++v) {
    const Eigen::Vector3f row = (R.col(1) * ((v - K.cy) / K.fy) + R.col(2)).cast<float>();
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const float z = frame.depth_m[i];
      const bool valid = std::isfinite(z) && z > 0;
      if (!valid && !options.organized) continue;
      PointT p;
      if (valid) {
        const Eigen::Vector3f q = (column[u] + row) * z + tf;
        p.x = q.x();
        p.y = q.y();
        p.z = q.z();
      } else {
        p.x = p.y = p.z = nan;
      }
      SetColour(frame, i, &p);
      if (options.organized) {
        (*cloud)[i] = p;
      } else {
        cloud->push_back(p);
      }
      if (pixel_index) pixel_index->push_back(static_cast<int>(i));
    }
  }
  if (!options.organized) {
    cloud->width = static_cast<std::uint32_t>(cloud->size());
    cloud->height = 1;
    cloud->is_dense = true;
  }
  const Eigen::Quaterniond q(R);
  cloud->sensor_origin_ = Eigen::Vector4f(tf.x(), tf.y(), tf.z(), 0.0f);
  cloud->sensor_orientation_ = q.cast<float>();
}

// PCD v0.7 (pointclouds.org/documentation/tutorials/pcd_file_format.html) written here rather than
// with pcl::io: libpcl_io pulls in VTK, OpenNI and libusb, which every program linking perception
// would then load at start-up (issue 16). Binary data holds each point's fields packed in order.
template <typename PointT>
void WritePcd(const std::string& path, const pcl::PointCloud<PointT>& cloud) {
  const std::vector<pcl::PCLPointField> fields = pcl::getFields<PointT>();
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) header << " " << f.name;
  header << "\nSIZE";
  for (const auto& f : fields) header << " " << pcl::getFieldSize(f.datatype);
  header << "\nTYPE";
  for (const auto& f : fields) header << " " << pcl::getFieldType(f.datatype);
  header << "\nCOUNT";
  for (const auto& f : fields) header << " " << f.count;
  const bool empty = cloud.empty();
  header << "\nWIDTH " << (empty ? 0 : cloud.width) << "\nHEIGHT " << (empty ? 1 : cloud.height) << "\nVIEWPOINT "
         << cloud.sensor_origin_[0] << " " << cloud.sensor_origin_[1] << " " << cloud.sensor_origin_[2] << " "
         << cloud.sensor_orientation_.w() << " " << cloud.sensor_orientation_.x() << " " << cloud.sensor_orientation_.y() << " "
         << cloud.sensor_orientation_.z() << "\nPOINTS " << cloud.size() << "\nDATA " << (empty ? "ascii" : "binary") << "\n";
  std::string data = header.str();
  std::size_t point_bytes = 0;
  for (const auto& f : fields) point_bytes += pcl::getFieldSize(f.datatype) * f.count;
  const std::size_t head = data.size();
  data.resize(head + point_bytes * cloud.size());
  char* out = &data[head];
  for (const PointT& p : cloud.points) {
    const char* in = reinterpret_cast<const char*>(&p);
    for (const auto& f : fields) {
      const std::size_t n = pcl::getFieldSize(f.datatype) * f.count;
      std::memcpy(out, in + f.offset, n);
      out += n;
    }
  }
  std::ofstream file(path, std::ios::binary);
  file.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!file) throw Error(path + ": cannot write PCD");
}

template void ToPointCloud(const DepthFrame&, const CloudOptions&, pcl::PointCloud<pcl::PointXYZ>*, std::vector<int>*);
template void ToPointCloud(const DepthFrame&, const CloudOptions&, pcl::PointCloud<pcl::PointXYZRGB>*, std::vector<int>*);
template void ToPointCloud(const DepthFrame&, const CloudOptions&, pcl::PointCloud<pcl::PointXYZRGBA>*, std::vector<int>*);
template void WritePcd(const std::string&, const pcl::PointCloud<pcl::PointXYZ>&);
template void WritePcd(const std::string&, const pcl::PointCloud<pcl::PointXYZRGB>&);
template void WritePcd(const std::string&, const pcl::PointCloud<pcl::PointXYZRGBA>&);

}  // namespace declutter::perception
