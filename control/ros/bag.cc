#include "control/ros/bag.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ros/ros.h>
#include <ros/serialization.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/json_reader.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"

namespace declutter::control {
namespace {

// Dumps a bag's messages (raw, as serialized) with rosbag's Python API: one file per message and an
// index (topic, type, md5, file).
constexpr const char* kDumpScript = R"PY(
import json, os, sys
import rosbag
bag_path, out, topics = sys.argv[1], sys.argv[2], sys.argv[3:]
index = []
with rosbag.Bag(bag_path) as bag:
    for i, (topic, msg, t) in enumerate(bag.read_messages(topics=topics, raw=True)):
        datatype, data, md5sum = msg[0], msg[1], msg[2]
        name = "%07d.msg" % i
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
        index.append({"topic": topic, "type": datatype, "md5": md5sum, "file": name})
with open(os.path.join(out, "index.json"), "w") as f:
    json.dump(index, f)
)PY";

std::string PythonWithRosbag() {
  for (const char* p : {"/usr/bin/python3"})
    if (::access(p, X_OK) == 0) return p;
  return FindOnPath("python3");
}

template <class M>
M Deserialize(const std::string& path, const std::string& md5, const std::string& where) {
  if (md5 != ros::message_traits::MD5Sum<M>::value())
    throw BadInput(where + ": message type " + ros::message_traits::DataType<M>::value() + " with md5 " + md5 +
                   " is not this build's (" + ros::message_traits::MD5Sum<M>::value() + ")");
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  M msg;
  try {
    ros::serialization::IStream stream(buf.data(), static_cast<std::uint32_t>(buf.size()));
    ros::serialization::deserialize(stream, msg);
  } catch (const std::exception& e) {
    throw BadInput(where + ": cannot deserialize: " + e.what());
  }
  return msg;
}

}  // namespace

std::string RosbagRecordExecutable() {
  for (const char* p : {"/usr/lib/rosbag/record", "/opt/ros/noetic/lib/rosbag/record"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

BagRecorder::BagRecorder(const std::string& path, const std::vector<std::string>& topics, const std::string& master_uri,
                         double timeout_s)
    : path_(path) {
  const std::string record = RosbagRecordExecutable();
  if (record.empty()) throw Error("rosbag's recorder (/usr/lib/rosbag/record, Debian's python3-rosbag) is not installed");
  std::string name = path;
  if (name.size() < 4 || name.substr(name.size() - 4) != ".bag") throw BadInput("--bag " + path + ": the file name must end in .bag");
  std::vector<std::string> argv = {record, "-O", path, "--lz4", "--min-space", "50M", "--quiet",
                                   "__name:=declutter_bag_recorder", "__master:=" + master_uri};
  argv.insert(argv.end(), topics.begin(), topics.end());
  pid_ = SpawnProcess(argv, path + ".log");
  // Ready when it subscribes to the sensed frames (it subscribes to all its topics at once).
  ros::NodeHandle nh;
  ros::Publisher probe = nh.advertise<sensor_msgs::PointCloud2>(kSensedPointsTopic, 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (probe.getNumSubscribers() == 0) {
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = 0;
      throw Error("rosbag record exited at once; see " + path + ".log");
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      Stop();
      throw Error("rosbag record did not subscribe to " + std::string(kSensedPointsTopic) + " within " +
                  std::to_string(timeout_s) + " s; see " + path + ".log");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

BagRecorder::~BagRecorder() {
  try {
    Stop();
  } catch (const Error&) {
    // Reported by an explicit Stop(); a destructor does not throw.
  }
}

void BagRecorder::Stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGINT);
  ReapProcess(pid_, 20.0);
  pid_ = 0;
  if (!std::filesystem::exists(path_))
    throw Error("rosbag record did not write " + path_ + " (see " + path_ + ".log)");
}

std::vector<perception::DepthFrame> ReadBagFrames(const std::string& bag_path, const std::string& scratch_dir,
                                                  const std::string& points_topic, const std::string& camera_info_topic,
                                                  const std::string& base_frame) {
  if (!std::filesystem::is_regular_file(bag_path)) throw BadInput(bag_path + ": no such bag file");
  const std::string python = PythonWithRosbag();
  if (python.empty()) throw Error("reading a bag needs python3 with rosbag (Debian's python3-rosbag)");
  std::filesystem::create_directories(scratch_dir);
  const pid_t pid = SpawnProcess({python, "-c", kDumpScript, bag_path, scratch_dir, points_topic, camera_info_topic,
                                  "/tf", "/tf_static"},
                                 scratch_dir + "/dump.log");
  // Bounded: a bag of an episode dumps in seconds; 300 s for long ones.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      ReapProcess(pid, 0.0);
      throw Error(bag_path + ": reading the bag took more than 300 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream log(scratch_dir + "/dump.log");
    std::stringstream text;
    text << log.rdbuf();
    throw BadInput(bag_path + ": rosbag cannot read it: " + text.str());
  }
  const nlohmann::json index = LoadJsonFile(scratch_dir + "/index.json");
  tf2::BufferCore tf(ros::Duration(1e6));
  std::vector<sensor_msgs::PointCloud2> clouds;
  std::map<ros::Time, sensor_msgs::CameraInfo> infos;
  for (const auto& e : index) {
    const std::string topic = e.at("topic"), file = scratch_dir + "/" + e.at("file").get<std::string>();
    const std::string md5 = e.at("md5"), where = bag_path + ": " + topic;
    if (topic == "/tf" || topic == "/tf_static") {
      const auto msg = Deserialize<tf2_msgs::TFMessage>(file, md5, where);
      for (const auto& t : msg.transforms) tf.setTransform(t, "bag", topic == "/tf_static");
    } else if (topic == points_topic) {
      clouds.push_back(Deserialize<sensor_msgs::PointCloud2>(file, md5, where));
    } else if (topic == camera_info_topic) {
      const auto info = Deserialize<sensor_msgs::CameraInfo>(file, md5, where);
      infos[info.header.stamp] = info;
    }
  }
  if (clouds.empty()) throw BadInput(bag_path + ": no sensor_msgs/PointCloud2 on " + points_topic);
  std::vector<perception::DepthFrame> frames;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const sensor_msgs::PointCloud2& cloud = clouds[i];
    perception::CameraIntrinsics k;
    const auto it = infos.find(cloud.header.stamp);
    if (it != infos.end()) {
      k.width = static_cast<int>(it->second.width);
      k.height = static_cast<int>(it->second.height);
      k.fx = it->second.K[0];
      k.cx = it->second.K[2];
      k.fy = it->second.K[4];
      k.cy = it->second.K[5];
    }
    geometry_msgs::TransformStamped X;
    try {
      X = tf.canTransform(base_frame, cloud.header.frame_id, cloud.header.stamp)
              ? tf.lookupTransform(base_frame, cloud.header.frame_id, cloud.header.stamp)
              : tf.lookupTransform(base_frame, cloud.header.frame_id, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      throw BadInput(bag_path + ": frame " + std::to_string(i) + " (" + points_topic + "): tf in the bag cannot place \"" +
                     cloud.header.frame_id + "\" in \"" + base_frame + "\": " + e.what());
    }
    perception::DepthFrame f = DepthFrameFromCloud(cloud, k, IsometryFromTransform(X.transform));
    f.metadata["bag"] = bag_path;
    f.metadata["bag_frame"] = static_cast<int>(i);
    f.metadata["camera_frame"] = cloud.header.frame_id;
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace declutter::control
