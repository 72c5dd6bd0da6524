#include "react/config/map.hpp"

#include "reader.hpp"

namespace react::config {
namespace {

using detail::format_number;
using detail::MapReader;

MapMetadata read_map_metadata(const detail::Document& document) {
  MapMetadata map;
  map.source = document.source.name;
  MapReader root = detail::root_map(document);

  root.required("image", map.image, detail::existing_file());
  root.required("resolution", map.resolution, detail::greater_than(0.0));
  map.origin = root.required_value("origin").as_pose("[x, y, yaw]");

  int negate = 0;
  root.optional("negate", negate, [](std::int64_t value) -> std::optional<std::string> {
    if (value == 0 || value == 1) {
      return std::nullopt;
    }
    return "expected 0 or 1, got " + format_number(value);
  });
  map.negate = negate == 1;

  const auto unit_interval = detail::in_closed(0.0, 1.0);
  root.optional("occupied_thresh", map.occupied_thresh, unit_interval);
  root.optional("free_thresh", map.free_thresh, unit_interval);
  if (map.free_thresh >= map.occupied_thresh) {
    root.fail_at("free_thresh", "must be < occupied_thresh (" + format_number(map.occupied_thresh) +
                                    "), got " + format_number(map.free_thresh));
  }
  root.optional_enum(
      "mode", map.mode,
      {{"trinary", MapMode::kTrinary}, {"scale", MapMode::kScale}, {"raw", MapMode::kRaw}});
  root.finish();
  return map;
}

}  // namespace

std::string_view to_string(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "unknown";
}

MapMetadata load_map_metadata(const std::filesystem::path& file) {
  return read_map_metadata(detail::read_document(file));
}

MapMetadata parse_map_metadata(std::string_view yaml, std::string_view source_name) {
  return read_map_metadata(detail::parse_document(yaml, source_name));
}

}  // namespace react::config
