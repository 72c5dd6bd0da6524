// react_fastdds_typeobject_peer: another Fast DDS 2.9 application on the domain, built the way
// fastddsgen -typeobject builds one: it registers the TypeObjects of its own type (foreign.idl)
// and announces them, complete, with every writer and reader. A Fast DDS 2.9 participant that
// does not know the type and builds a dynamic type from that crashes; REACT's do not
// (tests/interop/interop_test.cpp). Prints "ready" once its writer and reader exist, then
// writes a sample every 50 ms until SIGINT or SIGTERM. The domain id comes from REACT_DOMAIN_ID.
// It refuses to start unless a complete TypeObject of its type is registered.

#include <fastrtps/types/TypeObjectFactory.h>
#include <foreign.h>
#include <foreignPubSubTypes.h>
#include <foreignTypeObject.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <iostream>
#include <string>
#include <thread>

namespace {

namespace fdds = eprosima::fastdds::dds;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int fail(const std::string& why) {
  std::cerr << "react_fastdds_typeobject_peer: " << why << "\n";
  return 1;
}

}  // namespace

int main() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const char* domain_text = std::getenv("REACT_DOMAIN_ID");
  char* end = nullptr;
  const long domain = domain_text == nullptr ? 0 : std::strtol(domain_text, &end, 10);
  if (domain_text != nullptr &&
      (end == domain_text || *end != '\0' || domain < 0 || domain > 232)) {
    return fail("REACT_DOMAIN_ID: not a domain id (0..232)");
  }

  // The TypeObjects its endpoints announce; without a complete one this peer tests nothing.
  registerforeignTypes();
  if (eprosima::fastrtps::types::TypeObjectFactory::get_instance()->get_type_object(
          "foreign::Path", true) == nullptr) {
    return fail("no complete TypeObject of foreign::Path registered");
  }
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name("fastdds_typeobject_peer");
  fdds::DomainParticipant* participant =
      fdds::DomainParticipantFactory::get_instance()->create_participant(
          static_cast<fdds::DomainId_t>(domain), qos);
  if (participant == nullptr) return fail("cannot create a participant");
  fdds::TypeSupport type(new foreign::PathPubSubType());
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    return fail("cannot register foreign::Path");
  }
  fdds::Topic* topic =
      participant->create_topic("foreign/path", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (topic == nullptr || publisher == nullptr || subscriber == nullptr) {
    return fail("cannot create the topic, publisher or subscriber");
  }
  fdds::DataWriter* writer = publisher->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT);
  fdds::DataReader* reader = subscriber->create_datareader(topic, fdds::DATAREADER_QOS_DEFAULT);
  if (writer == nullptr || reader == nullptr) return fail("cannot create the writer or reader");
  std::cout << "ready" << std::endl;

  foreign::Path path;
  path.label("somebody else's path");
  path.points().resize(3);
  while (g_stop == 0) {
    writer->write(&path);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}
