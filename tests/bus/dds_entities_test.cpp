#include "bus/dds_entities.hpp"

#include <catch2/catch.hpp>

#include "bus/wire_names.hpp"
#include "slp_msgs.h"

using namespace slp;
using namespace slp::bus_detail;

TEST_CASE("every Participant of a domain in a process is one DDS participant, the last to go deletes it",
          "[bus]") {
  // A second DDS participant in a process can miss a slave's discovery data for good when the first
  // goes while catching up on it (participant.cpp): a run's listing of the announcements and its
  // cell, or a slave and its announcer, are one participant each process.
  BusOptions options;
  options.domain = 207;
  dds_entity_t shared = 0;
  {
    Participant cell(options);
    BusOptions other_partition = options;
    other_partition.partition = "elsewhere";
    Participant listing(other_partition);
    CHECK(listing.participant() == cell.participant());
    shared = cell.participant();
    listing.reader(listing.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
  }
  // Both gone: the participant with them, and a new one can join the domain afresh.
  dds_entity_t children[1];
  CHECK(dds_get_children(shared, children, 1) < 0);
  Participant again(options);
  CHECK(again.participant() > 0);
  const dds_entity_t writer =
      again.writer(again.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
  CHECK(writer > 0);
}

TEST_CASE("a Participant that goes deletes its own readers and writers, not the other's", "[bus]") {
  BusOptions options;
  options.domain = 207;
  Participant slave(options);
  const dds_entity_t writer =
      slave.writer(slave.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
  dds_entity_t reader = 0;
  {
    Participant listing(options);
    reader = listing.reader(listing.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
    dds_publication_matched_status_t matched{};
    CHECK(dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK);
  }
  dds_subscription_matched_status_t gone{};
  CHECK(dds_get_subscription_matched_status(reader, &gone) < 0);  // deleted with its Participant
  slp_msgs_msg_dds__SensorReply_ sample{};
  CHECK(dds_write(writer, &sample) == DDS_RETCODE_OK);  // the other's writer lives on
}
