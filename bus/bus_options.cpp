#include "bus/bus_options.hpp"

namespace slp {

std::string loopback_configuration() {
  // Bound to the loopback interface, no multicast, and the peers to look for on 127.0.0.1 only:
  // discovery by unicast to each participant index of the machine (devices.md, "What must hold").
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
}

}  // namespace slp
