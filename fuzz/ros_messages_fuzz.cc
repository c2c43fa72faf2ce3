// libFuzzer harness: the conversions of the ROS messages a robot's drivers (or a client of
// `declutter sim-bridge`) send in: PointCloud2 and Image + CameraInfo -> DepthFrame,
// JointTrajectory -> JointTrajectory, JointState -> positions. The fuzzer's bytes fill every field
// of one message (sizes, steps, field layouts, encodings, the data), so inconsistent headers are
// met as a misbehaving driver would send them. Seeds: none needed (tools/fuzz.sh ros_messages).

#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "control/ros/ros_messages.h"
#include "fuzz/fuzz_util.h"

namespace {

std::string Name(FuzzedDataProvider* in, const std::vector<std::string>& usual) {
  if (in->ConsumeBool()) return usual[in->ConsumeIntegralInRange<std::size_t>(0, usual.size() - 1)];
  return in->ConsumeRandomLengthString(16);
}

std::vector<std::uint8_t> Data(FuzzedDataProvider* in) {
  const std::size_t n = in->ConsumeIntegralInRange<std::size_t>(0, 1 << 16);
  return in->ConsumeBytes<std::uint8_t>(n);
}

const std::vector<std::string> kJoints = {"wam_j1_joint", "wam_j2_joint", "wam_j3_joint", "wam_j4_joint",
                                          "wam_j5_joint", "wam_j6_joint", "wam_j7_joint"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  FuzzedDataProvider in(data, size);
  perception::CameraIntrinsics K;  // the Kinect v1 defaults, 640 x 480
  if (in.ConsumeBool()) {  // a small camera (as a validated config gives it), so that clouds of its size are reachable
    K.width = in.ConsumeIntegralInRange<int>(1, 16);
    K.height = in.ConsumeIntegralInRange<int>(1, 16);
    K.fx = in.ConsumeFloatingPointInRange<double>(1.0, 1000.0);
    K.fy = in.ConsumeFloatingPointInRange<double>(1.0, 1000.0);
    K.cx = in.ConsumeFloatingPointInRange<double>(0.0, K.width);
    K.cy = in.ConsumeFloatingPointInRange<double>(0.0, K.height);
  }
  const Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: {
      sensor_msgs::PointCloud2 cloud;
      cloud.header.stamp.sec = in.ConsumeIntegral<std::uint32_t>();
      cloud.height = in.ConsumeIntegralInRange<std::uint32_t>(0, 1024);
      cloud.width = in.ConsumeIntegralInRange<std::uint32_t>(0, 1024);
      if (in.ConsumeBool()) {
        cloud.height = in.ConsumeIntegral<std::uint32_t>();
        cloud.width = in.ConsumeIntegral<std::uint32_t>();
      }
      const int fields = in.ConsumeIntegralInRange<int>(0, 6);
      for (int i = 0; i < fields; ++i) {
        sensor_msgs::PointField f;
        f.name = Name(&in, {"x", "y", "z", "rgb", "rgba"});
        f.offset = in.ConsumeBool() ? 4 * in.ConsumeIntegralInRange<std::uint32_t>(0, 8) : in.ConsumeIntegral<std::uint32_t>();
        f.datatype = in.ConsumeIntegralInRange<std::uint8_t>(0, 9);
        f.count = in.ConsumeIntegralInRange<std::uint32_t>(0, 2);
        cloud.fields.push_back(f);
      }
      cloud.is_bigendian = in.ConsumeBool();
      cloud.point_step = in.ConsumeBool() ? 16 : in.ConsumeIntegral<std::uint32_t>();
      cloud.row_step = in.ConsumeBool() ? cloud.point_step * cloud.width : in.ConsumeIntegral<std::uint32_t>();
      cloud.is_dense = in.ConsumeBool();
      cloud.data = in.ConsumeRemainingBytes<std::uint8_t>();
      fuzz::ExpectAcceptOrBadInput("DepthFrameFromCloud", [&] { control::DepthFrameFromCloud(cloud, K, X_BC); });
      break;
    }
    case 1: {
      sensor_msgs::Image image;
      sensor_msgs::CameraInfo info;
      image.height = in.ConsumeIntegralInRange<std::uint32_t>(0, 64);
      image.width = in.ConsumeIntegralInRange<std::uint32_t>(0, 64);
      if (in.ConsumeBool()) {
        image.height = in.ConsumeIntegral<std::uint32_t>();
        image.width = in.ConsumeIntegral<std::uint32_t>();
      }
      image.encoding = Name(&in, {"32FC1", "16UC1", "rgb8", "mono16"});
      image.is_bigendian = in.ConsumeBool();
      image.step = in.ConsumeBool() ? image.width * (image.encoding == "16UC1" ? 2 : 4) : in.ConsumeIntegral<std::uint32_t>();
      info.height = in.ConsumeBool() ? image.height : in.ConsumeIntegral<std::uint32_t>();
      info.width = in.ConsumeBool() ? image.width : in.ConsumeIntegral<std::uint32_t>();
      for (auto& k : info.K) k = in.ConsumeFloatingPoint<double>();
      image.data = Data(&in);
      fuzz::ExpectAcceptOrBadInput("DepthFrameFromImage", [&] { control::DepthFrameFromImage(image, info, X_BC); });
      break;
    }
    case 2: {
      trajectory_msgs::JointTrajectory msg;
      const int names = in.ConsumeIntegralInRange<int>(0, 9);
      for (int i = 0; i < names; ++i) msg.joint_names.push_back(Name(&in, kJoints));
      const int points = in.ConsumeIntegralInRange<int>(0, 8);
      for (int k = 0; k < points; ++k) {
        trajectory_msgs::JointTrajectoryPoint p;
        const int np = in.ConsumeIntegralInRange<int>(0, 9), nv = in.ConsumeIntegralInRange<int>(0, 9);
        for (int i = 0; i < np; ++i) p.positions.push_back(in.ConsumeFloatingPoint<double>());
        for (int i = 0; i < nv; ++i) p.velocities.push_back(in.ConsumeFloatingPoint<double>());
        p.time_from_start.sec = in.ConsumeIntegral<std::int32_t>();
        p.time_from_start.nsec = in.ConsumeIntegral<std::int32_t>();
        msg.points.push_back(p);
      }
      fuzz::ExpectAcceptOrBadInput("FromTrajectoryMsg", [&] { control::FromTrajectoryMsg(msg, kJoints, "fuzz"); });
      break;
    }
    default: {
      sensor_msgs::JointState msg;
      const int names = in.ConsumeIntegralInRange<int>(0, 9);
      for (int i = 0; i < names; ++i) msg.name.push_back(Name(&in, kJoints));
      const int np = in.ConsumeIntegralInRange<int>(0, 9);
      for (int i = 0; i < np; ++i) msg.position.push_back(in.ConsumeFloatingPoint<double>());
      std::vector<double> q;
      fuzz::ExpectAcceptOrBadInput("ExtractPositions", [&] { control::ExtractPositions(msg, kJoints, &q); });
      break;
    }
  }
  return 0;
}
