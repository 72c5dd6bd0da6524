#include "react/inspect/session.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "react/log/logging.hpp"

namespace react::inspect {

void log_to_stderr() {
  // Before any configuration is read: log::configure does the same for spdlog later.
  spdlog::set_default_logger(spdlog::stderr_color_mt("react_inspect"));
  app::dds_log_to_stderr();
}

std::optional<Session> open_session(std::string_view process, const app::CommonOptions& common,
                                    bool config_given, std::optional<int> domain,
                                    std::ostream& err) {
  Session session;
  std::error_code ignored;
  if (!config_given && !std::filesystem::exists(common.config_file, ignored)) {
    if (!log::configure(common.log_level, process)) {
      err << process << ": --log-level: unknown level '" << common.log_level << "' (one of "
          << log::kLevelNames << ")\n";
      return std::nullopt;
    }
    err << process << ": note: " << common.config_file.string()
        << " not found; using Fast DDS defaults and accepting any robot id (--config FILE to "
           "use one)\n";
    session.participant.name = std::string(process);
  } else {
    std::optional<config::SystemConfig> system = app::start_process(process, common);
    if (!system) return std::nullopt;
    session.participant = app::participant_options(*system, std::string(process));
    session.roster = dds::RobotRoster(system->fleet.robot_ids());
    session.from_config = true;
  }
  if (domain) session.participant.domain_id = domain;
  try {
    // Checked here so that a bad REACT_DOMAIN_ID is a configuration error (exit 2), not a
    // failure to create the participant later.
    session.participant.domain_id =
        dds::resolve_domain_id(session.participant.domain_id, std::getenv("REACT_DOMAIN_ID"));
  } catch (const dds::DdsError& e) {
    err << process << ": " << e.what() << "\n";
    return std::nullopt;
  }
  return session;
}

}  // namespace react::inspect
