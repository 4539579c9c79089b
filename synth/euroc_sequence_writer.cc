#include "synth/euroc_sequence_writer.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "core/io/atomic_file.h"
#include "core/util/error.h"
#include "synth/background_png_writer.h"
#include "synth/pixel_rays.h"
#include "synth/renderer.h"
#include "synth/synthetic_config.h"

namespace stereovo {

namespace {

// The shortest text that reads back as the same double.
std::string Shortest(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

// As EuRoC's YAML files write numbers: integral values with ".0" (1.0, 0.0).
std::string YamlNumber(double v) {
  std::string s = Shortest(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string YamlList(std::initializer_list<double> values) {
  std::string out = "[";
  for (const double v : values) out += (out.size() > 1 ? ", " : "") + YamlNumber(v);
  return out + "]";
}

// "T_BS:" with the 4x4 matrix in EuRoC's layout: one row a line, the rows after the first
// indented under it, a leading minus sign in the indentation.
std::string FormatTBS(const Pose& T) {
  const Eigen::Matrix4d M = T.matrix();
  std::string out = "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    if (r > 0) out += std::signbit(M(r, 0)) ? ",\n        " : ",\n         ";
    for (int c = 0; c < 4; ++c) out += (c > 0 ? ", " : "") + YamlNumber(M(r, c));
  }
  return out + "]\n";
}

}  // namespace

Pose EurocWorldFromSynthetic() {
  Pose T = Pose::Identity();
  // p_R = (x, z, -y) of p_W.
  T.linear() << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0;
  return T;
}

std::vector<int64_t> EurocTimestamps(int frames, double rate_hz) {
  const int64_t step = std::llround(1e9 / rate_hz);
  std::vector<int64_t> t(std::max(frames, 0));
  for (int i = 0; i < frames; ++i) t[i] = kEurocFirstTimestampNs + i * step;
  return t;
}

std::string FormatEurocCameraYaml(const RadtanCamera& c, const Pose& T_BS, double rate_hz,
                                  const std::string& comment) {
  std::string out = "%YAML:1.0\n";
  out += "# General sensor definitions.\n";
  out += "sensor_type: camera\n";
  out += "comment: " + comment + "\n\n";
  out += "# Sensor extrinsics wrt. the body-frame.\n";
  out += FormatTBS(T_BS) + "\n";
  out += "# Camera specific definitions.\n";
  out += "rate_hz: " + Shortest(rate_hz) + "\n";
  out += "resolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]\n";
  out += "camera_model: pinhole\n";
  out += "intrinsics: " + YamlList({c.fx, c.fy, c.cx, c.cy}) + " #fu, fv, cu, cv\n";
  out += "distortion_model: radial-tangential\n";
  out += "distortion_coefficients: " + YamlList({c.k1, c.k2, c.p1, c.p2}) + "\n";
  return out;
}

std::string FormatEurocImageList(const std::vector<int64_t>& timestamps_ns) {
  std::string out = "#timestamp [ns],filename\n";
  for (const int64_t t : timestamps_ns) {
    const std::string s = std::to_string(t);
    out += s + "," + s + ".png\n";
  }
  return out;
}

std::string FormatEurocGroundTruth(const std::vector<int64_t>& t, const std::vector<Pose>& T_R_B) {
  if (t.size() != T_R_B.size()) {
    ThrowInputError("ground truth", 0, "one timestamp per pose is needed");
  }
  std::string out =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad "
      "s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m "
      "s^-2], b_a_RS_S_z [m s^-2]\n";
  const size_t n = T_R_B.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T_R_B[i].translation();
    Eigen::Quaterniond q(T_R_B[i].linear());
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    // Central differences; one-sided at the ends.
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (n > 1) {
      const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
      v = (T_R_B[b].translation() - T_R_B[a].translation()) / (1e-9 * (t[b] - t[a]));
    }
    out += std::to_string(t[i]);
    for (const double x : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z()}) {
      out += "," + Shortest(x);
    }
    out += ",0,0,0,0,0,0\n";
  }
  return out;
}

SyntheticSequenceInfo WriteSyntheticEurocSequence(const std::string& root,
                                                  const SyntheticSequenceOptions& options,
                                                  const std::function<void(int, int)>& progress) {
  ValidateSyntheticOptions(options);
  if (options.format != SyntheticFormat::kEuroc) {
    throw InputError("WriteSyntheticEurocSequence: the options are not of the euroc format");
  }
  const std::vector<Pose> poses = SyntheticSequencePoses(options);
  const SyntheticRig rig = options.euroc.rig.WithDistortion(options.euroc.distortion);
  SyntheticSequenceInfo info;
  info.sequence_dir = root + "/" + options.SequenceName();
  const std::string mav = info.sequence_dir + "/mav0";
  info.poses_path = mav + "/state_groundtruth_estimate0/data.csv";
  info.frames = static_cast<int>(poses.size());
  const std::string cam_dirs[2] = {mav + "/cam0", mav + "/cam1"};
  for (const std::string& dir : cam_dirs) CreateFolders(dir + "/data");
  CreateFolders(mav + "/state_groundtruth_estimate0");
  CheckWritable(mav + "/body.yaml");

  const std::vector<int64_t> stamps = EurocTimestamps(info.frames, rig.rate_hz);
  const char* distortion = ToName(options.euroc.distortion);
  WriteFileAtomically(mav + "/body.yaml",
                      "%YAML:1.0\ncomment: stereovo synthetic rig (EuRoC VI-Sensor-like, no IMU; "
                      "the body frame is EuRoC's IMU frame)\n");
  const RadtanCamera* cams[2] = {&rig.cam0, &rig.cam1};
  const Pose* T_BS[2] = {&rig.T_body_cam0, &rig.T_body_cam1};
  for (int k = 0; k < 2; ++k) {
    const std::string comment = "stereovo synthetic cam" + std::to_string(k) +
                                " (EuRoC VI-Sensor-like, distortion " + distortion + ")";
    WriteFileAtomically(cam_dirs[k] + "/sensor.yaml",
                        FormatEurocCameraYaml(*cams[k], *T_BS[k], rig.rate_hz, comment));
    WriteFileAtomically(cam_dirs[k] + "/data.csv", FormatEurocImageList(stamps));
  }
  WriteFileAtomically(mav + "/state_groundtruth_estimate0/sensor.yaml",
                      "%YAML:1.0\n# General sensor definitions.\nsensor_type: visual-inertial\n"
                      "comment: exact synthetic ground truth of the body pose.\n\n"
                      "# Sensor extrinsics wrt. the body-frame.\n" +
                          FormatTBS(Pose::Identity()));

  const SyntheticWorld world = SyntheticSequenceWorld(options, poses);
  const auto start = std::chrono::steady_clock::now();
  const PixelRays rays0(rig.cam0), rays1(rig.cam1);
  const Pose T_cam0_cam1 = rig.T_cam0_cam1();
  // cam1's images may be taken after cam0's (synth.right_time_offset_ms); both keep cam0's
  // timestamps, so that nothing in the data states the offset.
  const RightCameraError& cam1_timing = options.right_error;
  // Frame i's PNGs are encoded while frame i + 1 renders.
  BackgroundPngWriter writer(options.png_compression);
  for (int i = 0; i < info.frames; ++i) {
    const Pose T_w_cam0_at_cam1_image =
        cam1_timing.LeftPoseAtRightImage(poses, i, 1.0 / rig.rate_hz);
    StereoImages images = RenderRigPair(world, rays0, rays1, T_cam0_cam1, poses[i], i,
                                        options.image, i > 0 ? &poses[i - 1] : nullptr,
                                        cam1_timing.time_offset_ms, &T_w_cam0_at_cam1_image);
    const std::string file = "/data/" + std::to_string(stamps[i]) + ".png";
    writer.Write({{cam_dirs[0] + file, std::move(images.left)},
                  {cam_dirs[1] + file, std::move(images.right)}});
    if (progress && i > 0) progress(i, info.frames);
  }
  writer.Finish();
  if (progress && info.frames > 0) progress(info.frames, info.frames);
  info.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Ground truth last, so that a complete file means a complete sequence.
  const Pose T_R_W = EurocWorldFromSynthetic();
  const Pose T_cam0_body = rig.T_body_cam0.inverse();
  std::vector<Pose> T_R_B;
  T_R_B.reserve(poses.size());
  for (const Pose& T_W_cam0 : poses) T_R_B.push_back(T_R_W * T_W_cam0 * T_cam0_body);
  WriteFileAtomically(info.poses_path, FormatEurocGroundTruth(stamps, T_R_B));
  return info;
}

}  // namespace stereovo
