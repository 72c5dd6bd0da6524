// react_fastdds_typeobject_peer: another Fast DDS 2.9 application on the domain, built the way
// fastddsgen -typeobject builds one: it registers the TypeObjects of its own type (foreign.idl)
// and announces them, complete, with every writer and reader. A Fast DDS 2.9 participant that
// does not know the type and builds a dynamic type from that crashes; REACT's do not
// (tests/interop/interop_test.cpp). Prints "ready" once its writer and reader exist, then
// writes a sample every 50 ms until SIGINT or SIGTERM. The domain id comes from REACT_DOMAIN_ID.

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

}  // namespace

int main() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const char* domain_text = std::getenv("REACT_DOMAIN_ID");
  const int domain = domain_text == nullptr ? 0 : std::atoi(domain_text);

  registerforeignTypes();  // the TypeObjects its endpoints announce
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name("fastdds_typeobject_peer");
  fdds::DomainParticipant* participant =
      fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
  if (participant == nullptr) {
    std::cerr << "react_fastdds_typeobject_peer: cannot create a participant\n";
    return 1;
  }
  fdds::TypeSupport type(new foreign::PathPubSubType());
  type.register_type(participant);
  fdds::Topic* topic =
      participant->create_topic("foreign/path", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataWriter* writer = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)
                                 ->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT);
  fdds::DataReader* reader = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)
                                 ->create_datareader(topic, fdds::DATAREADER_QOS_DEFAULT);
  if (writer == nullptr || reader == nullptr) {
    std::cerr << "react_fastdds_typeobject_peer: cannot create the writer or the reader\n";
    return 1;
  }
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
