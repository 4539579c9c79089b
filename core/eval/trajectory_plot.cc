#include "core/eval/trajectory_plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/io/atomic_file.h"
#include "core/io/png_image.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kShift = 4;  // sub-pixel bits for anti-aliased polylines
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kText(40, 40, 40);
const cv::Scalar kGrid(232, 232, 232);
const cv::Scalar kFrame(120, 120, 120);

// Text sizes scale with the image height (defaults tuned for 800 px).
struct Style {
  double scale = 1.0;
  double tick_font() const { return 0.5 * scale; }
  double label_font() const { return 0.6 * scale; }
  double title_font() const { return 0.75 * scale; }
  int thin() const { return std::max(1, static_cast<int>(std::lround(scale))); }
  int px(double v) const { return static_cast<int>(std::lround(v * scale)); }
};

// Linear map from data coordinates to a pixel rectangle (y up).
struct Frame {
  cv::Rect rect;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  cv::Point2d ToPixel(double x, double y) const {
    return {rect.x + (x - x0) / (x1 - x0) * rect.width,
            rect.y + rect.height - (y - y0) / (y1 - y0) * rect.height};
  }
};

cv::Point Fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

// 1, 2 or 5 times a power of ten, close to `raw`.
double NiceStep(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}

std::string FormatTick(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

cv::Size TextSize(const std::string& text, double font, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, font, thickness, &baseline);
}

// Draws text with its anchor at (x, y): align_x 0 left, 0.5 centre, 1 right; y is the baseline.
void PutText(cv::Mat* img, const std::string& text, double x, double y, double font,
             const cv::Scalar& color, int thickness, double align_x = 0.0) {
  const cv::Size size = TextSize(text, font, thickness);
  cv::putText(*img, text,
              cv::Point(static_cast<int>(std::lround(x - align_x * size.width)),
                        static_cast<int>(std::lround(y))),
              kFont, font, color, thickness, cv::LINE_AA);
}

// Text rotated by 90 degrees (reading bottom to top), centred on (cx, cy).
void PutVerticalText(cv::Mat* img, const std::string& text, int cx, int cy, double font,
                     const cv::Scalar& color, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, font, thickness, &baseline);
  cv::Mat patch(size.height + baseline + 4, size.width + 4, img->type(), kWhite);
  cv::putText(patch, text, cv::Point(2, size.height + 2), kFont, font, color, thickness,
              cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(patch, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(cx - rotated.cols / 2, cy - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, img->cols, img->rows);
  if (clipped.area() == 0) return;
  rotated(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height))
      .copyTo((*img)(clipped));
}

void DrawAxes(cv::Mat* img, const Frame& f, double x_step, double y_step,
              const std::string& x_label, const std::string& y_label, const std::string& title,
              const Style& st) {
  const cv::Rect& r = f.rect;
  const int t = st.thin();
  int widest_y_tick = 0;
  for (double x = std::ceil(f.x0 / x_step) * x_step; x <= f.x1 + 1e-9 * x_step; x += x_step) {
    const int px = static_cast<int>(std::lround(f.ToPixel(x, f.y0).x));
    cv::line(*img, {px, r.y}, {px, r.y + r.height}, kGrid, t);
    cv::line(*img, {px, r.y + r.height}, {px, r.y + r.height + st.px(5)}, kFrame, t);
    PutText(img, FormatTick(x, x_step), px, r.y + r.height + st.px(22), st.tick_font(), kText, t,
            0.5);
  }
  for (double y = std::ceil(f.y0 / y_step) * y_step; y <= f.y1 + 1e-9 * y_step; y += y_step) {
    const int py = static_cast<int>(std::lround(f.ToPixel(f.x0, y).y));
    cv::line(*img, {r.x, py}, {r.x + r.width, py}, kGrid, t);
    cv::line(*img, {r.x - st.px(5), py}, {r.x, py}, kFrame, t);
    const std::string label = FormatTick(y, y_step);
    widest_y_tick = std::max(widest_y_tick, TextSize(label, st.tick_font(), t).width);
    PutText(img, label, r.x - st.px(9), py + st.px(5), st.tick_font(), kText, t, 1.0);
  }
  cv::rectangle(*img, r, kFrame, t);
  PutText(img, x_label, r.x + r.width / 2.0, r.y + r.height + st.px(50), st.label_font(), kText, t,
          0.5);
  PutVerticalText(img, y_label, r.x - widest_y_tick - st.px(30), r.y + r.height / 2,
                  st.label_font(), kText, t);
  PutText(img, title, r.x + r.width / 2.0, r.y - st.px(16), st.title_font(), kBlack, t + 1, 0.5);
}

enum class Marker { kNone, kCircle, kSquare, kLineAndDot };

void DrawMarker(cv::Mat* img, const cv::Point2d& p, Marker marker, const cv::Scalar& color,
                const Style& st, bool filled = false) {
  const int thick = filled ? cv::FILLED : st.thin() + 1;
  if (marker == Marker::kCircle || marker == Marker::kLineAndDot) {
    const int radius = st.px(marker == Marker::kLineAndDot ? 4.5 : 7) << kShift;
    cv::circle(*img, Fixed(p), radius, color, thick, cv::LINE_AA, kShift);
  } else if (marker == Marker::kSquare) {
    const double h = 6.5 * st.scale;
    cv::rectangle(*img, Fixed(p - cv::Point2d(h, h)), Fixed(p + cv::Point2d(h, h)), color, thick,
                  cv::LINE_AA, kShift);
  }
}

// A thin dashed line from a to b with a small ring at each end, white inside so that it shows on
// the series' own line: a loop in the top view (after a correction, its two ends are close).
void DrawLoopLine(cv::Mat* img, const cv::Point2d& a, const cv::Point2d& b, const cv::Scalar& color,
                  const Style& st) {
  const double length = cv::norm(b - a);
  const double dash = 6.0 * st.scale;
  const double period = dash + 4.0 * st.scale;
  const cv::Point2d dir = length > 0.0 ? (b - a) / length : cv::Point2d(0.0, 0.0);
  for (double s = 0.0; s < length; s += period) {
    const cv::Point2d end = a + dir * std::min(s + dash, length);
    cv::line(*img, Fixed(a + dir * s), Fixed(end), color, st.thin(), cv::LINE_AA, kShift);
  }
  const int radius = st.px(3.5) << kShift;
  for (const cv::Point2d& end : {a, b}) {
    cv::circle(*img, Fixed(end), radius, kWhite, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(*img, Fixed(end), radius, color, st.thin(), cv::LINE_AA, kShift);
  }
}

struct LegendEntry {
  std::string label;
  cv::Scalar color;
  bool line = true;
  Marker marker = Marker::kNone;
  bool loop_line = false;  // the sample is DrawLoopLine's (then `line` and `marker` are unused)
};

// Draws the legend in the corner of the plot that covers the fewest of `points`.
void DrawLegend(cv::Mat* img, const cv::Rect& plot, const std::vector<LegendEntry>& entries,
                const std::vector<cv::Point2d>& points, const Style& st) {
  if (entries.empty()) return;
  const int t = st.thin();
  const int row = st.px(24);
  const int sample = st.px(34);
  const int pad = st.px(10);
  int text_w = 0;
  for (const LegendEntry& e : entries) {
    text_w = std::max(text_w, TextSize(e.label, st.tick_font(), t).width);
  }
  const cv::Size size(pad * 3 + sample + text_w, pad * 2 + row * static_cast<int>(entries.size()));
  const int inset = st.px(10);
  const cv::Point corners[4] = {
      {plot.x + inset, plot.y + inset},
      {plot.x + plot.width - inset - size.width, plot.y + inset},
      {plot.x + inset, plot.y + plot.height - inset - size.height},
      {plot.x + plot.width - inset - size.width, plot.y + plot.height - inset - size.height}};
  cv::Rect best;
  size_t best_count = std::numeric_limits<size_t>::max();
  for (const cv::Point& c : corners) {
    const cv::Rect box(c, size);
    size_t count = 0;
    for (const cv::Point2d& p : points) count += box.contains(cv::Point(p)) ? 1 : 0;
    if (count < best_count) {
      best_count = count;
      best = box;
    }
  }
  cv::rectangle(*img, best, kWhite, cv::FILLED);
  cv::rectangle(*img, best, cv::Scalar(190, 190, 190), t);
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = best.y + pad + row * (i + 0.5);
    const cv::Point2d a(best.x + pad, cy);
    const cv::Point2d b(best.x + pad + sample, cy);
    if (e.loop_line) {
      DrawLoopLine(img, a, b, e.color, st);
    } else if (e.line) {
      cv::line(*img, Fixed(a), Fixed(b), e.color, t + 1, cv::LINE_AA, kShift);
    }
    if (!e.loop_line && e.marker != Marker::kNone) {
      DrawMarker(img, (a + b) * 0.5, e.marker, e.color, st, e.marker == Marker::kLineAndDot);
    }
    PutText(img, e.label, b.x + pad, cy + st.px(5), st.tick_font(), kText, t);
  }
}

void DrawPolyline(cv::Mat* img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color,
                  int thickness) {
  if (pts.size() < 2) return;
  std::vector<cv::Point> fixed;
  fixed.reserve(pts.size());
  for (const cv::Point2d& p : pts) fixed.push_back(Fixed(p));
  cv::polylines(*img, fixed, false, color, thickness, cv::LINE_AA, kShift);
}

void DrawTopView(cv::Mat* img, const cv::Rect& rect, const std::vector<Pose>& gt,
                 const std::vector<PlotSeries>& estimates, const Style& st) {
  std::vector<std::vector<Pose>> curves{gt};
  for (const PlotSeries& s : estimates) curves.push_back(s.poses);
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double z_min = x_min, z_max = -x_min;
  for (const auto& c : curves) {
    for (const Pose& T : c) {
      const Eigen::Vector3d p = T.translation();
      if (!std::isfinite(p.x()) || !std::isfinite(p.z())) continue;
      x_min = std::min(x_min, p.x());
      x_max = std::max(x_max, p.x());
      z_min = std::min(z_min, p.z());
      z_max = std::max(z_max, p.z());
    }
  }
  if (!std::isfinite(x_min)) x_min = x_max = z_min = z_max = 0.0;
  // Equal scaling: the larger extent (plus a margin) sets metres per pixel for both axes.
  const double extent = std::max({x_max - x_min, z_max - z_min, 1.0}) * 1.08;
  const double m_per_px = std::max(extent / rect.width, extent / rect.height);
  const double half_w = 0.5 * rect.width * m_per_px;
  const double half_h = 0.5 * rect.height * m_per_px;
  Frame f;
  f.rect = rect;
  f.x0 = 0.5 * (x_min + x_max) - half_w;
  f.x1 = 0.5 * (x_min + x_max) + half_w;
  f.y0 = 0.5 * (z_min + z_max) - half_h;
  f.y1 = 0.5 * (z_min + z_max) + half_h;
  const double step = NiceStep(st.px(110) * m_per_px);
  DrawAxes(img, f, step, step, "x [m]", "z [m]", "Trajectory (top view)", st);

  std::vector<cv::Point2d> all_points;
  std::vector<LegendEntry> legend;
  // The ground truth goes underneath and wider, so that an estimate lying on it still shows both.
  std::vector<std::vector<cv::Point2d>> pixel_curves(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    for (const Pose& T : curves[c]) {
      const Eigen::Vector3d p = T.translation();
      if (!std::isfinite(p.x()) || !std::isfinite(p.z())) continue;
      pixel_curves[c].push_back(f.ToPixel(p.x(), p.z()));
    }
    all_points.insert(all_points.end(), pixel_curves[c].begin(), pixel_curves[c].end());
  }
  for (size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar color = c == 0 ? kBlack : SeriesColor(c - 1);
    DrawPolyline(img, pixel_curves[c], color, c == 0 ? st.thin() + 3 : st.thin() + 1);
  }
  for (size_t i = 0; i < estimates.size(); ++i) {
    for (const auto& [a, b] : estimates[i].loops) {
      const Eigen::Vector3d pa = estimates[i].poses[a].translation();
      const Eigen::Vector3d pb = estimates[i].poses[b].translation();
      if (!std::isfinite(pa.x()) || !std::isfinite(pa.z()) || !std::isfinite(pb.x()) ||
          !std::isfinite(pb.z())) {
        continue;
      }
      DrawLoopLine(img, f.ToPixel(pa.x(), pa.z()), f.ToPixel(pb.x(), pb.z()), SeriesColor(i), st);
    }
  }
  for (size_t c = 0; c < curves.size(); ++c) {
    if (pixel_curves[c].empty()) continue;
    const cv::Scalar color = c == 0 ? kBlack : SeriesColor(c - 1);
    DrawMarker(img, pixel_curves[c].front(), Marker::kCircle, color, st);
    DrawMarker(img, pixel_curves[c].back(), Marker::kSquare, color, st);
  }
  legend.push_back({"ground truth", kBlack, true, Marker::kNone});
  for (size_t i = 0; i < estimates.size(); ++i) {
    legend.push_back({estimates[i].label, SeriesColor(i), true, Marker::kNone});
    const size_t loops = estimates[i].loops.size();
    if (loops > 0) {
      legend.push_back({std::to_string(loops) + (loops == 1 ? " loop" : " loops"), SeriesColor(i),
                        false, Marker::kNone, true});
    }
  }
  const cv::Scalar mark_color(90, 90, 90);
  legend.push_back({"start", mark_color, false, Marker::kCircle});
  legend.push_back({"end", mark_color, false, Marker::kSquare});
  DrawLegend(img, rect, legend, all_points, st);
}

void CheckLoopIndices(const PlotSeries& series) {
  const int n = static_cast<int>(series.poses.size());
  for (const auto& [a, b] : series.loops) {
    if (a < 0 || a >= n || b < 0 || b >= n) {
      throw InputError("plot series '" + series.label + "': loop (" + std::to_string(a) + ", " +
                       std::to_string(b) + ") is outside its " + std::to_string(n) + " poses");
    }
  }
}

void DrawErrorPanel(cv::Mat* img, const cv::Rect& rect, const std::vector<PlotSeries>& estimates,
                    const Style& st) {
  double len_max = 0.0;
  double err_max = 0.0;
  for (const PlotSeries& s : estimates) {
    for (const KittiLengthError& le : s.per_length) {
      if (le.segments == 0 || !std::isfinite(le.t_err)) continue;
      len_max = std::max(len_max, le.length_m);
      err_max = std::max(err_max, le.t_err * 100.0);
    }
  }
  const bool empty = len_max == 0.0;
  Frame f;
  f.rect = rect;
  const double x_step = NiceStep((empty ? 800.0 : len_max) / 6.0);
  f.x0 = 0.0;
  f.x1 = (std::floor((empty ? 800.0 : len_max) / x_step) + 1.0) * x_step;
  const double y_step = NiceStep((err_max > 0.0 ? err_max : 1.0) / 5.0);
  f.y0 = 0.0;
  f.y1 = (std::floor((err_max > 0.0 ? err_max : 1.0) * 1.1 / y_step) + 1.0) * y_step;
  DrawAxes(img, f, x_step, y_step, "segment length [m]", "translation error [%]",
           "Translation error vs segment length", st);
  if (empty) {
    PutText(img, "no segments: the trajectory is shorter than the shortest segment length",
            rect.x + rect.width / 2.0, rect.y + rect.height / 2.0, st.tick_font(), kText, st.thin(),
            0.5);
    return;
  }
  std::vector<cv::Point2d> all_points;
  std::vector<LegendEntry> legend;
  for (size_t i = 0; i < estimates.size(); ++i) {
    std::vector<cv::Point2d> pts;
    for (const KittiLengthError& le : estimates[i].per_length) {
      if (le.segments == 0 || !std::isfinite(le.t_err)) continue;
      pts.push_back(f.ToPixel(le.length_m, le.t_err * 100.0));
    }
    DrawPolyline(img, pts, SeriesColor(i), st.thin() + 1);
    for (const cv::Point2d& p : pts)
      DrawMarker(img, p, Marker::kLineAndDot, SeriesColor(i), st, true);
    all_points.insert(all_points.end(), pts.begin(), pts.end());
    legend.push_back({estimates[i].label, SeriesColor(i), true, Marker::kLineAndDot});
  }
  DrawLegend(img, rect, legend, all_points, st);
}

}  // namespace

void TrajectoryPlotOptions::Validate() const {
  if (width < 600 || height < 300 || width > 10000 || height > 10000) {
    throw InputError("plot size must be between 600x300 and 10000x10000 pixels, got " +
                     std::to_string(width) + "x" + std::to_string(height));
  }
}

cv::Scalar SeriesColor(size_t index) {
  static const cv::Scalar kColors[] = {
      {40, 39, 214},    // red
      {180, 119, 31},   // blue
      {44, 160, 44},    // green
      {14, 127, 255},   // orange
      {189, 103, 148},  // purple
      {207, 190, 23},   // cyan
      {75, 86, 140},    // brown
      {194, 119, 227},  // pink
  };
  return kColors[index % (sizeof(kColors) / sizeof(kColors[0]))];
}

cv::Mat RenderTrajectoryPlot(const std::vector<Pose>& gt, const std::vector<PlotSeries>& estimates,
                             const TrajectoryPlotOptions& options) {
  options.Validate();
  for (const PlotSeries& s : estimates) CheckLoopIndices(s);
  Style st;
  st.scale = std::min(options.height / 800.0, options.width / 1600.0 * 1.25);
  cv::Mat img(options.height, options.width, CV_8UC3, kWhite);
  int top = st.px(60);
  if (!options.title.empty()) {
    PutText(&img, options.title, options.width / 2.0, st.px(34), st.title_font() * 1.1, kBlack,
            st.thin() + 1, 0.5);
    top += st.px(34);
  }
  const int half = options.width / 2;
  const int left = st.px(100);
  const int right = st.px(30);
  const int bottom = st.px(75);
  const cv::Rect left_rect(left, top, half - left - right, options.height - top - bottom);
  const cv::Rect right_rect(half + left, top, options.width - half - left - right,
                            options.height - top - bottom);
  DrawTopView(&img, left_rect, gt, estimates, st);
  DrawErrorPanel(&img, right_rect, estimates, st);
  return img;
}

void WritePlotImage(const std::string& path, const cv::Mat& image) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png") {
    ThrowInputError(path, 0,
                    ext.empty() ? "plot file needs the extension .png"
                                : "plot files are written as PNG: use the extension .png, not '" +
                                      std::filesystem::path(path).extension().string() + "'");
  }
  WriteFileAtomically(path, EncodePng(image, 1));
}

}  // namespace stereovo
