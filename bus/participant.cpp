// The participant and topics of dds_entities.hpp.
#include <fmt/format.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "bus/dds_entities.hpp"
#include "bus/permissions.hpp"

namespace slp::bus_detail {
namespace {

// One DDS participant per domain and process, shared by every Participant of that domain (the run's
// cell and its listing of the announcements, the slave and its announcer): Cyclone DDS 0.10.2 marks
// the builtin discovery readers of a second participant of a process "in sync" with a remote
// writer of discovery data as soon as the first participant's are catching up on it
// (`proxy_writer_add_connection`, eclipse-cyclonedds/cyclonedds issue 1874). When the first
// participant goes before it has caught up, the second never receives what it missed: the remote
// slave's readers and writers are never discovered, and the run's first request waits its start
// limit for nothing (docs/devices.md, "Discovery"). One participant has no second to miss it.
// Cyclone makes a domain once per process too: the last Participant to go deletes both (deleting
// a domain deletes every participant in it).
struct DomainUse {
  dds_entity_t domain = 0;  // 0: Cyclone's own domain, made with the participant
  dds_entity_t participant = 0;
  int users = 0;
};
std::mutex domains_mutex;
std::map<std::uint32_t, DomainUse> domains;

}  // namespace

std::string security_configuration(const std::string& folder) {
  // docs/devices.md, "A secured cell": the three plug-ins Debian ships beside libddsc, and this
  // participant's files as tools/make-secure-cell lays them out.
  const std::string plugins = SLP_DDS_SECURITY_DIR;
  const auto file = [&](const char* name) { return fmt::format("file:{}/{}", folder, name); };
  return fmt::format(
      "<Security><Authentication>"
      "<Library path=\"{0}/libdds_security_auth.so\" initFunction=\"init_authentication\" "
      "finalizeFunction=\"finalize_authentication\"/>"
      "<IdentityCertificate>{1}</IdentityCertificate><IdentityCA>{2}</IdentityCA>"
      "<PrivateKey>{3}</PrivateKey></Authentication>"
      "<AccessControl><Library path=\"{0}/libdds_security_ac.so\" initFunction=\"init_access_control\" "
      "finalizeFunction=\"finalize_access_control\"/>"
      "<PermissionsCA>{2}</PermissionsCA><Governance>{4}</Governance><Permissions>{5}</Permissions>"
      "</AccessControl>"
      "<Cryptographic><Library path=\"{0}/libdds_security_crypto.so\" initFunction=\"init_crypto\" "
      "finalizeFunction=\"finalize_crypto\"/></Cryptographic></Security>",
      plugins, file("cert.pem"), file("ca.pem"), file("key.pem"), file("governance.p7s"),
      file("permissions.p7s"));
}

std::string domain_configuration(const BusOptions& options) {
  const std::string security =
      options.security.empty() ? std::string() : security_configuration(options.security);
  if (options.loopback) {
    std::string xml = loopback_configuration();
    xml.insert(xml.rfind("</Domain>"), security);
    return xml;
  }
  // On the network: Cyclone's own configuration, then the security section.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const std::string own = uri != nullptr && *uri != '\0' ? std::string(uri) + "," : std::string();
  return own + "<CycloneDDS><Domain Id=\"any\">" + security + "</Domain></CycloneDDS>";
}

dds_entity_t checked(dds_entity_t result, const char* what, const BusOptions& options) {
  if (result < 0) {
    throw std::runtime_error(fmt::format("cannot {} on the bus (domain {}, partition `{}`): {}", what,
                                         options.domain, options.partition, dds_strretcode(result)));
  }
  return result;
}

namespace {

// A secured participant's permissions outside their validity (docs/devices.md, "A secured cell"):
// DDS Security would refuse to make the participant, in its own words on the standard error and
// with slp's "cannot join the domain: Error"; every other participant of the cell would refuse it.
void check_permissions(const BusOptions& options) {
  if (options.security.empty()) return;
  const std::optional<PermissionsValidity> validity = permissions_validity(options.security);
  if (!validity) return;
  const std::string problem = permissions_problem(*validity, seconds_now());
  if (problem.empty()) return;
  throw std::runtime_error(fmt::format(
      "cannot join the secured cell on the bus (domain {}, partition `{}`): {}: DDS Security refuses a "
      "participant whose permissions are not valid now, and so does every participant of the cell; have "
      "the cell's authority sign new permissions (tools/make-secure-cell)",
      options.domain, options.partition, problem));
}

}  // namespace

Participant::Participant(const BusOptions& options) : options_(options) {
  check_permissions(options_);
  {
    const std::lock_guard lock(domains_mutex);
    DomainUse& use = domains[options_.domain];
    if (use.users == 0) {
      try {
        if (options_.loopback || !options_.security.empty()) {
          use.domain = checked(
              dds_create_domain(options_.domain, domain_configuration(options_).c_str()),
              options_.security.empty() ? "make the loopback domain" : "make the secured domain", options_);
        }
        use.participant =
            checked(dds_create_participant(options_.domain, nullptr, nullptr), "join the domain", options_);
      } catch (...) {
        if (use.domain > 0) dds_delete(use.domain);
        domains.erase(options_.domain);
        throw;
      }
    }
    ++use.users;
    participant_ = use.participant;
  }
  try {
    dds_qos_t* qos = dds_create_qos();
    const char* partition = options_.partition.c_str();
    dds_qset_partition(qos, 1, &partition);
    publisher_ = Entity(dds_create_publisher(participant_, qos, nullptr));
    subscriber_ = Entity(dds_create_subscriber(participant_, qos, nullptr));
    dds_delete_qos(qos);
    checked(publisher_.get(), "make a publisher", options_);
    checked(subscriber_.get(), "make a subscriber", options_);
  } catch (...) {
    release();
    throw;
  }
}

Participant::~Participant() { release(); }

void Participant::release() {
  // This Participant's own entities first (its readers and writers with their subscriber and
  // publisher, then its topics), then the shared participant and domain when it is the last.
  subscriber_.reset();
  publisher_.reset();
  topics_.clear();
  const std::lock_guard lock(domains_mutex);
  DomainUse& use = domains[options_.domain];
  if (--use.users == 0) {
    dds_delete(use.participant);
    if (use.domain > 0) dds_delete(use.domain);
    domains.erase(options_.domain);
  }
}

namespace {

// devices.md, "On the wire": reliable, keep-last per device key, automatic liveliness with a
// lease. Transient-local: a reply written before the slave has discovered the client's reader
// still reaches it (the client drops what it did not ask for by `seq`).
// The lease: a writer offers it, a reader accepts any (a writer's lease must not be longer than
// the one its reader asks for, so the readers ask for none).
dds_qos_t* protocol_qos(dds_duration_t lease) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, lease);
  return qos;
}

// A streamed sensor's samples (devices.md, "Streamed sensors"): only the latest one counts, so
// best-effort, the last per key, and nothing kept for a reader that comes later.
dds_qos_t* stream_qos(dds_duration_t lease) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, lease);
  return qos;
}

dds_duration_t lease_of(const BusOptions& options) {
  return static_cast<dds_duration_t>(options.lease_s * 1e9);
}

}  // namespace

dds_entity_t Participant::topic(const dds_topic_descriptor_t* type, std::string_view name) {
  dds_qos_t* qos = protocol_qos(DDS_INFINITY);
  const std::string topic_name(name);
  const dds_entity_t topic = dds_create_topic(participant_, type, topic_name.c_str(), qos, nullptr);
  dds_delete_qos(qos);
  topics_.emplace_back(checked(topic, "make a topic", options_));
  return topic;
}

dds_entity_t Participant::writer(dds_entity_t topic, bool stream) {
  dds_qos_t* qos = stream ? stream_qos(lease_of(options_)) : protocol_qos(lease_of(options_));
  const dds_entity_t writer = dds_create_writer(publisher_.get(), topic, qos, nullptr);
  dds_delete_qos(qos);
  return checked(writer, "make a writer", options_);
}

dds_entity_t Participant::reader(dds_entity_t topic, bool stream, const dds_listener_t* listener) {
  dds_qos_t* qos = stream ? stream_qos(DDS_INFINITY) : protocol_qos(DDS_INFINITY);
  // A stream's reader keeps the last 16 samples of each sensor, not 1: every sample received since
  // the run last took is judged on its own (dds_cell.cpp, `keep`), so that one refused sample that
  // came last does not hide the good one before it.
  if (stream) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  // A request or reply reader keeps the last 256 of each key, not 16: a flood on one key (a monitor
  // reading the run's own sensor thousands of times a second) must not push a run's request or
  // reply out of the history before it is taken (issue 23, item 6). Only what waits is stored.
  if (!stream) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 256);
  const dds_entity_t reader = dds_create_reader(subscriber_.get(), topic, qos, listener);
  dds_delete_qos(qos);
  return checked(reader, "make a reader", options_);
}

}  // namespace slp::bus_detail
