#include "react/render/render.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace react::render {
namespace {

namespace fs = std::filesystem;

// Bounds that keep a mistaken option (or a corrupt record) from allocating gigabytes.
constexpr int kMaxFrameSide = 8192;                 // [px]
constexpr std::size_t kMaxVideoFrames = 1'000'000;  // 27 h at 10 fps
constexpr int kMinPlotWidth = 240;
constexpr int kMinPlotHeight = 160;
constexpr int kMaxPlotSide = 8192;

// OpenCV draws with fixed-point coordinates when given a shift: 4 bits (1/16 px) keep thin
// antialiased lines and small discs smooth instead of snapping them to whole pixels.
constexpr int kShift = 4;
constexpr double kSubpixel = 1 << kShift;
// Far-away points are clamped to this many pixels: OpenCV clips what lies outside the image, but
// its fixed-point arithmetic must not overflow.
constexpr double kMaxCoordinate = 1e6;

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kHeaderFontScale = 0.5;
constexpr double kLabelFontScale = 0.4;

constexpr Rgb kTextColour{20, 20, 20};
constexpr Rgb kRouteColour{120, 120, 120};
constexpr Rgb kGoalColour{0, 120, 0};
constexpr Rgb kMapBorderColour{150, 150, 150};
constexpr Rgb kCentreColour{110, 110, 110};
constexpr Rgb kPlotLineColour{31, 119, 180};
constexpr Rgb kChangeMarkerColour{255, 127, 14};
constexpr Rgb kGridLineColour{225, 225, 225};

// ---------------------------------------------------------------------------------------------
// Small helpers: colours, numbers, text.

cv::Scalar bgr(Rgb colour) { return cv::Scalar(colour.b, colour.g, colour.r); }

// `colour` moved towards white by `amount` in [0, 1] (trails and slot lines: present but quiet).
Rgb tint(Rgb colour, double amount) {
  const auto mix = [amount](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::lround(c + (255.0 - c) * amount));
  };
  return {mix(colour.r), mix(colour.g), mix(colour.b)};
}

// `colour` darkened by `factor` in [0, 1] (outlines, headings and labels).
Rgb shade(Rgb colour, double factor) {
  const auto dim = [factor](std::uint8_t c) { return static_cast<std::uint8_t>(c * factor); };
  return {dim(colour.r), dim(colour.g), dim(colour.b)};
}

// The colour of a cell value: free white, occupied dark grey, unknown light grey; the
// probabilities in between of a "scale" map shade from white to the occupied grey.
Rgb cell_colour(std::uint8_t value) {
  if (value == OccupancyGrid::kUnknown) return kUnknownColour;
  if (value >= OccupancyGrid::kOccupied) return kOccupiedColour;
  const double p = value / static_cast<double>(OccupancyGrid::kOccupied);
  const auto mix = [p](std::uint8_t free, std::uint8_t occupied) {
    return static_cast<std::uint8_t>(std::lround(free + (occupied - free) * p));
  };
  return {mix(kFreeColour.r, kOccupiedColour.r), mix(kFreeColour.g, kOccupiedColour.g),
          mix(kFreeColour.b, kOccupiedColour.b)};
}

std::string format(const char* pattern, double value) {
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), pattern, value);
  return text.data();
}

std::string time_label(TimeNs time) { return format("t = %.1f s", to_seconds(time)); }

bool finite(const Eigen::Vector2d& point) { return point.allFinite(); }

void put_text(cv::Mat& image, const std::string& text, cv::Point origin, double scale, Rgb colour,
              int thickness = 1) {
  cv::putText(image, text, origin, kFont, scale, bgr(colour), thickness, cv::LINE_AA);
}

// Text with a white halo, legible over the map, the trails and the other robots.
void put_label(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
               Rgb colour) {
  cv::putText(image, text, origin, kFont, scale, bgr(kFreeColour), 3, cv::LINE_AA);
  put_text(image, text, origin, scale, colour);
}

// The largest scale up to `scale` at which `text` fits in `max_width` pixels: a long scenario
// name shrinks the header line rather than running off the frame.
double fitted_scale(const std::string& text, double scale, int max_width) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  if (size.width <= max_width || size.width <= 0) return scale;
  return std::max(0.2, scale * max_width / size.width);
}

// A text line vertically centred in the band [top, top + height), starting at `left`.
void put_line(cv::Mat& image, const std::string& text, int left, int top, int height, double scale,
              Rgb colour) {
  const double fitted = fitted_scale(text, scale, image.cols - 2 * left);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, fitted, 1, &baseline);
  put_text(image, text, cv::Point(left, top + (height + size.height) / 2), fitted, colour);
}

// ---------------------------------------------------------------------------------------------
// Checking the input: every problem becomes one sentence, prefixed with the file by the caller.

std::optional<std::string> grid_problem(const OccupancyGrid& grid) {
  if (!std::isfinite(grid.resolution) || !(grid.resolution > 0.0)) {
    return "the grid's resolution " + format("%g", grid.resolution) + " must be finite and > 0";
  }
  if (grid.width == 0 || grid.height == 0) {
    return "the grid has zero size (" + std::to_string(grid.width) + " x " +
           std::to_string(grid.height) + " cells)";
  }
  const std::size_t cells = std::size_t{grid.width} * grid.height;
  if (cells > OccupancyGrid::kMaxCells) {
    return "the grid has " + std::to_string(cells) + " cells, more than " +
           std::to_string(OccupancyGrid::kMaxCells);
  }
  if (grid.cells.size() != cells) {
    return "the grid has " + std::to_string(grid.cells.size()) + " cell values for " +
           std::to_string(grid.width) + " x " + std::to_string(grid.height) + " cells";
  }
  if (!finite(grid.origin.position) || !std::isfinite(grid.origin.heading)) {
    return std::string("the grid's origin is not finite");
  }
  return std::nullopt;
}

std::optional<std::string> frame_options_problem(const RenderOptions& options) {
  if (!std::isfinite(options.pixels_per_metre) || !(options.pixels_per_metre > 0.0)) {
    return "pixels_per_metre " + format("%g", options.pixels_per_metre) + " must be finite and > 0";
  }
  if (options.margin_px < 0 || options.margin_px > kMaxFrameSide) {
    return "margin_px " + std::to_string(options.margin_px) + " must be in [0, " +
           std::to_string(kMaxFrameSide) + "]";
  }
  if (options.header_px < 0 || options.header_px > kMaxFrameSide) {
    return "header_px " + std::to_string(options.header_px) + " must be in [0, " +
           std::to_string(kMaxFrameSide) + "]";
  }
  if (!(options.trail_s >= 0.0 && options.trail_s <= 1e6)) {  // also refuses NaN
    return "trail_s " + format("%g", options.trail_s) + " must be in [0, 1e6]";
  }
  return std::nullopt;
}

// The map's extent in the frame [px, not rounded]; only meaningful for a valid grid.
Eigen::Vector2d map_extent_px(const OccupancyGrid& grid, const RenderOptions& options) {
  const double scale = grid.resolution * options.pixels_per_metre;
  return {grid.width * scale, grid.height * scale};
}

// Whole pixels covering `extent_px`: 80 cells of 0.05 m at 101 px/m are 404.00000000000006 px,
// which must not become 405.
int whole_pixels(double extent_px) { return static_cast<int>(std::ceil(extent_px - 1e-6)); }

// What every frame of a run needs: a valid grid, valid options, a sane frame size and snapshots
// in time order.
std::optional<std::string> frame_problem(const RunRecord& record, const RenderOptions& options) {
  if (auto problem = grid_problem(record.grid)) return problem;
  if (auto problem = frame_options_problem(options)) return problem;
  const Eigen::Vector2d extent = map_extent_px(record.grid, options);
  const double side = 2.0 * options.margin_px + options.header_px + extent.maxCoeff();
  if (!(side < kMaxFrameSide)) {
    return "a frame would be " + format("%.0f", extent.x() + 2.0 * options.margin_px) + " x " +
           format("%.0f", extent.y() + 2.0 * options.margin_px + options.header_px) +
           " pixels, more than " + std::to_string(kMaxFrameSide) +
           " per side (lower pixels_per_metre)";
  }
  return std::nullopt;
}

std::optional<std::string> record_problem(const RunRecord& record, const RenderOptions& options) {
  if (record.snapshots.empty()) return std::string("the run record has no snapshots");
  for (std::size_t i = 1; i < record.snapshots.size(); ++i) {
    if (record.snapshots[i].time < record.snapshots[i - 1].time) {
      return "snapshot " + std::to_string(i) + " is earlier than snapshot " +
             std::to_string(i - 1) + " (snapshots must be in time order)";
    }
  }
  return frame_problem(record, options);
}

Error file_error(const fs::path& file, const std::string& reason) {
  return Error{file.string() + ": " + reason};
}

// The directory a file goes into must exist: OpenCV's writers only say "cannot open".
std::optional<std::string> directory_problem(const fs::path& file) {
  const fs::path parent = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code error;
  if (!fs::is_directory(parent, error)) {
    return "the directory " + parent.string() + " does not exist or is not a directory";
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Frames.

// An image point in OpenCV's fixed-point convention: integer coordinates are pixel centres, so
// our pixel-area coordinates move by half a pixel.
cv::Point fixed_point(const Eigen::Vector2d& pixel) {
  const auto coordinate = [](double value) {
    return static_cast<int>(
        std::lround(std::clamp(value - 0.5, -kMaxCoordinate, kMaxCoordinate) * kSubpixel));
  };
  return {coordinate(pixel.x()), coordinate(pixel.y())};
}

// An image point at whole pixels (text origins, bounding boxes).
cv::Point whole_point(const Eigen::Vector2d& pixel) {
  return {static_cast<int>(std::lround(std::clamp(pixel.x(), -kMaxCoordinate, kMaxCoordinate))),
          static_cast<int>(std::lround(std::clamp(pixel.y(), -kMaxCoordinate, kMaxCoordinate)))};
}

int fixed_radius(double radius_px) {
  return static_cast<int>(std::lround(std::clamp(radius_px, 0.0, kMaxCoordinate) * kSubpixel));
}

// Draws the run's frames: the map background is rasterised once and copied into every frame.
class FrameRenderer {
 public:
  // The record and options must be valid (record_problem) and outlive the renderer.
  FrameRenderer(const RunRecord& record, const RenderOptions& options)
      : record_(record), options_(options), size_(frame_size(record.grid, options)) {
    background_ = cv::Mat(size_.height, size_.width, CV_8UC3, bgr(kFreeColour));
    draw_map();
    draw_route_and_goal();
  }

  FrameSize size() const { return size_; }

  // The frame of `snapshot` under the header line `header`.
  cv::Mat draw(const Snapshot& snapshot, const std::string& header) const {
    cv::Mat frame = background_.clone();
    draw_trails(frame, snapshot);
    for (const RobotSnapshot& robot : snapshot.robots) draw_plan_and_slot(frame, robot);
    if (snapshot.formation_id != 0) draw_centre(frame, snapshot.centre);
    for (const TrackedObstacle& obstacle : snapshot.obstacles) draw_obstacle(frame, obstacle);
    for (const RobotSnapshot& robot : snapshot.robots) draw_robot(frame, robot);
    put_line(frame, header, std::max(options_.margin_px, 4), 0, options_.header_px,
             kHeaderFontScale, kTextColour);
    return frame;
  }

 private:
  Eigen::Vector2d pixel(const Eigen::Vector2d& world) const {
    return to_pixel(record_.grid, world, options_);
  }
  double length_px(double metres) const { return metres * options_.pixels_per_metre; }

  // Every map pixel takes the colour of the cell under its centre: the exact inverse of
  // to_pixel, so tests reading a pixel at a world point see that point's cell.
  void draw_map() {
    const OccupancyGrid& grid = record_.grid;
    const Eigen::Vector2d extent = map_extent_px(grid, options_);
    const int top = options_.header_px + options_.margin_px;
    const int left = options_.margin_px;
    const double cell_px = grid.resolution * options_.pixels_per_metre;
    const int rows = whole_pixels(extent.y());
    const int cols = whole_pixels(extent.x());
    for (int row = 0; row < rows; ++row) {
      const double up = extent.y() - (row + 0.5);  // the pixel centre above the map's bottom [px]
      const auto iy = static_cast<std::int64_t>(std::floor(up / cell_px));
      if (iy < 0 || iy >= grid.height) continue;
      auto* out = background_.ptr<cv::Vec3b>(top + row);
      for (int col = 0; col < cols; ++col) {
        const auto ix = static_cast<std::int64_t>(std::floor((col + 0.5) / cell_px));
        if (ix < 0 || ix >= grid.width) continue;
        const Rgb colour = cell_colour(grid.cells[ix + iy * grid.width]);
        out[left + col] = cv::Vec3b(colour.b, colour.g, colour.r);
      }
    }
    // A thin frame just outside the cells: free space at the map's edge would otherwise merge
    // with the white margin.
    const cv::Point top_left(left - 1, top - 1);
    const cv::Point bottom_right(left + cols, top + rows);
    cv::rectangle(background_, top_left, bottom_right, bgr(kMapBorderColour), 1, cv::LINE_8);
  }

  void draw_route_and_goal() {
    draw_polyline(background_, record_.route, kRouteColour, 1);
    if (!finite(record_.goal)) return;
    const cv::Point goal = fixed_point(pixel(record_.goal));
    if (std::isfinite(record_.goal_tolerance) && record_.goal_tolerance > 0.0) {
      cv::circle(background_, goal, fixed_radius(length_px(record_.goal_tolerance)),
                 bgr(kGoalColour), 2, cv::LINE_AA, kShift);
    }
    const int arm = fixed_radius(5.0);
    cv::line(background_, goal - cv::Point(arm, 0), goal + cv::Point(arm, 0), bgr(kGoalColour), 1,
             cv::LINE_AA, kShift);
    cv::line(background_, goal - cv::Point(0, arm), goal + cv::Point(0, arm), bgr(kGoalColour), 1,
             cv::LINE_AA, kShift);
  }

  // A polyline through the finite points; a non-finite one breaks it.
  void draw_polyline(cv::Mat& frame, const std::vector<Eigen::Vector2d>& points, Rgb colour,
                     int thickness) const {
    std::vector<cv::Point> run;
    const auto flush = [&] {
      if (run.size() >= 2) {
        cv::polylines(frame, run, false, bgr(colour), thickness, cv::LINE_AA, kShift);
      }
      run.clear();
    };
    for (const Eigen::Vector2d& point : points) {
      if (finite(point)) {
        run.push_back(fixed_point(pixel(point)));
      } else {
        flush();
      }
    }
    flush();
  }

  // Each robot's positions over the last trail_s seconds, up to the snapshot's time.
  void draw_trails(cv::Mat& frame, const Snapshot& snapshot) const {
    if (options_.trail_s <= 0.0) return;
    const auto& snapshots = record_.snapshots;
    const TimeNs since = snapshot.time - from_seconds(options_.trail_s);
    const auto first =
        std::lower_bound(snapshots.begin(), snapshots.end(), since,
                         [](const Snapshot& s, TimeNs time) { return s.time < time; });
    for (const RobotSnapshot& robot : snapshot.robots) {
      std::vector<Eigen::Vector2d> trail;
      for (auto it = first; it != snapshots.end() && it->time <= snapshot.time; ++it) {
        const auto past = std::find_if(it->robots.begin(), it->robots.end(),
                                       [&](const RobotSnapshot& r) { return r.id == robot.id; });
        if (past != it->robots.end()) trail.push_back(past->position);
      }
      trail.push_back(robot.position);
      draw_polyline(frame, trail, tint(robot_colour(robot.id), 0.55), 1);
    }
  }

  void draw_plan_and_slot(cv::Mat& frame, const RobotSnapshot& robot) const {
    const Rgb colour = robot_colour(robot.id);
    draw_polyline(frame, robot.plan, colour, 2);
    if (!robot.has_slot || !finite(robot.slot)) return;
    const cv::Point slot = fixed_point(pixel(robot.slot));
    if (finite(robot.position)) {
      cv::line(frame, fixed_point(pixel(robot.position)), slot, bgr(tint(colour, 0.5)), 1,
               cv::LINE_AA, kShift);
    }
    const int half = fixed_radius(4.0);
    cv::rectangle(frame, slot - cv::Point(half, half), slot + cv::Point(half, half), bgr(colour), 1,
                  cv::LINE_AA, kShift);
  }

  void draw_centre(cv::Mat& frame, const Eigen::Vector2d& centre) const {
    if (!finite(centre)) return;
    const cv::Point at = fixed_point(pixel(centre));
    const int arm = fixed_radius(4.0);
    cv::line(frame, at - cv::Point(arm, arm), at + cv::Point(arm, arm), bgr(kCentreColour), 1,
             cv::LINE_AA, kShift);
    cv::line(frame, at - cv::Point(arm, -arm), at + cv::Point(arm, -arm), bgr(kCentreColour), 1,
             cv::LINE_AA, kShift);
  }

  // A filled disc with an arrow showing where it goes in the next second.
  void draw_obstacle(cv::Mat& frame, const TrackedObstacle& obstacle) const {
    if (!finite(obstacle.position) || !std::isfinite(obstacle.radius)) return;
    const Eigen::Vector2d at = pixel(obstacle.position);
    cv::circle(frame, fixed_point(at), fixed_radius(std::max(length_px(obstacle.radius), 2.0)),
               bgr(kObstacleColour), cv::FILLED, cv::LINE_AA, kShift);
    if (!finite(obstacle.velocity) || obstacle.velocity.norm() < 1e-3) return;
    const Eigen::Vector2d ahead = pixel(obstacle.position + obstacle.velocity);
    cv::arrowedLine(frame, fixed_point(at), fixed_point(ahead), bgr(kObstacleColour), 1,
                    cv::LINE_AA, kShift, 0.2);
  }

  void draw_robot(cv::Mat& frame, const RobotSnapshot& robot) const {
    if (!std::all_of(robot.corners.begin(), robot.corners.end(),
                     [](const Eigen::Vector2d& c) { return finite(c); })) {
      return;
    }
    const Rgb colour = robot_colour(robot.id);
    std::array<cv::Point, 4> body{};
    std::array<Eigen::Vector2d, 4> corners_px{};
    for (std::size_t i = 0; i < body.size(); ++i) {
      corners_px[i] = pixel(robot.corners[i]);
      body[i] = fixed_point(corners_px[i]);
    }
    cv::fillConvexPoly(frame, body.data(), static_cast<int>(body.size()), bgr(colour), cv::LINE_AA,
                       kShift);
    const bool alert = robot.aeb || robot.fault;
    const std::vector<cv::Point> outline(body.begin(), body.end());
    cv::polylines(frame, outline, true, bgr(alert ? kAlertColour : shade(colour, 0.6)),
                  alert ? 2 : 1, cv::LINE_AA, kShift);
    draw_heading(frame, robot, colour);

    // The id (and the alert) beside the body's upper-right corner, off its centre.
    Eigen::Vector2d top_right(-1e9, 1e9);
    for (const Eigen::Vector2d& c : corners_px) {
      top_right.x() = std::max(top_right.x(), c.x());
      top_right.y() = std::min(top_right.y(), c.y());
    }
    std::string label = std::to_string(robot.id);
    if (robot.aeb) label += " AEB";
    if (robot.fault) label += " fault";
    put_label(frame, label, whole_point(top_right + Eigen::Vector2d(2.0, 2.0)), kLabelFontScale,
              alert ? kAlertColour : shade(colour, 0.6));
  }

  // A tick from the middle of the front edge forwards along the heading (not through the body,
  // whose centre keeps the robot's colour).
  void draw_heading(cv::Mat& frame, const RobotSnapshot& robot, Rgb colour) const {
    if (!std::isfinite(robot.heading)) return;
    const Eigen::Vector2d front = 0.5 * (robot.corners[2] + robot.corners[3]);
    const double length = (robot.corners[2] - robot.corners[1]).norm();
    const Eigen::Vector2d direction(std::cos(robot.heading), std::sin(robot.heading));
    const Eigen::Vector2d tip = front + direction * std::max(0.4 * length, 0.05);
    cv::line(frame, fixed_point(pixel(front)), fixed_point(pixel(tip)), bgr(shade(colour, 0.5)), 2,
             cv::LINE_AA, kShift);
  }

  const RunRecord& record_;
  const RenderOptions& options_;
  FrameSize size_;
  cv::Mat background_;
};

std::string columns_label(int columns) {
  return std::to_string(columns) + (columns == 1 ? " column" : " columns");
}

std::string video_header(const RunRecord& record, const Snapshot& snapshot) {
  std::string header = record.scenario.empty() ? std::string("run") : record.scenario;
  header += "   " + time_label(snapshot.time);
  if (snapshot.formation_id == 0) {
    header += "   no formation yet";
  } else {
    header += "   formation " + std::to_string(snapshot.formation_id) + ", " +
              columns_label(snapshot.columns);
  }
  header += "   f_e = " + format("%.3f", snapshot.formation_error);
  return header;
}

std::string panel_title(const Snapshot& snapshot) {
  std::string title = time_label(snapshot.time);
  if (snapshot.formation_id != 0) {
    title += "   formation " + std::to_string(snapshot.formation_id) + " (" +
             columns_label(snapshot.columns) + ")";
  }
  return title + "   f_e = " + format("%.3f", snapshot.formation_error);
}

// The index of the snapshot nearest to `time` (the earlier one on a tie).
std::size_t nearest_snapshot(const std::vector<Snapshot>& snapshots, TimeNs time) {
  const auto after = std::lower_bound(snapshots.begin(), snapshots.end(), time,
                                      [](const Snapshot& s, TimeNs t) { return s.time < t; });
  if (after == snapshots.begin()) return 0;
  if (after == snapshots.end()) return snapshots.size() - 1;
  const auto before = std::prev(after);
  const auto index = static_cast<std::size_t>(before - snapshots.begin());
  return (time - before->time) <= (after->time - time) ? index : index + 1;
}

// How many frames the video of `record` has: one per 1 / fps of its duration, the first at the
// first snapshot. The small tolerance keeps 2.9 s at 10 fps from becoming 29.999... frames.
double frame_count(const RunRecord& record, double fps) {
  const TimeNs duration = record.snapshots.back().time - record.snapshots.front().time;
  return std::floor(to_seconds(std::max<TimeNs>(duration, 0)) * fps + 1e-6) + 1.0;
}

Image to_image(const cv::Mat& bgr_frame) {
  cv::Mat rgb_frame;
  cv::cvtColor(bgr_frame, rgb_frame, cv::COLOR_BGR2RGB);
  Image image;
  image.width = rgb_frame.cols;
  image.height = rgb_frame.rows;
  const std::size_t row_bytes = std::size_t{3} * static_cast<std::size_t>(image.width);
  image.rgb.resize(row_bytes * static_cast<std::size_t>(image.height));
  for (int row = 0; row < image.height; ++row) {
    std::memcpy(image.rgb.data() + row_bytes * static_cast<std::size_t>(row),
                rgb_frame.ptr<std::uint8_t>(row), row_bytes);
  }
  return image;
}

// Encodes `image` as PNG and writes it ourselves: cv::imwrite only says false, while the stream
// tells why (a missing directory, no permission, a full disk).
Result<bool> write_png(const cv::Mat& image, const fs::path& file) {
  if (auto problem = directory_problem(file)) return file_error(file, *problem);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) return file_error(file, "OpenCV cannot encode a PNG");
  errno = 0;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) {
    const std::string why = errno != 0 ? std::strerror(errno) : "unknown reason";
    return file_error(file, "cannot be opened for writing (" + why + ")");
  }
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return file_error(file, "cannot be written (disk full?)");
  return true;
}

// Runs `body`, turning any exception OpenCV (or the allocator) throws into an Error on `file`:
// the writers promise never to throw.
template <class Body>
Result<bool> guarded(const fs::path& file, Body&& body) {
  try {
    return body();
  } catch (const cv::Exception& e) {
    return file_error(file, std::string("OpenCV failed: ") + e.what());
  } catch (const std::exception& e) {
    return file_error(file, std::string("failed: ") + e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// The snapshot strip.

cv::Mat draw_strip(const RunRecord& record, const RenderOptions& options) {
  const FrameRenderer renderer(record, options);
  const std::vector<std::size_t> chosen = strip_snapshots(record, options);
  const FrameSize panel = renderer.size();
  const int count = static_cast<int>(chosen.size());
  const int title_px = 36;

  bool side_by_side = options.strip_layout == StripLayout::kSideBySide;
  if (options.strip_layout == StripLayout::kAuto) {
    // Closer to square: compare |log(aspect)| of a row and of a column.
    const double row_aspect = static_cast<double>(count * panel.width) / (panel.height + title_px);
    const double column_aspect =
        static_cast<double>(panel.width) / (count * panel.height + title_px);
    side_by_side = std::abs(std::log(row_aspect)) <= std::abs(std::log(column_aspect));
  }
  const int width = side_by_side ? count * panel.width : panel.width;
  const int height = title_px + (side_by_side ? panel.height : count * panel.height);
  cv::Mat strip(height, width, CV_8UC3, bgr(kFreeColour));

  const std::string title = record.scenario.empty() ? std::string("run") : record.scenario;
  put_line(strip, title, std::max(options.margin_px, 4), 0, title_px, 0.7, kTextColour);
  for (int i = 0; i < count; ++i) {
    const Snapshot& snapshot = record.snapshots[chosen[static_cast<std::size_t>(i)]];
    const cv::Mat frame = renderer.draw(snapshot, panel_title(snapshot));
    const cv::Rect where =
        side_by_side ? cv::Rect(i * panel.width, title_px, panel.width, panel.height)
                     : cv::Rect(0, title_px + i * panel.height, panel.width, panel.height);
    frame.copyTo(strip(where));
    if (i > 0) {  // a separator in the white margins between two panels
      const cv::Point from =
          side_by_side ? cv::Point(where.x, where.y + 4) : cv::Point(where.x + 4, where.y);
      const cv::Point to = side_by_side ? cv::Point(where.x, where.y + where.height - 4)
                                        : cv::Point(where.x + where.width - 4, where.y);
      cv::line(strip, from, to, bgr(kMapBorderColour), 1, cv::LINE_8);
    }
  }
  return strip;
}

// ---------------------------------------------------------------------------------------------
// The formation-error plot.

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `span`.
double tick_step(double span, int target) {
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * power;
}

// Enough decimals to tell ticks `step` apart, no more.
std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), "%.*f", decimals,
                std::abs(value) < step * 1e-6 ? 0.0 : value);
  return text.data();
}

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

// The plot's axes: x over the samples and the formation changes, y from 0 (or the lowest
// value) to a tick above the highest value.
std::pair<Range, Range> plot_ranges(const RunRecord& record) {
  Range x{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  Range y{0.0, 0.0};
  const auto widen_x = [&x](double t) {
    if (!std::isfinite(t)) return;
    x.lo = std::min(x.lo, t);
    x.hi = std::max(x.hi, t);
  };
  for (const FormationErrorSample& sample : record.formation_error) {
    if (!std::isfinite(sample.time_s) || !std::isfinite(sample.value)) continue;
    widen_x(sample.time_s);
    y.lo = std::min(y.lo, sample.value);
    y.hi = std::max(y.hi, sample.value);
  }
  for (double t : record.formation_change_times_s) widen_x(t);
  if (!(x.hi >= x.lo)) x = {0.0, 1.0};
  if (x.hi - x.lo < 1e-9) x.hi = x.lo + 1.0;
  if (y.hi - y.lo < 1e-12) y.hi = y.lo + 1.0;
  const double step = tick_step(y.hi - y.lo, 5);
  y.hi = std::ceil(y.hi / step * (1.0 + 1e-9)) * step;
  y.lo = std::floor(y.lo / step * (1.0 + 1e-9)) * step;
  return {x, y};
}

// A dashed vertical line (OpenCV draws no dashes). Not antialiased: a vertical line on whole
// pixels is crisp as it is, where LINE_AA would smear it over two paler columns.
void dashed_vertical(cv::Mat& image, int x, int top, int bottom, Rgb colour) {
  constexpr int kDash = 6;
  for (int y = top; y < bottom; y += 2 * kDash) {
    cv::line(image, cv::Point(x, y), cv::Point(x, std::min(y + kDash, bottom)), bgr(colour), 1,
             cv::LINE_8);
  }
}

cv::Mat draw_plot(const RunRecord& record, const RenderOptions& options) {
  cv::Mat plot(options.plot_height_px, options.plot_width_px, CV_8UC3, bgr(kFreeColour));
  const cv::Rect axes(70, 44, plot.cols - 70 - 24, plot.rows - 44 - 52);
  const auto [x_range, y_range] = plot_ranges(record);
  const auto to_plot = [&, x_range = x_range, y_range = y_range](double t, double value) {
    const double u = (t - x_range.lo) / (x_range.hi - x_range.lo);
    const double v = (value - y_range.lo) / (y_range.hi - y_range.lo);
    return Eigen::Vector2d(axes.x + u * axes.width, axes.y + (1.0 - v) * axes.height);
  };

  // Grid lines and tick labels.
  const double x_step = tick_step(x_range.hi - x_range.lo, 8);
  for (double t = std::ceil(x_range.lo / x_step) * x_step; t <= x_range.hi + 1e-9 * x_step;
       t += x_step) {
    const int u = whole_point(to_plot(t, y_range.lo)).x;
    cv::line(plot, cv::Point(u, axes.y), cv::Point(u, axes.y + axes.height), bgr(kGridLineColour));
    const std::string label = tick_label(t, x_step);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, 0.45, 1, &baseline);
    put_text(plot, label, cv::Point(u - size.width / 2, axes.y + axes.height + 20), 0.45,
             kTextColour);
  }
  const double y_step = tick_step(y_range.hi - y_range.lo, 5);
  for (double v = y_range.lo; v <= y_range.hi + 1e-9 * y_step; v += y_step) {
    const int w = whole_point(to_plot(x_range.lo, v)).y;
    cv::line(plot, cv::Point(axes.x, w), cv::Point(axes.x + axes.width, w), bgr(kGridLineColour));
    const std::string label = tick_label(v, y_step);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, 0.45, 1, &baseline);
    put_text(plot, label, cv::Point(axes.x - size.width - 8, w + size.height / 2), 0.45,
             kTextColour);
  }

  for (double t : record.formation_change_times_s) {
    if (!std::isfinite(t)) continue;
    dashed_vertical(plot, whole_point(to_plot(t, 0.0)).x, axes.y, axes.y + axes.height,
                    kChangeMarkerColour);
  }

  // The curve, broken at non-finite samples.
  std::vector<cv::Point> run;
  const auto flush = [&] {
    if (run.size() >= 2) {
      cv::polylines(plot, run, false, bgr(kPlotLineColour), 2, cv::LINE_AA, kShift);
    } else if (run.size() == 1) {
      cv::circle(plot, run.front(), fixed_radius(2.0), bgr(kPlotLineColour), cv::FILLED,
                 cv::LINE_AA, kShift);
    }
    run.clear();
  };
  for (const FormationErrorSample& sample : record.formation_error) {
    if (std::isfinite(sample.time_s) && std::isfinite(sample.value)) {
      run.push_back(fixed_point(to_plot(sample.time_s, sample.value) + Eigen::Vector2d(0.5, 0.5)));
    } else {
      flush();
    }
  }
  flush();

  cv::rectangle(plot, axes, bgr(kTextColour), 1, cv::LINE_8);
  const std::string title =
      "Formation error f_e" + (record.scenario.empty() ? std::string() : ": " + record.scenario);
  put_line(plot, title, axes.x, 0, axes.y - 8, 0.6, kTextColour);
  put_text(plot, "f_e", cv::Point(8, axes.y - 8), 0.5, kTextColour);
  put_text(plot, "t [s]", cv::Point(axes.x + axes.width / 2 - 16, plot.rows - 10), 0.5,
           kTextColour);

  // Legend, top right inside the axes.
  const int legend_x = axes.x + axes.width - 170;
  const int legend_y = axes.y + 16;
  cv::line(plot, cv::Point(legend_x, legend_y), cv::Point(legend_x + 24, legend_y),
           bgr(kPlotLineColour), 2, cv::LINE_AA);
  put_text(plot, "f_e", cv::Point(legend_x + 30, legend_y + 5), 0.45, kTextColour);
  if (!record.formation_change_times_s.empty()) {
    dashed_vertical(plot, legend_x + 12, legend_y + 10, legend_y + 28, kChangeMarkerColour);
    put_text(plot, "new formation", cv::Point(legend_x + 30, legend_y + 24), 0.45, kTextColour);
  }
  return plot;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API.

Rgb robot_colour(RobotId id) {
  // Distinct on white and on the map greys, and none of them the alert red.
  static constexpr std::array<Rgb, 10> kPalette{{
      {31, 119, 180},   // blue
      {255, 127, 14},   // orange
      {44, 160, 44},    // green
      {148, 103, 189},  // purple
      {140, 86, 75},    // brown
      {227, 119, 194},  // pink
      {188, 189, 34},   // olive
      {23, 190, 207},   // cyan
      {0, 0, 140},      // navy
      {0, 128, 128},    // teal
  }};
  return kPalette[id % kPalette.size()];
}

Rgb Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) {
    throw std::out_of_range("react::render::Image::at(" + std::to_string(x) + ", " +
                            std::to_string(y) + ") outside a " + std::to_string(width) + " x " +
                            std::to_string(height) + " image");
  }
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

FrameSize frame_size(const OccupancyGrid& grid, const RenderOptions& options) {
  if (grid_problem(grid) || frame_options_problem(options)) return {};
  const Eigen::Vector2d extent = map_extent_px(grid, options);
  if (!(extent.maxCoeff() < kMaxFrameSide)) return {};
  const auto even = [](int value) { return value + value % 2; };
  const int width = 2 * options.margin_px + whole_pixels(extent.x());
  const int height = options.header_px + 2 * options.margin_px + whole_pixels(extent.y());
  return {even(width), even(height)};
}

Eigen::Vector2d to_pixel(const OccupancyGrid& grid, const Eigen::Vector2d& world,
                         const RenderOptions& options) {
  // Into the grid's frame (undoing the origin's yaw), then scaled, with y flipped.
  const double c = std::cos(grid.origin.heading);
  const double s = std::sin(grid.origin.heading);
  const Eigen::Vector2d d = world - grid.origin.position;
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const double ppm = options.pixels_per_metre;
  const double map_height_px = grid.height * grid.resolution * ppm;
  return {options.margin_px + local.x() * ppm,
          options.header_px + options.margin_px + map_height_px - local.y() * ppm};
}

Result<Image> draw_frame(const RunRecord& record, const Snapshot& snapshot,
                         const RenderOptions& options) {
  if (auto problem = frame_problem(record, options)) return Error{"frame: " + *problem};
  try {
    const FrameRenderer renderer(record, options);
    return to_image(renderer.draw(snapshot, video_header(record, snapshot)));
  } catch (const std::exception& e) {
    return Error{std::string("frame: drawing failed: ") + e.what()};
  }
}

std::vector<std::size_t> video_frames(const RunRecord& record, const RenderOptions& options) {
  const double fps = options.frames_per_second;
  if (record.snapshots.empty() || !std::isfinite(fps) || !(fps > 0.0)) return {};
  const double count = std::min(frame_count(record, fps), static_cast<double>(kMaxVideoFrames));
  const TimeNs start = record.snapshots.front().time;
  std::vector<std::size_t> frames(static_cast<std::size_t>(count));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const TimeNs time = start + from_seconds(static_cast<double>(k) / fps);
    frames[k] = nearest_snapshot(record.snapshots, time);
  }
  return frames;
}

std::vector<std::size_t> strip_snapshots(const RunRecord& record, const RenderOptions& options) {
  const std::size_t available = record.snapshots.size();
  if (available == 0 || options.strip_count < 1) return {};
  const std::size_t count = std::min(available, static_cast<std::size_t>(options.strip_count));
  if (count == 1) return {available - 1};
  const TimeNs start = record.snapshots.front().time;
  const double span = to_seconds(record.snapshots.back().time - start);
  std::vector<std::size_t> chosen(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double offset = span * static_cast<double>(i) / static_cast<double>(count - 1);
    chosen[i] = nearest_snapshot(record.snapshots, start + from_seconds(offset));
  }
  chosen.front() = 0;  // exactly the first and the last, whatever the rounding
  chosen.back() = available - 1;
  return chosen;
}

Result<bool> write_video(const RunRecord& record, const fs::path& file,
                         const RenderOptions& options) {
  if (auto problem = record_problem(record, options)) return file_error(file, *problem);
  const double fps = options.frames_per_second;
  if (!std::isfinite(fps) || !(fps > 0.0) || fps > 1000.0) {
    return file_error(file, "frames_per_second " + format("%g", fps) + " must be in (0, 1000]");
  }
  if (frame_count(record, fps) > static_cast<double>(kMaxVideoFrames)) {
    return file_error(file, "the video would have more than " + std::to_string(kMaxVideoFrames) +
                                " frames (lower frames_per_second)");
  }
  if (auto problem = directory_problem(file)) return file_error(file, *problem);

  return guarded(file, [&]() -> Result<bool> {
    const FrameRenderer renderer(record, options);
    const FrameSize size = renderer.size();
    cv::VideoWriter writer(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                           cv::Size(size.width, size.height), true);
    if (!writer.isOpened()) {
      return file_error(file, "OpenCV cannot open a video writer (fourcc mp4v, " +
                                  std::to_string(size.width) + " x " + std::to_string(size.height) +
                                  " at " + format("%g", fps) +
                                  " fps): no encoder, or the file cannot be created");
    }
    // Repeated snapshots (frame rate above the snapshot rate) are drawn once.
    std::optional<std::size_t> drawn;
    cv::Mat frame;
    for (std::size_t index : video_frames(record, options)) {
      if (drawn != index) {
        const Snapshot& snapshot = record.snapshots[index];
        frame = renderer.draw(snapshot, video_header(record, snapshot));
        drawn = index;
      }
      writer.write(frame);
    }
    writer.release();
    std::error_code error;
    const auto bytes = fs::file_size(file, error);
    if (error || bytes == 0) return file_error(file, "the video writer left no data");
    return true;
  });
}

Result<bool> write_snapshot_strip(const RunRecord& record, const fs::path& file,
                                  const RenderOptions& options) {
  if (auto problem = record_problem(record, options)) return file_error(file, *problem);
  if (options.strip_count < 1 || options.strip_count > 64) {
    return file_error(file,
                      "strip_count " + std::to_string(options.strip_count) + " must be in [1, 64]");
  }
  const FrameSize panel = frame_size(record.grid, options);
  const auto count = static_cast<int>(strip_snapshots(record, options).size());
  if (static_cast<double>(count) * std::max(panel.width, panel.height) > 4.0 * kMaxFrameSide) {
    return file_error(file, "the strip would be too large (lower pixels_per_metre or strip_count)");
  }
  return guarded(file, [&] { return write_png(draw_strip(record, options), file); });
}

Result<bool> write_formation_error_plot(const RunRecord& record, const fs::path& file,
                                        const RenderOptions& options) {
  if (record.formation_error.empty()) {
    return file_error(file, "the run record has no formation error samples");
  }
  if (options.plot_width_px < kMinPlotWidth || options.plot_width_px > kMaxPlotSide ||
      options.plot_height_px < kMinPlotHeight || options.plot_height_px > kMaxPlotSide) {
    return file_error(
        file, "the plot size " + std::to_string(options.plot_width_px) + " x " +
                  std::to_string(options.plot_height_px) + " must be within " +
                  std::to_string(kMinPlotWidth) + " x " + std::to_string(kMinPlotHeight) + " .. " +
                  std::to_string(kMaxPlotSide) + " x " + std::to_string(kMaxPlotSide));
  }
  return guarded(file, [&] { return write_png(draw_plot(record, options), file); });
}

Result<std::vector<fs::path>> render_run(const RunRecord& record, const fs::path& dir,
                                         std::string_view video_name, std::string_view strip_name,
                                         std::string_view plot_name, const RenderOptions& options) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) return file_error(dir, "cannot create the directory (" + error.message() + ")");
  const std::vector<fs::path> files{dir / video_name, dir / strip_name, dir / plot_name};
  if (auto written = write_video(record, files[0], options); !written) return written.error();
  if (auto written = write_snapshot_strip(record, files[1], options); !written) {
    return written.error();
  }
  if (auto written = write_formation_error_plot(record, files[2], options); !written) {
    return written.error();
  }
  return files;
}

}  // namespace react::render
