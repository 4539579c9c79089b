#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/geometry/camera.h"
#include "synth/courtyard.h"
#include "synth/flight_trajectory.h"
#include "synth/highway.h"
#include "synth/renderer.h"
#include "synth/right_camera_error.h"
#include "synth/synthetic_rig.h"
#include "synth/trajectory.h"
#include "synth/world.h"
#include "core/util/enum_names.h"

namespace stereovo {

// The layout of a synthetic sequence on disk: KITTI odometry (a rectified pair, a street drive)
// or EuRoC/ASL (a raw EuRoC-like rig flying through a courtyard).
enum class SyntheticFormat { kKitti, kEuroc };
constexpr std::array<EnumName<SyntheticFormat>, 2> EnumNames(SyntheticFormat) {
  return {{{SyntheticFormat::kKitti, "kitti"}, {SyntheticFormat::kEuroc, "euroc"}}};
}

// The world of a KITTI-layout sequence (synth.scene, --scene): a street with buildings, trees
// and parked cars, or a highway through open country (HighwayWorld).
enum class SyntheticSceneKind { kStreet, kHighway };
constexpr std::array<EnumName<SyntheticSceneKind>, 2> EnumNames(SyntheticSceneKind) {
  return {{{SyntheticSceneKind::kStreet, "street"}, {SyntheticSceneKind::kHighway, "highway"}}};
}

// What only the EuRoC-layout sequences use.
struct SyntheticEurocOptions {
  // The rig's coefficients, or zeros (rendered and written) for kNone; everything else of the
  // two renders is the same.
  SyntheticDistortion distortion = SyntheticDistortion::kRadtan;
  SyntheticRig rig = SyntheticRig::EurocLike();  // with its distortion coefficients
  CourtyardOptions courtyard;                    // the world of the built-in flight
  FlightTrajectoryOptions flight;
  // Nothing in the courtyard comes closer than this to the loop of the flight (m).
  double clearance = 1.0;
  // Throws InputError naming the synth.* key of the bad field.
  void Validate() const;
};

// Everything that defines a synthetic sequence. Same options (and seed) => bit-identical output.
struct SyntheticSequenceOptions {
  static constexpr int kDefaultFrames = 300;
  SyntheticFormat format = SyntheticFormat::kKitti;
  SyntheticSceneKind scene = SyntheticSceneKind::kStreet;  // kitti only
  // Frames to render; -1: kDefaultFrames, or the whole trajectory file when one is given.
  int frames = -1;
  // Sequence folder name (and poses/NAME.txt for kitti); empty: the format's default, "00" for
  // kitti, "synthetic_euroc" for euroc (SequenceName()).
  std::string name;
  std::string trajectory_path;  // KITTI pose file to replay; empty: built-in drive
  // synth.png_compression, 0..9: zlib's compression level of the PNGs (EncodePng): 0 stores
  // them (no filtering, no compression, 468 KB per 1241x376 frame), 1 is the fastest (263 KB),
  // 4 to 9 give 226-228 KB on these noisy frames at 2 to 5 times the time of 1.
  int png_compression = 1;
  StereoCamera camera = DefaultCamera();  // kitti: the calibration written to calib.txt
  // How the rendered right camera differs from it (kitti); euroc: only its time offset (cam1's).
  RightCameraError right_error;
  // The street (kitti, and euroc with a trajectory file); world.seed is the seed of everything,
  // and the highway takes its seed, camera height and grid cell size from here too.
  SyntheticWorldOptions world;
  HighwayOptions highway;  // --scene highway
  SyntheticImageOptions image;
  SyntheticTrajectoryOptions trajectory;  // the built-in kitti drive
  SyntheticEurocOptions euroc;

  // KITTI 00-like: 1241x376, f = 718.856, principal point (607.1928, 185.2157), b = 0.54 m.
  static StereoCamera DefaultCamera();
  std::string SequenceName() const;
  // Throws InputError naming the key of the bad field, also of a field set away from its
  // default that the format or scene does not use (e.g. synth.fx or synth.max_speed for euroc,
  // synth.building_probability for the highway, synth.lanes for the street).
  void Validate() const;
};

}  // namespace stereovo
