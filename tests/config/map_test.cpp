#include "react/config/map.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace react::config {
namespace {

using testing::data_dir;
using testing::data_file;
using testing::error_text;

// A map.yaml naming the test image by absolute path (parse_* resolves against the current
// directory, which the test does not control), followed by `extra` lines.
std::string map_yaml(std::string_view extra) {
  return "image: " + data_file("tiny_map/tiny.png") +
         "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n" + std::string(extra);
}

std::string map_error(std::string_view extra) {
  return error_text([&] { parse_map_metadata(map_yaml(extra), "map.yaml"); });
}

TEST(MapMetadata, LoadsAndResolvesTheImageAgainstTheMapFile) {
  const MapMetadata map = load_map_metadata(data_dir() / "tiny_map" / "map.yaml");
  EXPECT_EQ(map.source, data_file("tiny_map/map.yaml"));
  EXPECT_EQ(map.image, data_dir() / "tiny_map" / "tiny.png");
  EXPECT_DOUBLE_EQ(map.resolution, 0.1);
  EXPECT_DOUBLE_EQ(map.origin.position.x(), -1.0);
  EXPECT_DOUBLE_EQ(map.origin.position.y(), 2.0);
  EXPECT_DOUBLE_EQ(map.origin.heading, 0.5);
  EXPECT_TRUE(map.negate);
  EXPECT_DOUBLE_EQ(map.occupied_thresh, 0.7);
  EXPECT_DOUBLE_EQ(map.free_thresh, 0.2);
  EXPECT_EQ(map.mode, MapMode::kScale);
}

TEST(MapMetadata, Defaults) {
  const MapMetadata map = parse_map_metadata(map_yaml(""), "map.yaml");
  EXPECT_FALSE(map.negate);
  EXPECT_DOUBLE_EQ(map.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(map.free_thresh, 0.196);
  EXPECT_EQ(map.mode, MapMode::kTrinary);
}

TEST(MapMetadata, ModeNames) {
  EXPECT_EQ(to_string(MapMode::kTrinary), "trinary");
  EXPECT_EQ(to_string(MapMode::kScale), "scale");
  EXPECT_EQ(to_string(MapMode::kRaw), "raw");
  EXPECT_EQ(parse_map_metadata(map_yaml("mode: raw\n"), "m").mode, MapMode::kRaw);
  EXPECT_EQ(map_error("mode: binary\n"),
            "map.yaml: mode: expected trinary, scale or raw, got 'binary' (line 4, column 7)");
}

TEST(MapMetadata, ImageMustExist) {
  const std::string file = data_file("map_missing_image.yaml");
  EXPECT_EQ(
      error_text([&] { load_map_metadata(file); }),
      file + ": image: file does not exist: " + data_file("missing.png") + " (line 2, column 8)");
  EXPECT_EQ(error_text([] { parse_map_metadata("image: ''\n", "map.yaml"); }),
            "map.yaml: image: must not be empty (line 1, column 8)");
  EXPECT_EQ(
      error_text([] { parse_map_metadata("image: " + data_dir().string() + "\n", "m.yaml"); }),
      "m.yaml: image: not a regular file: " + data_dir().string() + " (line 1, column 8)");
}

TEST(MapMetadata, RequiredKeys) {
  EXPECT_EQ(error_text([] {
              parse_map_metadata("image: " + data_file("tiny_map/tiny.png") + "\n", "map.yaml");
            }),
            "map.yaml: resolution: missing required key (line 1, column 1)");
}

TEST(MapMetadata, ResolutionPositive) {
  EXPECT_EQ(error_text([] {
              parse_map_metadata("image: " + data_file("tiny_map/tiny.png") +
                                     "\nresolution: 0\norigin: [0, 0, 0]\n",
                                 "map.yaml");
            }),
            "map.yaml: resolution: must be > 0, got 0 (line 2, column 13)");
}

TEST(MapMetadata, OriginIsXYYaw) {
  EXPECT_EQ(error_text([] {
              parse_map_metadata("image: " + data_file("tiny_map/tiny.png") +
                                     "\nresolution: 0.05\norigin: [0, 0]\n",
                                 "map.yaml");
            }),
            "map.yaml: origin: expected [x, y, yaw], got 2 elements (line 3, column 9)");
  EXPECT_EQ(error_text([] {
              parse_map_metadata("image: " + data_file("tiny_map/tiny.png") +
                                     "\nresolution: 0.05\norigin: [0, 0, north]\n",
                                 "map.yaml");
            }),
            "map.yaml: origin[2]: expected number, got 'north' (line 3, column 16)");
}

TEST(MapMetadata, NegateIsZeroOrOne) {
  EXPECT_EQ(map_error("negate: 2\n"),
            "map.yaml: negate: expected 0 or 1, got 2 (line 4, column 9)");
  EXPECT_EQ(map_error("negate: true\n"),
            "map.yaml: negate: expected integer, got 'true' (line 4, column 9)");
}

TEST(MapMetadata, Thresholds) {
  EXPECT_EQ(map_error("occupied_thresh: 1.5\n"),
            "map.yaml: occupied_thresh: must be in [0, 1], got 1.5 (line 4, column 18)");
  EXPECT_EQ(map_error("free_thresh: -0.1\n"),
            "map.yaml: free_thresh: must be in [0, 1], got -0.1 (line 4, column 14)");
  EXPECT_EQ(map_error("occupied_thresh: 0.5\nfree_thresh: 0.5\n"),
            "map.yaml: free_thresh: must be < occupied_thresh (0.5), got 0.5 (line 5, column 14)");
  EXPECT_NO_THROW(parse_map_metadata(map_yaml("occupied_thresh: 1\nfree_thresh: 0\n"), "m"));
}

TEST(MapMetadata, UnknownKey) {
  EXPECT_EQ(map_error("occupied_threshold: 0.6\n"),
            "map.yaml: occupied_threshold: unknown key (expected one of: image, resolution, "
            "origin, negate, occupied_thresh, free_thresh, mode) (line 4, column 1)");
}

}  // namespace
}  // namespace react::config
