#include "core/camera.h"

#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/text_parsing.h"

namespace stereovo {

void StereoCamera::Validate(const std::string& source) const {
  auto fail = [&](const std::string& what) { ThrowInputError(source, 0, what); };
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    fail("focal length must be positive (fx = " + std::to_string(fx) +
         ", fy = " + std::to_string(fy) + ")");
  }
  if (!(baseline > 0.0) || !std::isfinite(baseline)) {
    fail("stereo baseline must be positive (P1[0,3] must be negative); got baseline " +
         std::to_string(baseline) + " m");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("principal point is not finite");
  if (width > 0 && height > 0 && (cx < 0.0 || cy < 0.0 || cx >= width || cy >= height)) {
    std::ostringstream msg;
    msg << "principal point (" << cx << ", " << cy << ") lies outside the " << width << "x"
        << height << " image";
    fail(msg.str());
  }
}

Eigen::Vector2d StereoCamera::Project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d StereoCamera::ProjectStereo(const Eigen::Vector3d& p) const {
  const double inv_z = 1.0 / p.z();
  const double u = fx * p.x() * inv_z + cx;
  return {u, fy * p.y() * inv_z + cy, u - fx * baseline * inv_z};
}

Eigen::Vector3d StereoCamera::BackProject(double u, double v, double depth) const {
  return {(u - cx) / fx * depth, (v - cy) / fy * depth, depth};
}

StereoCamera LoadKittiCalib(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::map<std::string, std::vector<double>> matrices;
  std::map<std::string, int> line_of;
  int unlabeled = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    if (tokens.empty()) continue;
    std::string label;
    if (!tokens.front().empty() && tokens.front().back() == ':') {
      label = tokens.front().substr(0, tokens.front().size() - 1);
      tokens.erase(tokens.begin());
    } else {
      label = "P" + std::to_string(unlabeled++);
    }
    const bool needed = label == "P0" || label == "P1";
    std::vector<double> values;
    std::string bad;
    if (!ParseNumbers(tokens, &values, &bad)) {
      if (needed) ThrowInputError(path, line_no, label + ": not a number: '" + bad + "'");
      continue;  // other entries (Tr, R_rect, ...) are not used here
    }
    if (needed && values.size() != 12) {
      ThrowInputError(path, line_no, label + " must have 12 numbers (a 3x4 matrix), found " +
                                         std::to_string(values.size()));
    }
    matrices[label] = values;
    line_of[label] = line_no;
  }
  for (const char* label : {"P0", "P1"}) {
    if (!matrices.count(label)) ThrowInputError(path, 0, std::string("no ") + label + " line");
  }
  const std::vector<double>& p0 = matrices["P0"];
  const std::vector<double>& p1 = matrices["P1"];
  StereoCamera cam;
  cam.fx = p0[0];
  cam.fy = p0[5];
  cam.cx = p0[2];
  cam.cy = p0[6];
  if (!(p0[0] > 0.0) || !(p0[5] > 0.0)) {
    ThrowInputError(path, line_of["P0"], "P0: focal length must be positive");
  }
  if (!(p1[0] > 0.0)) ThrowInputError(path, line_of["P1"], "P1: focal length must be positive");
  if (!(p1[3] < 0.0)) {
    ThrowInputError(path, line_of["P1"],
                    "P1[0,3] must be negative (-fx * baseline); found " + std::to_string(p1[3]) +
                        ", so there is no stereo baseline");
  }
  cam.baseline = -p1[3] / p1[0];
  cam.Validate(path);
  return cam;
}

}  // namespace stereovo
