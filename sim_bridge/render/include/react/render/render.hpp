#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"
#include "react/render/run_record.hpp"

// The pictures of a recorded run (issue 6): the video demo.mp4, the snapshot strip demo.png (like
// the paper's figures) and the formation-error plot formation_error.png. OpenCV draws and encodes
// them inside render.cpp only, so that including this header costs no OpenCV headers.
//
// A frame shows the map in its own frame (x right, y up; the grid origin's yaw is undone, so the
// map is always axis-aligned), inside a white margin, under one header line of text. Nothing here
// throws or aborts on bad input: every writer returns an Error naming the file and the reason.
namespace react::render {

inline constexpr std::string_view kDefaultVideoName = "demo.mp4";
inline constexpr std::string_view kDefaultStripName = "demo.png";
inline constexpr std::string_view kDefaultPlotName = "formation_error.png";

// How demo.png arranges its snapshots.
enum class StripLayout {
  kAuto,        // whichever of the two keeps the whole picture closer to square
  kSideBySide,  // one row
  kStacked,     // one column
};

struct RenderOptions {
  // Scale of the map [px/m].
  double pixels_per_metre = 100.0;
  // Frame rate of the video [1/s]. The video plays in real time: frame k shows the snapshot
  // nearest to (first snapshot's time + k / frames_per_second), so one snapshot every 0.1 s at
  // 10 fps shows each snapshot once; other rates repeat or skip snapshots.
  double frames_per_second = 10.0;
  // White border around the map [px], so that robots, labels and obstacles at the map's edge are
  // not cut off.
  int margin_px = 40;
  // Height of the band above the map holding the header line [px].
  int header_px = 28;
  // How far back each robot's trail of past positions reaches [s]; 0: no trail.
  double trail_s = 3.0;
  // Snapshots in demo.png: evenly spaced in time, first and last included (all of them if the
  // run has fewer; the last one alone if 1).
  int strip_count = 5;
  StripLayout strip_layout = StripLayout::kAuto;
  // Size of formation_error.png [px]; at least 240 x 160.
  int plot_width_px = 960;
  int plot_height_px = 480;
};

// An 8-bit colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  bool operator==(const Rgb&) const = default;
};

// The colours tests and legends can rely on.
inline constexpr Rgb kFreeColour{255, 255, 255};     // free cells (0) and the margin
inline constexpr Rgb kOccupiedColour{90, 90, 90};    // occupied cells (100); 1..99 in between
inline constexpr Rgb kUnknownColour{205, 205, 205};  // unknown cells (255)
inline constexpr Rgb kAlertColour{230, 0, 0};        // outline of a robot in AEB or fault
inline constexpr Rgb kObstacleColour{40, 40, 40};    // moving obstacles
// The fill colour of a robot: one of ten distinct colours, none of them grey or red.
Rgb robot_colour(RobotId id);

// A picture as RGB bytes, row-major from the top-left pixel, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  // The pixel in column x, row y (from the top); throws std::out_of_range outside the image.
  Rgb at(int x, int y) const;
};

// The size of every frame (video and strip panels) of a run on `grid`: the map at
// pixels_per_metre, the margin around it and the header above it, rounded up to even numbers
// (the video encoders need them). Zero for a grid or options draw_frame refuses.
struct FrameSize {
  int width = 0;
  int height = 0;

  bool operator==(const FrameSize&) const = default;
};
FrameSize frame_size(const OccupancyGrid& grid, const RenderOptions& options = {});

// Where a world point lands in a frame, in continuous pixel coordinates: x to the right, y
// downwards from the frame's top-left corner; pixel (i, j) covers [i, i + 1) x [j, j + 1). The
// grid's lower-left corner maps to (margin, header + margin + map height), and world y grows
// upwards in the picture (for an origin yaw of 0).
Eigen::Vector2d to_pixel(const OccupancyGrid& grid, const Eigen::Vector2d& world,
                         const RenderOptions& options = {});

// One frame of the video: the map, the route, the goal, the moving obstacles and, per robot, its
// trail, planned trajectory, formation slot and body (with its id), under a header line with the
// scenario, time, formation and f_e. `snapshot` need not belong to `record` (the trail is taken
// from the record's snapshots up to the snapshot's time). Errors: see write_video.
Result<Image> draw_frame(const RunRecord& record, const Snapshot& snapshot,
                         const RenderOptions& options = {});

// The snapshot (index into record.snapshots) each video frame shows; empty for a record without
// snapshots or a frame rate that is not > 0.
std::vector<std::size_t> video_frames(const RunRecord& record, const RenderOptions& options = {});
// The snapshots (indices) demo.png shows, in time order.
std::vector<std::size_t> strip_snapshots(const RunRecord& record,
                                         const RenderOptions& options = {});

// Writes the run as an MPEG-4 video (fourcc 'mp4v'; the container follows the file's
// extension). Errors: no snapshots, snapshots out of time order, a grid of zero size, a bad
// resolution or a cell count that does not match width x height, options out of range, a frame
// or a video too large, a directory that does not exist, OpenCV unable to open the writer.
Result<bool> write_video(const RunRecord& record, const std::filesystem::path& file,
                         const RenderOptions& options = {});

// Writes strip_snapshots() as one PNG: panels titled with their time ("t = 12.3 s"), under a
// title with the scenario. Errors: as write_video, or the file cannot be written.
Result<bool> write_snapshot_strip(const RunRecord& record, const std::filesystem::path& file,
                                  const RenderOptions& options = {});

// Writes a PNG line plot of record.formation_error over time, with axes, tick labels, a title
// and a dashed vertical marker at each of record.formation_change_times_s. Non-finite samples
// are left out. Errors: no samples, plot size out of range, the file cannot be written.
Result<bool> write_formation_error_plot(const RunRecord& record, const std::filesystem::path& file,
                                        const RenderOptions& options = {});

// Creates `dir` (and its parents) and writes the video, the strip and the plot into it under the
// given names. Returns the three paths, or the first error (files written before it stay).
Result<std::vector<std::filesystem::path>> render_run(
    const RunRecord& record, const std::filesystem::path& dir,
    std::string_view video_name = kDefaultVideoName,
    std::string_view strip_name = kDefaultStripName, std::string_view plot_name = kDefaultPlotName,
    const RenderOptions& options = {});

}  // namespace react::render
