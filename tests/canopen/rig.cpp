#include "rig.hpp"

#include <stdexcept>

#include "loopback_bus.hpp"

namespace react::canopen::test {
namespace {

std::unique_ptr<can::CanBus> open_or_throw(const can::BusOptions& options) {
  auto bus = can::open_bus(options);
  if (!bus) throw std::runtime_error("cannot open bus: " + bus.error().message);
  return std::move(bus).value();
}

}  // namespace

BusFactory loopback_factory() {
  auto hub = std::make_shared<LoopbackHub>();
  return [hub]() -> std::unique_ptr<can::CanBus> { return LoopbackHub::open(hub); };
}

BusFactory udp_factory(const std::string& stem) {
  can::BusOptions options;
  options.kind = can::BusKind::kUdp;
  options.interface = unique_bus_name(stem);
  return [options] { return open_or_throw(options); };
}

BusFactory socketcan_factory(const std::string& interface) {
  can::BusOptions options;
  options.kind = can::BusKind::kSocketCan;
  options.interface = interface;
  return [options] { return open_or_throw(options); };
}

RigOptions default_rig_options() {
  RigOptions options;
  options.traction.node = options.driver.traction_node;
  options.traction.kind = DriveKind::kTraction;
  options.steering.node = options.driver.steering_node;
  options.steering.kind = DriveKind::kSteering;
  return options;
}

Rig::Rig(const BusFactory& make, const RigOptions& rig_options)
    : options(rig_options), master_bus(make()), drive_bus(make()) {
  driver = std::make_unique<Cia402Driver>(*master_bus, options.driver);
  traction = std::make_unique<VirtualCia402Drive>(*drive_bus, options.traction);
  steering = std::make_unique<VirtualCia402Drive>(*drive_bus, options.steering);
  master = sim.add(*master_bus, {driver.get()});
  drives = sim.add(*drive_bus, {traction.get(), steering.get()});
  sim.endpoint(master).before_update = [this](TimeNs now) {
    if (!controlling_ || now < next_command_) return;
    driver->command(speed_, steering_, now);
    last_command_ = now;
    next_command_ = now + 20 * kMs;
  };
}

bool Rig::bring_up(TimeNs limit) {
  traction->power_on(sim.now());
  steering->power_on(sim.now());
  driver->start(sim.now());
  sim.settle();
  return sim.run_until([this] { return driver->status().ready; }, limit);
}

void Rig::control(double speed_mps, double steering_rad) {
  if (!controlling_) next_command_ = sim.now();
  controlling_ = true;
  speed_ = speed_mps;
  steering_ = steering_rad;
}

double Rig::traction_speed() const {
  return traction_metres(options.driver.traction, traction->velocity());
}

double Rig::steering_angle() const {
  return steering_radians(options.driver.steering, steering->position());
}

}  // namespace react::canopen::test
