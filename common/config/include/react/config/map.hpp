#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "react/core/geometry.hpp"

// The metadata of an occupancy map in the usual map.yaml + image convention (reference in
// docs/configuration.md). The image itself is not decoded here.
namespace react::config {

// How pixel values become occupancy.
enum class MapMode {
  kTrinary,  // "trinary": occupied / free / unknown by the two thresholds
  kScale,    // "scale": occupied and free as in trinary, in between scaled linearly
  kRaw,      // "raw": the pixel value is the occupancy
};

// "trinary", "scale" or "raw".
std::string_view to_string(MapMode mode);

// map.yaml. A pixel of value v (0..255) has occupancy p = (255 - v) / 255, or v / 255 with
// negate; p > occupied_thresh is occupied, p < free_thresh is free.
struct MapMetadata {
  std::string source;                // file it was loaded from (for messages); not a key
  std::filesystem::path image;       // image: required, resolved against the map.yaml's directory;
                                     //   the file must exist
  double resolution = 0.0;           // resolution [m/pixel]: required, > 0
  Pose2 origin;                      // origin [x, y, yaw] [m, m, rad]: required; world pose of the
                                     //   lower-left pixel's lower-left corner
  bool negate = false;               // negate: 0 or 1; default 0
  double occupied_thresh = 0.65;     // occupied_thresh, in [0, 1]; default 0.65
  double free_thresh = 0.196;        // free_thresh, in [0, 1] and < occupied_thresh; default 0.196
  MapMode mode = MapMode::kTrinary;  // mode: trinary | scale | raw; default trinary

  // Compares every field, `source` included.
  bool operator==(const MapMetadata&) const = default;
};

// Reads and validates a map.yaml. Throws ConfigError.
MapMetadata load_map_metadata(const std::filesystem::path& file);
// The same from text (the image is resolved against the current directory); `source_name`
// names it in errors. Throws ConfigError.
MapMetadata parse_map_metadata(std::string_view yaml, std::string_view source_name);

}  // namespace react::config
