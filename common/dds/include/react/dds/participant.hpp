#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "react/dds/discovery.hpp"

// A Fast DDS domain participant built from configuration. Fast DDS headers stay out of this
// header; publishers and subscribers reach the participant through the library's internals.
namespace react::dds {

// A DDS entity could not be created or configured; the message says which and why.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// DDS Security with Fast DDS's built-in plugins (PKI-DH authentication, Access-Permissions,
// AES-GCM-GMAC cryptography): the files of one identity, as deploy/security/make_security.sh
// writes them. Paths; each must exist.
struct SecurityFiles {
  std::string identity_ca;           // the CA that signed every identity (ca.pem)
  std::string identity_certificate;  // this participant's certificate (NAME/cert.pem)
  std::string private_key;           // its private key (NAME/key.pem)
  std::string permissions_ca;        // the CA that signed the documents (ca.pem)
  std::string governance;            // the domain's rules (governance.p7s)
  std::string permissions;           // what this identity may publish and read (permissions.p7s)
};

// Where a participant's configuration comes from. Precedence, highest first:
//   domain id: `domain_id`, then the REACT_DOMAIN_ID environment variable, then 0;
//   QoS: the participant profile `profile` from `profiles_file`; if `profiles_file` is empty,
//        the profile `profile` if any profiles file loaded in this process defines it (the
//        file Fast DDS loads itself, FASTRTPS_DEFAULT_PROFILES_FILE or
//        DEFAULT_FASTRTPS_PROFILES.xml in the working directory, or one an earlier
//        participant of this process loaded); else Fast DDS's defaults (UDPv4 + shared
//        memory, multicast discovery).
// The participant must outlive its publishers and subscribers (destroying it first aborts).
struct ParticipantOptions {
  // Participant name shown by discovery tools, e.g. "react_agent/3".
  std::string name = "react";
  // DDS domain id, 0..232. Unset: REACT_DOMAIN_ID, else 0.
  std::optional<int> domain_id;
  // Fast DDS XML profiles file (config/dds/*.xml). Must exist and load when set.
  std::string profiles_file;
  // Name of the <participant profile_name="..."> to use. Required to exist in `profiles_file`
  // when that is set; optional in an environment-provided file.
  std::string profile = "react_participant";
  // DDS Security; none: off. With it the participant authenticates, may only publish and read
  // what its permissions grant, and talks only to participants of the same CA.
  std::optional<SecurityFiles> security;
};

// Resolves the domain id: `configured`, else `environment` (the value of REACT_DOMAIN_ID, may
// be null), else 0. Throws DdsError if the chosen value is not an integer in 0..232.
int resolve_domain_id(std::optional<int> configured, const char* environment);

// What to log when the profile asks for socket receive buffers of `requested` bytes and the
// kernel grants at most `rmem_max` (net.core.rmem_max), which Linux enforces without an error.
// Empty when nothing was asked for (0), the limit is unknown (< 0) or it suffices. Every
// Participant logs it (warning) at creation.
std::optional<std::string> receive_buffer_warning(std::uint64_t requested, long long rmem_max);

// A participant takes nothing from what the others announce of their types but the type name:
// endpoints match by topic and type name, as plain IDL needs, and the TypeObjects and XTypes
// TypeInformation of remote endpoints are dropped as they are discovered, before Fast DDS 2.9
// builds dynamic types from them (which crashes on sequences of types it does not know). It
// announces none of its own (docs/messages.md, "Interoperability").
class Participant {
 public:
  // `on_discovery`, if set, hears of every other participant and endpoint on the domain from
  // the first discovery on. Throws DdsError.
  explicit Participant(const ParticipantOptions& options = {}, DiscoveryCallback on_discovery = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const;
  const std::string& name() const;
  // Which profile configured the participant ("" for Fast DDS defaults).
  const std::string& profile_used() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace react::dds
