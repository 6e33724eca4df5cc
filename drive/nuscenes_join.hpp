// Joining the nuScenes tables (nuscenes_tables.hpp) into scenes, one step
// per function, in the order NuScenesDrive::Load calls them: scenes and their
// sample chains, the check that every sample is on one, annotations onto
// their samples, camera frames and ego poses onto their scenes, then each
// scene's frames in time order with the per-camera index. Every dangling
// token or inconsistent record throws DriveError naming file, record and
// field. Internal to mapunc_drive.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "drive/nuscenes_drive.hpp"
#include "drive/nuscenes_tables.hpp"

namespace mapunc::drive {

/// Where a sample sits: its scene's index and its place in the scene's chain.
struct SamplePosition {
  size_t scene = 0;
  size_t sample = 0;
};
using SamplePositions = std::unordered_map<std::string, SamplePosition>;  // by sample token

/// Scenes in table order, each with its samples found by following the chain
/// from first_sample_token to last_sample_token; *positions gets every sample reached.
std::vector<SceneInfo> JoinScenesAndSampleChains(const NuScenesTables& t,
                                                 SamplePositions* positions);

/// A sample that no scene chain reaches is an inconsistent table.
void CheckEverySampleIsOnItsSceneChain(const NuScenesTables& t, const SamplePositions& positions);

/// Each annotation, with its instance's category and its visibility, onto its sample.
void AttachAnnotations(const NuScenesTables& t, const SamplePositions& positions,
                       std::vector<SceneInfo>* scenes);

/// sample_data: the six rig cameras' frames (other channels warned about once
/// and ignored; other modalities skipped) with their calibration and ego pose,
/// and every distinct ego pose, onto the scene of their sample. Image paths
/// are made absolute under `root`.
void AttachCameraFramesAndEgoPoses(const NuScenesTables& t, const SamplePositions& positions,
                                   const std::filesystem::path& root,
                                   std::vector<SceneInfo>* scenes);

/// Camera frames by time (then camera), ego poses by time; the scene's rig
/// from each camera's first frame and the per-camera frame index.
void OrderAndIndexCameraFrames(std::vector<SceneInfo>* scenes);

}  // namespace mapunc::drive
