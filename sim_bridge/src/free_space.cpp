#include "react/sim/free_space.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "react/sim/map.hpp"

namespace react::sim {

GridFreeSpace::GridFreeSpace(const OccupancyGrid& grid, std::uint8_t occupied_threshold)
    : width_(grid.width), height_(grid.height), occupied_threshold_(occupied_threshold) {
  const std::size_t cells = std::size_t{width_} * height_;
  radius_.assign(cells, std::numeric_limits<float>::infinity());
  if (cells == 0) return;
  // distanceTransform measures to the nearest zero pixel: occupied cells are 0, free ones 1.
  cv::Mat free(static_cast<int>(height_), static_cast<int>(width_), CV_8UC1);
  bool any_occupied = false;
  for (std::uint32_t y = 0; y < height_; ++y) {
    auto* row = free.ptr<std::uint8_t>(static_cast<int>(y));
    for (std::uint32_t x = 0; x < width_; ++x) {
      const bool occupied = is_occupied(cell_at(grid, x, y), occupied_threshold);
      row[x] = occupied ? 0 : 1;
      any_occupied = any_occupied || occupied;
    }
  }
  if (!any_occupied) return;
  cv::Mat distance;  // [cells], CV_32F
  cv::distanceTransform(free, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // r = (d - 2 h) in metres, h = sqrt(1/2) cells; shrunk by a float's relative error and a
  // thousandth of a cell so that the float transform never overstates it.
  const double res = grid.resolution;
  for (std::uint32_t y = 0; y < height_; ++y) {
    const auto* row = distance.ptr<float>(static_cast<int>(y));
    for (std::uint32_t x = 0; x < width_; ++x) {
      const double d = static_cast<double>(row[x]) * (1.0 - 1e-6);
      const double r = (d - std::sqrt(2.0) - 1e-3) * res;
      radius_[std::size_t{y} * width_ + x] = r > 0.0 ? static_cast<float>(r) : 0.0F;
    }
  }
}

}  // namespace react::sim
