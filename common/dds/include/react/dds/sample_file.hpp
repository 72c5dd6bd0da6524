#pragma once

#include <filesystem>

#include "react/core/result.hpp"
#include "react/dds/topics.hpp"
#include "react/dds/validation.hpp"

// One topic sample kept in a file, in the topic's wire encoding (the CDR serialization of its
// IDL type), so that a process restarted goes on from what its previous life published
// (react_manager --state: the last formation). Reading applies every check a received sample
// passes (conversion.hpp); a file of another type, truncated or invalid is refused with the
// reason. Writing replaces the file atomically (a temporary file, fsync, rename): a crash
// leaves the old sample or the new one. sample_file_test in tests/dds.
//
// The file: the line "react-sample <type name> <payload bytes>\n", then the payload.
// Instantiated for FormationTopic.
namespace react::dds {

// Errors: the sample fails the topic's checks, the file cannot be written.
template <class Topic>
Result<bool> save_sample(const std::filesystem::path& file, const typename Topic::Sample& sample);

// Errors: no such file or unreadable, another type, a bad length, undecodable or invalid.
template <class Topic>
Result<typename Topic::Sample> load_sample(const std::filesystem::path& file,
                                           const RobotRoster& roster);

}  // namespace react::dds
