#pragma once
/// @file
/// How an episode's seed seeds its sensor noise, shared by `declutter run` (SimBackend) and
/// `declutter sim-bridge` (the same world behind ROS), so that the k-th frame the bridge publishes
/// for `--seed S` is the k-th frame of `declutter run --seed S`.

#include <cstdint>

namespace declutter::tools {

/// Seed of the synthetic Kinect's noise generator in an episode of seed `episode_seed`.
inline std::uint64_t EpisodeKinectSeed(std::uint64_t episode_seed) { return episode_seed ^ 0x6b696e656374ull; }

}  // namespace declutter::tools
