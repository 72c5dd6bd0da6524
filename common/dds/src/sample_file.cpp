#include "react/dds/sample_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "pubsub_types.hpp"
#include "react/dds/conversion.hpp"

namespace react::dds {
namespace {

constexpr std::string_view kMagic = "react-sample";

Error file_error(const std::filesystem::path& file, const std::string& what) {
  return Error{file.string() + ": " + what};
}

// Writes all of `bytes` to a new file and flushes it to the disk.
Result<bool> write_synced(const std::filesystem::path& file, const std::string& bytes) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return file_error(file, std::string("cannot create: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return file_error(file, "cannot write: " + reason);
    }
    done += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  if (synced != 0 || closed != 0) {
    return file_error(file,
                      std::string("cannot flush: ") + std::strerror(synced ? synced : closed));
  }
  return true;
}

}  // namespace

template <class Topic>
Result<bool> save_sample(const std::filesystem::path& file, const typename Topic::Sample& sample) {
  MessageOf_t<Topic> msg;
  to_msg(sample, msg);
  if (const std::optional<Rejection> bad = check(msg, RobotRoster::any())) {
    return file_error(file, "not saved, the sample is invalid: " + bad->detail);
  }
  typename PubSubTypeOf<Topic>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) return file_error(file, "not saved: serialization failed");
  std::string bytes = std::string(kMagic) + " " + std::string(Topic::kTypeName) + " " +
                      std::to_string(payload.length) + "\n";
  bytes.append(reinterpret_cast<const char*>(payload.data), payload.length);

  std::filesystem::path partial = file;
  partial += ".partial";
  std::error_code error;
  if (Result<bool> written = write_synced(partial, bytes); !written.ok()) {
    std::filesystem::remove(partial, error);
    return written;
  }
  std::filesystem::rename(partial, file, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(partial, error);
    return file_error(file, "cannot replace: " + reason);
  }
  return true;
}

template <class Topic>
Result<typename Topic::Sample> load_sample(const std::filesystem::path& file,
                                           const RobotRoster& roster) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return file_error(file, std::string("cannot open: ") + std::strerror(errno));
  std::string header;
  if (!std::getline(in, header)) return file_error(file, "empty");
  std::istringstream fields(header);
  std::string magic;
  std::string type_name;
  long long length = -1;
  fields >> magic >> type_name >> length;
  if (magic != kMagic || !fields) {
    return file_error(file, "not a sample file (its first line is not \"" + std::string(kMagic) +
                                " TYPE BYTES\")");
  }
  if (type_name != Topic::kTypeName) {
    return file_error(file, "holds a " + type_name + ", not a " + std::string(Topic::kTypeName));
  }
  const std::vector<char> body((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  if (length <= 0 || static_cast<std::size_t>(length) != body.size()) {
    return file_error(file, "says " + std::to_string(length) + " payload bytes but holds " +
                                std::to_string(body.size()) + " (truncated?)");
  }
  typename PubSubTypeOf<Topic>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(length));
  std::memcpy(payload.data, body.data(), body.size());
  payload.length = static_cast<std::uint32_t>(length);
  MessageOf_t<Topic> msg;
  bool decoded = false;
  try {
    decoded = type.deserialize(&payload, &msg);
  } catch (...) {
    decoded = false;
  }
  if (!decoded) return file_error(file, "cannot be decoded as a " + type_name);
  if (const std::optional<Rejection> bad = check(msg, roster)) {
    return file_error(file, "invalid " + type_name + " (" + std::string(to_string(bad->reason)) +
                                "): " + bad->detail);
  }
  typename Topic::Sample sample;
  from_msg(msg, sample);
  return sample;
}

template Result<bool> save_sample<FormationTopic>(const std::filesystem::path&, const Formation&);
template Result<Formation> load_sample<FormationTopic>(const std::filesystem::path&,
                                                       const RobotRoster&);

}  // namespace react::dds
