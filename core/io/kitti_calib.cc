#include "core/io/kitti_calib.h"

#include <map>
#include <string>
#include <vector>

#include "core/config/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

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
      ThrowInputError(
          path, line_no,
          label + " must have 12 numbers (a 3x4 matrix), found " + std::to_string(values.size()));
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
  cam.right_cx_offset = p1[2] - p0[2];
  cam.Validate(path);
  return cam;
}

}  // namespace stereovo
