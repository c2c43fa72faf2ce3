#include "control/ros/ros_messages.h"

#include <sensor_msgs/PointField.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "common/error.h"

namespace declutter::control {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

const sensor_msgs::PointField* FindField(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return &f;
  return nullptr;
}

float ReadFloat(const std::uint8_t* p) {
  float v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

perception::DepthFrame EmptyFrame(const perception::CameraIntrinsics& k, const Eigen::Isometry3d& X_BC, double stamp_s) {
  perception::DepthFrame f;
  f.intrinsics = k;
  f.depth_m.assign(f.size(), kNaN);
  f.X_BC = X_BC;
  f.timestamp_s = stamp_s;
  return f;
}

}  // namespace

trajectory_msgs::JointTrajectory ToTrajectoryMsg(const JointTrajectory& t, const std::vector<std::string>& names) {
  DECLUTTER_THROW_UNLESS(names.size() == kNumJoints, names.size());
  trajectory_msgs::JointTrajectory msg;
  msg.header.stamp = ros::Time(0);
  msg.joint_names = names;
  msg.points.resize(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    auto& p = msg.points[k];
    p.positions.assign(t.position[k].data(), t.position[k].data() + kNumJoints);
    if (!t.velocity.empty()) p.velocities.assign(t.velocity[k].data(), t.velocity[k].data() + kNumJoints);
    p.time_from_start = ros::Duration(t.time_s[k]);
  }
  return msg;
}

trajectory_msgs::JointTrajectory HoldMsg(const std::vector<std::string>& names, const std::vector<double>& positions,
                                         double time_from_start_s) {
  DECLUTTER_THROW_UNLESS(names.size() == positions.size(), names.size(), positions.size());
  trajectory_msgs::JointTrajectory msg;
  msg.header.stamp = ros::Time(0);
  msg.joint_names = names;
  msg.points.resize(1);
  msg.points[0].positions = positions;
  msg.points[0].velocities.assign(positions.size(), 0.0);
  msg.points[0].time_from_start = ros::Duration(time_from_start_s);
  return msg;
}

JointTrajectory FromTrajectoryMsg(const trajectory_msgs::JointTrajectory& msg, const std::vector<std::string>& names,
                                  const std::string& source) {
  DECLUTTER_THROW_UNLESS(names.size() == kNumJoints, names.size());
  std::vector<std::size_t> index(kNumJoints);
  for (int j = 0; j < kNumJoints; ++j) {
    std::size_t i = 0;
    while (i < msg.joint_names.size() && msg.joint_names[i] != names[j]) ++i;
    if (i == msg.joint_names.size()) throw BadInput(source + ": joint \"" + names[j] + "\" missing from joint_names");
    index[j] = i;
  }
  JointTrajectory t;
  bool all_velocities = !msg.points.empty();
  for (const auto& p : msg.points) all_velocities = all_velocities && p.velocities.size() == msg.joint_names.size();
  for (std::size_t k = 0; k < msg.points.size(); ++k) {
    const auto& p = msg.points[k];
    if (p.positions.size() != msg.joint_names.size()) {
      std::ostringstream os;
      os << source << ": point " << k << " has " << p.positions.size() << " positions for " << msg.joint_names.size()
         << " joints";
      throw BadInput(os.str());
    }
    const double time = p.time_from_start.toSec();
    if (k > 0 && !(time > t.time_s.back())) {
      std::ostringstream os;
      os << source << ": point " << k << " time_from_start " << time << " s does not increase";
      throw BadInput(os.str());
    }
    JointVector q, v;
    for (int j = 0; j < kNumJoints; ++j) {
      q(j) = p.positions[index[j]];
      v(j) = all_velocities ? p.velocities[index[j]] : 0.0;
    }
    t.time_s.push_back(time);
    t.position.push_back(q);
    t.velocity.push_back(v);
  }
  return t;
}

bool ExtractPositions(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                      std::vector<double>* positions) {
  positions->resize(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    std::size_t i = 0;
    while (i < msg.name.size() && msg.name[i] != names[j]) ++i;
    if (i == msg.name.size() || i >= msg.position.size()) return false;
    (*positions)[j] = msg.position[i];
  }
  return true;
}

perception::DepthFrame DepthFrameFromCloud(const sensor_msgs::PointCloud2& cloud,
                                           const perception::CameraIntrinsics& k, const Eigen::Isometry3d& X_BC) {
  const std::string where = "PointCloud2 (frame \"" + cloud.header.frame_id + "\")";
  const sensor_msgs::PointField* fx = FindField(cloud, "x");
  const sensor_msgs::PointField* fy = FindField(cloud, "y");
  const sensor_msgs::PointField* fz = FindField(cloud, "z");
  for (const auto* f : {fx, fy, fz})
    if (!f || f->datatype != sensor_msgs::PointField::FLOAT32)
      throw BadInput(where + ": needs FLOAT32 fields x, y and z");
  if (cloud.is_bigendian) throw BadInput(where + ": big-endian clouds are not supported");
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.point_step < 12 || cloud.row_step < cloud.width * cloud.point_step ||
      cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height || fx->offset + 4 > cloud.point_step ||
      fy->offset + 4 > cloud.point_step || fz->offset + 4 > cloud.point_step) {
    throw BadInput(where + ": data size inconsistent with width, height, point_step and row_step");
  }
  const sensor_msgs::PointField* frgb = FindField(cloud, "rgb");
  if (frgb && (frgb->offset + 4 > cloud.point_step ||
               (frgb->datatype != sensor_msgs::PointField::FLOAT32 && frgb->datatype != sensor_msgs::PointField::UINT32)))
    frgb = nullptr;

  perception::DepthFrame f = EmptyFrame(k, X_BC, cloud.header.stamp.toSec());
  if (frgb) f.rgb.assign(f.size() * 3, 0);
  const bool organized = cloud.height == static_cast<std::uint32_t>(k.height) &&
                         cloud.width == static_cast<std::uint32_t>(k.width);
  for (std::uint32_t r = 0; r < cloud.height; ++r) {
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const std::uint8_t* p = cloud.data.data() + static_cast<std::size_t>(r) * cloud.row_step +
                              static_cast<std::size_t>(c) * cloud.point_step;
      const float x = ReadFloat(p + fx->offset), y = ReadFloat(p + fy->offset), z = ReadFloat(p + fz->offset);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || z <= 0.0f) continue;
      std::size_t pixel;
      if (organized) {
        pixel = static_cast<std::size_t>(r) * k.width + c;
      } else {
        const long u = std::lround(k.fx * x / z + k.cx), v = std::lround(k.fy * y / z + k.cy);
        if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
        pixel = static_cast<std::size_t>(v) * k.width + static_cast<std::size_t>(u);
        if (std::isfinite(f.depth_m[pixel]) && f.depth_m[pixel] <= z) continue;
      }
      f.depth_m[pixel] = z;
      if (frgb) {
        std::uint32_t packed;
        std::memcpy(&packed, p + frgb->offset, sizeof packed);
        f.rgb[3 * pixel + 0] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
        f.rgb[3 * pixel + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
        f.rgb[3 * pixel + 2] = static_cast<std::uint8_t>(packed & 0xff);
      }
    }
  }
  f.metadata = {{"source", "ros PointCloud2"},
                {"frame_id", cloud.header.frame_id},
                {"organized", organized},
                {"points", n}};
  return f;
}

perception::DepthFrame DepthFrameFromImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                           const Eigen::Isometry3d& X_BC) {
  const std::string where = "depth Image (frame \"" + image.header.frame_id + "\", encoding \"" + image.encoding + "\")";
  const bool is_float = image.encoding == "32FC1";
  const bool is_mm = image.encoding == "16UC1" || image.encoding == "mono16";
  if (!is_float && !is_mm) throw BadInput(where + ": encoding must be 32FC1 (m) or 16UC1 (mm)");
  if (image.is_bigendian) throw BadInput(where + ": big-endian images are not supported");
  const std::size_t bpp = is_float ? 4 : 2;
  if (image.width == 0 || image.height == 0 || image.step < image.width * bpp ||
      image.data.size() < static_cast<std::size_t>(image.step) * image.height)
    throw BadInput(where + ": data size inconsistent with width, height and step");
  if (info.width != image.width || info.height != image.height || !(info.K[0] > 0.0) || !(info.K[4] > 0.0)) {
    std::ostringstream os;
    os << where << ": CameraInfo " << info.width << "x" << info.height << " with fx " << info.K[0] << ", fy "
       << info.K[4] << " does not fit the " << image.width << "x" << image.height << " image";
    throw BadInput(os.str());
  }
  perception::CameraIntrinsics k;
  k.width = static_cast<int>(image.width);
  k.height = static_cast<int>(image.height);
  k.fx = info.K[0];
  k.cx = info.K[2];
  k.fy = info.K[4];
  k.cy = info.K[5];
  perception::DepthFrame f = EmptyFrame(k, X_BC, image.header.stamp.toSec());
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (std::uint32_t u = 0; u < image.width; ++u) {
      float z;
      if (is_float) {
        z = ReadFloat(row + 4 * u);
      } else {
        std::uint16_t mm;
        std::memcpy(&mm, row + 2 * u, sizeof mm);
        z = mm == 0 ? kNaN : 0.001f * mm;
      }
      if (std::isfinite(z) && z > 0.0f) f.depth_m[static_cast<std::size_t>(v) * image.width + u] = z;
    }
  }
  f.metadata = {{"source", "ros Image"}, {"frame_id", image.header.frame_id}, {"encoding", image.encoding}};
  return f;
}

sensor_msgs::PointCloud2 CloudFromDepthFrame(const perception::DepthFrame& frame, const std::string& frame_id) {
  const auto& k = frame.intrinsics;
  DECLUTTER_THROW_UNLESS(frame.depth_m.size() == frame.size(), frame.depth_m.size(), frame.size());
  const bool colour = frame.rgb.size() == 3 * frame.size();
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = ros::Time(frame.timestamp_s);
  cloud.header.frame_id = frame_id;
  cloud.height = static_cast<std::uint32_t>(k.height);
  cloud.width = static_cast<std::uint32_t>(k.width);
  const char* names[] = {"x", "y", "z", "rgb"};
  for (int i = 0; i < (colour ? 4 : 3); ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.is_bigendian = false;
  cloud.point_step = colour ? 16 : 12;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.resize(static_cast<std::size_t>(cloud.row_step) * cloud.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const float z = frame.depth_m[i];
      float xyz[3] = {kNaN, kNaN, kNaN};
      if (std::isfinite(z) && z > 0.0f) {
        const Eigen::Vector3d p = frame.PointC(u, v, z);
        xyz[0] = static_cast<float>(p.x());
        xyz[1] = static_cast<float>(p.y());
        xyz[2] = z;
      }
      std::uint8_t* out = cloud.data.data() + i * cloud.point_step;
      std::memcpy(out, xyz, sizeof xyz);
      if (colour) {
        const std::uint32_t packed = (static_cast<std::uint32_t>(frame.rgb[3 * i]) << 16) |
                                     (static_cast<std::uint32_t>(frame.rgb[3 * i + 1]) << 8) | frame.rgb[3 * i + 2];
        std::memcpy(out + 12, &packed, sizeof packed);
      }
    }
  }
  return cloud;
}

}  // namespace declutter::control

namespace declutter::control {

sensor_msgs::CameraInfo CameraInfoMsg(const perception::CameraIntrinsics& k, const std::string& frame_id,
                                      const ros::Time& stamp) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = frame_id;
  info.width = static_cast<std::uint32_t>(k.width);
  info.height = static_cast<std::uint32_t>(k.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

geometry_msgs::TransformStamped TransformMsg(const Eigen::Isometry3d& X, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = X.translation().x();
  t.transform.translation.y = X.translation().y();
  t.transform.translation.z = X.translation().z();
  const Eigen::Quaterniond q(X.linear());
  t.transform.rotation.w = q.w();
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  return t;
}

Eigen::Isometry3d IsometryFromTransform(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  X.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return X;
}

}  // namespace declutter::control
