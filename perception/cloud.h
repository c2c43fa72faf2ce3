#pragma once
/// @file
/// DepthFrame -> PCL point cloud, and PCD files. (PCL's point headers are heavy: include this header
/// only where clouds are made or consumed.)
///
///     pcl::PointCloud<pcl::PointXYZ> cloud;
///     perception::ToPointCloud(frame, {}, &cloud);            // organised, in the base frame B
///     perception::WritePcd("cloud.pcd", cloud);

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

#include "perception/depth_frame.h"

namespace declutter::perception {

/// How to turn a depth image into points.
struct CloudOptions {
  bool organized = true;   ///< true: width x height cloud, NaN points at invalid pixels (is_dense false);
                           ///< false: invalid pixels dropped (1-row cloud, is_dense true)
  bool base_frame = true;  ///< true: points in the robot base frame B (X_BC applied); false: camera frame C
};

/// Back-projects every pixel of `frame` (p_C = z ((u - cx)/fx, (v - cy)/fy, 1), then p_B = X_BC p_C)
/// into `*cloud`. PointT is pcl::PointXYZ, pcl::PointXYZRGB or pcl::PointXYZRGBA; the colour comes from
/// `frame.rgb` when present (white otherwise). If `pixel_index` is not null it receives, per point, the
/// pixel index v * width + u it came from (for looking up labels of an unorganised cloud). The cloud's
/// sensor origin and orientation are set to X_BC (identity in the camera frame). Throws BadInput if the
/// depth size does not match the intrinsics.
template <typename PointT>
void ToPointCloud(const DepthFrame& frame, const CloudOptions& options, pcl::PointCloud<PointT>* cloud,
                  std::vector<int>* pixel_index = nullptr);

/// Writes a cloud as a binary PCD file; throws Error if the file cannot be written.
template <typename PointT>
void WritePcd(const std::string& path, const pcl::PointCloud<PointT>& cloud);

}  // namespace declutter::perception
