#include "react/render/render.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace react::render {
namespace {

namespace fs = std::filesystem;

constexpr int kSnapshots = 30;
constexpr double kPeriod = 0.1;  // [s]
constexpr double kBodyLength = 0.22;
constexpr double kBodyWidth = 0.19;
constexpr double kRearOverhang = 0.03;  // rear axle to the back of the body [m]

// A scratch directory, unique per process and test, removed at the end of the test.
class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("react_render_" + std::to_string(getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The grid: 4 m x 3 m at 0.05 m (80 x 60 cells) with its lower-left corner at (-1, -0.5); an
// occupied block over [1.5, 2] x [1.5, 2] and an unknown strip over x in [-1, -0.8].
const Eigen::Vector2d kOrigin(-1.0, -0.5);
const Eigen::Vector2d kBlockCentre(1.75, 1.75);
const Eigen::Vector2d kFreePoint(0.5, 2.0);
const Eigen::Vector2d kUnknownPoint(-0.9, 1.5);

OccupancyGrid make_grid() {
  OccupancyGrid grid;
  grid.resolution = 0.05;
  grid.origin.position = kOrigin;
  grid.width = 80;
  grid.height = 60;
  grid.cells.assign(std::size_t{grid.width} * grid.height, 0);
  for (std::uint32_t iy = 40; iy < 50; ++iy) {
    for (std::uint32_t ix = 50; ix < 60; ++ix) grid.cells[ix + iy * grid.width] = 100;
  }
  for (std::uint32_t iy = 0; iy < grid.height; ++iy) {
    for (std::uint32_t ix = 0; ix < 4; ++ix) grid.cells[ix + iy * grid.width] = 255;
  }
  return grid;
}

RobotSnapshot make_robot(RobotId id, const Eigen::Vector2d& position, double heading) {
  RobotSnapshot robot;
  robot.id = id;
  robot.position = position;
  robot.heading = heading;
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d rear = position - kRearOverhang * forward;
  const Eigen::Vector2d front = rear + kBodyLength * forward;
  const Eigen::Vector2d half = 0.5 * kBodyWidth * left;
  robot.corners = {rear + half, rear - half, front - half, front + half};
  for (int k = 1; k <= 5; ++k) robot.plan.push_back(position + 0.1 * k * forward);
  robot.has_slot = true;
  robot.slot = position + Eigen::Vector2d(0.05, 0.1);
  return robot;
}

// The middle of a robot's body (where its colour must show).
Eigen::Vector2d body_centre(const RobotSnapshot& robot) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& corner : robot.corners) sum += corner;
  return sum / 4.0;
}

// Robots 1 and 2 drive to +x along y = 0 and y = 0.8 for 2.9 s; an obstacle comes the other
// way; a new formation (2 columns) is published at 1.5 s.
RunRecord make_record() {
  RunRecord record;
  record.scenario = "synthetic";
  record.grid = make_grid();
  record.route = {{-0.8, 0.4}, {2.8, 0.4}};
  record.goal = {2.8, 0.4};
  record.goal_tolerance = 0.2;
  record.snapshot_period_s = kPeriod;
  for (int k = 0; k < kSnapshots; ++k) {
    Snapshot snapshot;
    snapshot.time = k * 100'000'000LL;  // kPeriod
    snapshot.robots.push_back(make_robot(1, {-0.5 + 0.05 * k, 0.0}, 0.0));
    snapshot.robots.push_back(make_robot(2, {-0.5 + 0.05 * k, 0.8}, 0.1));
    TrackedObstacle obstacle;
    obstacle.id = 7;
    obstacle.position = {2.5 - 0.02 * k, 1.0};
    obstacle.velocity = {-0.2, 0.0};
    obstacle.radius = 0.15;
    snapshot.obstacles.push_back(obstacle);
    snapshot.formation_id = k * kPeriod < 1.5 ? 1 : 2;
    snapshot.columns = snapshot.formation_id == 1 ? 1 : 2;
    snapshot.formation_error = 0.1 * std::exp(-0.5 * k * kPeriod);
    snapshot.centre = {-0.5 + 0.05 * k, 0.4};
    record.snapshots.push_back(snapshot);
  }
  for (int k = 0; k <= 145; ++k) {
    const double t = 0.02 * k;
    record.formation_error.push_back({t, 0.1 * std::exp(-0.5 * t) + (t > 1.5 ? 0.05 : 0.0)});
  }
  record.formation_change_times_s = {1.5};
  return record;
}

Rgb pixel_at(const Image& image, const OccupancyGrid& grid, const Eigen::Vector2d& world,
             const RenderOptions& options = {}) {
  const Eigen::Vector2d pixel = to_pixel(grid, world, options);
  return image.at(static_cast<int>(std::floor(pixel.x())), static_cast<int>(std::floor(pixel.y())));
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Pixels of `image` (BGR) within `tolerance` of `colour` in every channel.
int count_colour(const cv::Mat& image, Rgb colour, int tolerance) {
  int count = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - colour.r) <= tolerance && std::abs(p[1] - colour.g) <= tolerance &&
          std::abs(p[0] - colour.b) <= tolerance) {
        ++count;
      }
    }
  }
  return count;
}

TEST(RenderTest, FrameSizeHoldsMapMarginAndHeaderAndIsEven) {
  const OccupancyGrid grid = make_grid();
  RenderOptions options;
  EXPECT_EQ(frame_size(grid, options), (FrameSize{400 + 2 * 40, 300 + 2 * 40 + 28}));
  options.pixels_per_metre = 101.0;  // 404 x 303 px of map: the height rounds up to even
  const FrameSize odd = frame_size(grid, options);
  EXPECT_EQ(odd.width, 404 + 80);
  EXPECT_EQ(odd.height, 303 + 80 + 28 + 1);
  EXPECT_EQ(frame_size(OccupancyGrid{}, options), FrameSize{});
}

TEST(RenderTest, ToPixelPutsGridCornersAtTheMapCornersWithYUp) {
  const OccupancyGrid grid = make_grid();
  const RenderOptions options;
  const Eigen::Vector2d lower_left = to_pixel(grid, kOrigin, options);
  EXPECT_NEAR(lower_left.x(), 40.0, 1e-9);
  EXPECT_NEAR(lower_left.y(), 28.0 + 40.0 + 300.0, 1e-9);
  const Eigen::Vector2d upper_right = to_pixel(grid, kOrigin + Eigen::Vector2d(4.0, 3.0), options);
  EXPECT_NEAR(upper_right.x(), 40.0 + 400.0, 1e-9);
  EXPECT_NEAR(upper_right.y(), 28.0 + 40.0, 1e-9);
  // One metre up in the world is 100 px up in the picture.
  const Eigen::Vector2d up = to_pixel(grid, Eigen::Vector2d(0.0, 1.0), options);
  const Eigen::Vector2d down = to_pixel(grid, Eigen::Vector2d(0.0, 0.0), options);
  EXPECT_NEAR(down.y() - up.y(), 100.0, 1e-9);
  EXPECT_NEAR(down.x(), up.x(), 1e-9);
}

TEST(RenderTest, ToPixelUndoesTheOriginYaw) {
  OccupancyGrid grid = make_grid();
  grid.origin.heading = std::numbers::pi / 2;  // the grid's x axis points along world +y
  const Eigen::Vector2d corner = to_pixel(grid, kOrigin);
  const Eigen::Vector2d along_x = to_pixel(grid, kOrigin + Eigen::Vector2d(0.0, 1.0));
  EXPECT_NEAR(along_x.x() - corner.x(), 100.0, 1e-9);
  EXPECT_NEAR(along_x.y(), corner.y(), 1e-9);
}

TEST(RenderTest, FrameShowsMapCellsInTheirColours) {
  const RunRecord record = make_record();
  const auto image = draw_frame(record, record.snapshots[10]);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 480);
  EXPECT_EQ(image->height, 408);
  EXPECT_EQ(image->rgb.size(), std::size_t{480} * 408 * 3);
  EXPECT_EQ(pixel_at(*image, record.grid, kBlockCentre), kOccupiedColour);
  // The block's cells reach its corners: just inside them is still occupied.
  EXPECT_EQ(pixel_at(*image, record.grid, {1.51, 1.99}), kOccupiedColour);
  EXPECT_EQ(pixel_at(*image, record.grid, {1.99, 1.51}), kOccupiedColour);
  EXPECT_EQ(pixel_at(*image, record.grid, {1.45, 1.75}), kFreeColour);
  EXPECT_EQ(pixel_at(*image, record.grid, kFreePoint), kFreeColour);
  EXPECT_EQ(pixel_at(*image, record.grid, kUnknownPoint), kUnknownColour);
  // The margin is white.
  EXPECT_EQ(image->at(2, image->height - 3), kFreeColour);
  EXPECT_EQ(image->at(image->width - 3, image->height / 2), kFreeColour);
}

TEST(RenderTest, FrameShowsEachRobotInItsColour) {
  const RunRecord record = make_record();
  for (int k : {0, 15, kSnapshots - 1}) {
    const Snapshot& snapshot = record.snapshots[static_cast<std::size_t>(k)];
    const auto image = draw_frame(record, snapshot);
    ASSERT_TRUE(image.ok()) << image.error().message;
    for (const RobotSnapshot& robot : snapshot.robots) {
      EXPECT_EQ(pixel_at(*image, record.grid, body_centre(robot)), robot_colour(robot.id))
          << "robot " << robot.id << " at snapshot " << k;
    }
  }
  EXPECT_NE(robot_colour(1), robot_colour(2));
  EXPECT_NE(robot_colour(1), kAlertColour);
}

TEST(RenderTest, MovingObstacleIsAFilledDisc) {
  const RunRecord record = make_record();
  const Snapshot& snapshot = record.snapshots[5];
  const auto image = draw_frame(record, snapshot);
  ASSERT_TRUE(image.ok()) << image.error().message;
  // Below the centre (the velocity arrow starts there and points left).
  const Eigen::Vector2d inside = snapshot.obstacles[0].position + Eigen::Vector2d(0.0, -0.08);
  EXPECT_EQ(pixel_at(*image, record.grid, inside), kObstacleColour);
  const Eigen::Vector2d outside = snapshot.obstacles[0].position + Eigen::Vector2d(0.0, -0.25);
  EXPECT_EQ(pixel_at(*image, record.grid, outside), kFreeColour);
}

TEST(RenderTest, RobotInAebIsOutlinedRed) {
  RunRecord record = make_record();
  Snapshot snapshot = record.snapshots[10];
  const auto red_in_body = [&](const Snapshot& s) {
    const auto image = draw_frame(record, s);
    EXPECT_TRUE(image.ok());
    if (!image.ok()) return -1;
    int lo_x = image->width, lo_y = image->height, hi_x = 0, hi_y = 0;
    for (const Eigen::Vector2d& corner : s.robots[0].corners) {
      const Eigen::Vector2d p = to_pixel(record.grid, corner);
      lo_x = std::min(lo_x, static_cast<int>(std::floor(p.x())));
      lo_y = std::min(lo_y, static_cast<int>(std::floor(p.y())));
      hi_x = std::max(hi_x, static_cast<int>(std::ceil(p.x())));
      hi_y = std::max(hi_y, static_cast<int>(std::ceil(p.y())));
    }
    int red = 0;
    for (int y = lo_y; y <= hi_y; ++y) {
      for (int x = lo_x; x <= hi_x; ++x) {
        const Rgb p = image->at(x, y);
        if (p.r > 180 && p.g < 60 && p.b < 60) ++red;
      }
    }
    return red;
  };
  EXPECT_EQ(red_in_body(snapshot), 0);
  snapshot.robots[0].aeb = true;
  EXPECT_GT(red_in_body(snapshot), 20);
  snapshot.robots[0].aeb = false;
  snapshot.robots[0].fault = true;
  EXPECT_GT(red_in_body(snapshot), 20);
}

TEST(RenderTest, VideoPlaysInRealTime) {
  const RunRecord record = make_record();
  RenderOptions options;
  const std::vector<std::size_t> once = video_frames(record, options);
  ASSERT_EQ(once.size(), std::size_t{kSnapshots});
  for (std::size_t k = 0; k < once.size(); ++k) EXPECT_EQ(once[k], k);

  options.frames_per_second = 20.0;  // each snapshot twice (the last once: 2.9 s at 20 fps)
  const std::vector<std::size_t> twice = video_frames(record, options);
  ASSERT_EQ(twice.size(), std::size_t{2 * kSnapshots - 1});
  for (std::size_t k = 0; k < twice.size(); k += 2) EXPECT_EQ(twice[k], k / 2);

  options.frames_per_second = 5.0;  // every other snapshot
  const std::vector<std::size_t> half = video_frames(record, options);
  ASSERT_EQ(half.size(), std::size_t{kSnapshots / 2});
  for (std::size_t k = 0; k < half.size(); ++k) EXPECT_EQ(half[k], 2 * k);

  options.frames_per_second = 0.0;
  EXPECT_TRUE(video_frames(record, options).empty());
}

TEST(RenderTest, StripSnapshotsAreEvenlySpacedWithFirstAndLast) {
  const RunRecord record = make_record();
  RenderOptions options;
  const std::vector<std::size_t> chosen = strip_snapshots(record, options);
  ASSERT_EQ(chosen.size(), 5U);
  EXPECT_EQ(chosen.front(), 0U);
  EXPECT_EQ(chosen.back(), std::size_t{kSnapshots - 1});
  EXPECT_TRUE(std::is_sorted(chosen.begin(), chosen.end()));
  EXPECT_TRUE(std::adjacent_find(chosen.begin(), chosen.end()) == chosen.end());
  for (std::size_t i = 1; i < chosen.size(); ++i) {
    const std::size_t gap = chosen[i] - chosen[i - 1];
    EXPECT_GE(gap, 7U);
    EXPECT_LE(gap, 8U);
  }
  options.strip_count = 100;  // more than there are: all of them
  EXPECT_EQ(strip_snapshots(record, options).size(), std::size_t{kSnapshots});
  options.strip_count = 1;
  EXPECT_EQ(strip_snapshots(record, options), std::vector<std::size_t>{kSnapshots - 1});
}

TEST(RenderTest, VideoReadsBackWithOneFramePerSnapshot) {
  const TempDir dir;
  const RunRecord record = make_record();
  const fs::path file = dir.path() / "demo.mp4";
  const auto written = write_video(record, file);
  ASSERT_TRUE(written.ok()) << written.error().message;
  ASSERT_TRUE(fs::exists(file));

  cv::VideoCapture capture(file.string());
  ASSERT_TRUE(capture.isOpened());
  const FrameSize size = frame_size(record.grid);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), size.width);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), size.height);
  const double reported = capture.get(cv::CAP_PROP_FRAME_COUNT);
  if (reported > 0) {
    EXPECT_EQ(reported, kSnapshots);
  }

  int frames = 0;
  cv::Mat frame;
  cv::Mat first;
  while (capture.read(frame)) {
    if (frames == 0) first = frame.clone();
    EXPECT_EQ(frame.cols, size.width);
    EXPECT_EQ(frame.rows, size.height);
    ++frames;
  }
  EXPECT_EQ(frames, kSnapshots);

  // The decoded picture is the drawn one, up to compression.
  ASSERT_FALSE(first.empty());
  const auto sample = [&](const Eigen::Vector2d& world) {
    const Eigen::Vector2d p = to_pixel(record.grid, world);
    return first.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x()));
  };
  const cv::Vec3b block = sample(kBlockCentre);
  const cv::Vec3b free = sample(kFreePoint);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(block[c], kOccupiedColour.r, 30);
    EXPECT_NEAR(free[c], 255, 30);
  }
}

TEST(RenderTest, StripHasOnePanelPerStripSnapshot) {
  const TempDir dir;
  const RunRecord record = make_record();
  const FrameSize panel = frame_size(record.grid);
  RenderOptions options;

  options.strip_layout = StripLayout::kSideBySide;
  const fs::path row_file = dir.path() / "row.png";
  const auto row_written = write_snapshot_strip(record, row_file, options);
  ASSERT_TRUE(row_written.ok()) << row_written.error().message;
  const cv::Mat row = cv::imread(row_file.string());
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.cols, options.strip_count * panel.width);
  EXPECT_GT(row.rows, panel.height);  // the panels under a title band
  EXPECT_LT(row.rows, 2 * panel.height);

  options.strip_layout = StripLayout::kStacked;
  options.strip_count = 3;
  const fs::path column_file = dir.path() / "column.png";
  const auto column_written = write_snapshot_strip(record, column_file, options);
  ASSERT_TRUE(column_written.ok()) << column_written.error().message;
  const cv::Mat column = cv::imread(column_file.string());
  ASSERT_FALSE(column.empty());
  EXPECT_EQ(column.cols, panel.width);
  EXPECT_GT(column.rows, 3 * panel.height);
  EXPECT_LT(column.rows, 4 * panel.height);
}

TEST(RenderTest, PlotIsDrawnWithFormationChangeMarkers) {
  const TempDir dir;
  RunRecord record = make_record();
  const RenderOptions options;
  const fs::path file = dir.path() / "formation_error.png";
  const auto written = write_formation_error_plot(record, file, options);
  ASSERT_TRUE(written.ok()) << written.error().message;
  const cv::Mat plot = cv::imread(file.string());
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, options.plot_width_px);
  EXPECT_EQ(plot.rows, options.plot_height_px);
  const int pixels = plot.rows * plot.cols;
  EXPECT_GT(pixels - count_colour(plot, kFreeColour, 0), 2000);  // axes, text and a curve
  const Rgb orange{255, 127, 14};
  EXPECT_GT(count_colour(plot, orange, 10), 50);

  record.formation_change_times_s.clear();
  const fs::path unmarked_file = dir.path() / "unmarked.png";
  ASSERT_TRUE(write_formation_error_plot(record, unmarked_file, options).ok());
  EXPECT_EQ(count_colour(cv::imread(unmarked_file.string()), orange, 10), 0);
}

TEST(RenderTest, RenderRunWritesTheThreeFiles) {
  const TempDir dir;
  const fs::path out = dir.path() / "nested" / "out";
  const auto files = render_run(make_record(), out);
  ASSERT_TRUE(files.ok()) << files.error().message;
  const std::vector<fs::path> expected{out / "demo.mp4", out / "demo.png",
                                       out / "formation_error.png"};
  EXPECT_EQ(*files, expected);
  for (const fs::path& file : expected) {
    EXPECT_TRUE(fs::is_regular_file(file)) << file;
    EXPECT_GT(fs::file_size(file), 0U) << file;
  }
}

TEST(RenderTest, EmptyRecordIsAnErrorNamingTheFile) {
  const TempDir dir;
  RunRecord record = make_record();
  record.snapshots.clear();
  const fs::path video = dir.path() / "demo.mp4";
  const auto video_written = write_video(record, video);
  ASSERT_FALSE(video_written.ok());
  EXPECT_TRUE(contains(video_written.error().message, video.string()));
  EXPECT_TRUE(contains(video_written.error().message, "no snapshots"));
  const fs::path strip = dir.path() / "demo.png";
  const auto strip_written = write_snapshot_strip(record, strip);
  ASSERT_FALSE(strip_written.ok());
  EXPECT_TRUE(contains(strip_written.error().message, strip.string()));
  EXPECT_FALSE(render_run(record, dir.path() / "out").ok());
  EXPECT_FALSE(fs::exists(video));

  record = make_record();
  record.formation_error.clear();
  const fs::path plot = dir.path() / "formation_error.png";
  const auto plot_written = write_formation_error_plot(record, plot);
  ASSERT_FALSE(plot_written.ok());
  EXPECT_TRUE(contains(plot_written.error().message, plot.string()));
}

TEST(RenderTest, BadGridIsAnError) {
  const TempDir dir;
  const fs::path file = dir.path() / "demo.mp4";

  RunRecord zero = make_record();
  zero.grid.width = 0;
  zero.grid.cells.clear();
  const auto zero_written = write_video(zero, file);
  ASSERT_FALSE(zero_written.ok());
  EXPECT_TRUE(contains(zero_written.error().message, file.string()));
  EXPECT_TRUE(contains(zero_written.error().message, "zero size"));
  EXPECT_FALSE(draw_frame(zero, zero.snapshots.front()).ok());

  RunRecord inconsistent = make_record();
  inconsistent.grid.cells.resize(100);
  const auto inconsistent_written = write_snapshot_strip(inconsistent, file);
  ASSERT_FALSE(inconsistent_written.ok());
  EXPECT_TRUE(contains(inconsistent_written.error().message, file.string()));
  EXPECT_TRUE(contains(inconsistent_written.error().message, "100 cell values"));
  EXPECT_FALSE(draw_frame(inconsistent, inconsistent.snapshots.front()).ok());

  RunRecord no_resolution = make_record();
  no_resolution.grid.resolution = 0.0;
  EXPECT_FALSE(write_video(no_resolution, file).ok());

  RunRecord huge = make_record();
  RenderOptions options;
  options.pixels_per_metre = 1e6;
  const auto huge_written = write_video(huge, file, options);
  ASSERT_FALSE(huge_written.ok());
  EXPECT_TRUE(contains(huge_written.error().message, "pixels"));
  EXPECT_FALSE(fs::exists(file));
}

TEST(RenderTest, SnapshotsOutOfOrderAreAnError) {
  const TempDir dir;
  RunRecord record = make_record();
  std::swap(record.snapshots[3], record.snapshots[4]);
  const auto written = write_video(record, dir.path() / "demo.mp4");
  ASSERT_FALSE(written.ok());
  EXPECT_TRUE(contains(written.error().message, "time order"));
}

TEST(RenderTest, UnwritableDirectoryIsAnErrorNamingThePath) {
  const TempDir dir;
  const fs::path regular = dir.path() / "a_file";
  std::ofstream(regular) << "not a directory\n";
  const RunRecord record = make_record();

  const fs::path video = regular / "demo.mp4";
  const auto video_written = write_video(record, video);
  ASSERT_FALSE(video_written.ok());
  EXPECT_TRUE(contains(video_written.error().message, video.string()));

  const fs::path strip = regular / "demo.png";
  const auto strip_written = write_snapshot_strip(record, strip);
  ASSERT_FALSE(strip_written.ok());
  EXPECT_TRUE(contains(strip_written.error().message, strip.string()));

  const fs::path plot = regular / "formation_error.png";
  const auto plot_written = write_formation_error_plot(record, plot);
  ASSERT_FALSE(plot_written.ok());
  EXPECT_TRUE(contains(plot_written.error().message, plot.string()));

  const fs::path out = regular / "out";
  const auto run = render_run(record, out);
  ASSERT_FALSE(run.ok());
  EXPECT_TRUE(contains(run.error().message, out.string()));
}

}  // namespace
}  // namespace react::render
