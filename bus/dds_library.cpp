// Cyclone DDS loaded when the bus is first used, not when slp starts (docs/performance.md, "Start-up
// without the bus"). Linked at start, libddsc and what it needs (OpenSSL, iceoryx) cost every command
// some 7 million instructions of the dynamic linker's symbol lookups and a few hundred page faults,
// more than `slp check` of a small program takes; most commands never touch the bus.
//
// So slp does not link libddsc: this file defines each Cyclone function the bus calls, and each of
// them calls the library's own, found by dlsym in the library dlopen'd at the first call. A program
// that links libddsc as well (the bus tests) calls the library's through these: the same functions.
// A Cyclone function the bus starts to call must be added here (the link of `slp` says which).

#include <dds/dds.h>
#include <dlfcn.h>

#include <stdexcept>
#include <string>

#ifndef SLP_DDS_LIBRARY
#error "SLP_DDS_LIBRARY: the file name of libddsc to load (bus/CMakeLists.txt)"
#endif

namespace {

void* library() {
  static void* const handle = [] {
    void* h = dlopen(SLP_DDS_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
      const char* why = dlerror();
      throw std::runtime_error(
          std::string("cannot load Cyclone DDS (" SLP_DDS_LIBRARY "), which the bus needs: ") +
          (why ? why : "unknown error"));
    }
    return h;
  }();
  return handle;
}

void* symbol(const char* name) {
  void* f = dlsym(library(), name);
  if (!f) throw std::runtime_error(std::string("Cyclone DDS (" SLP_DDS_LIBRARY ") has no ") + name);
  return f;
}

}  // namespace

// The library's function `name`, looked up once.
#define SLP_DDS(name)                                                         \
  ([] {                                                                       \
    static const auto f = reinterpret_cast<decltype(&::name)>(symbol(#name)); \
    return f;                                                                 \
  }())

extern "C" {

void dds_builtintopic_free_endpoint(dds_builtintopic_endpoint_t* endpoint) {
  SLP_DDS(dds_builtintopic_free_endpoint)(endpoint);
}
dds_entity_t dds_create_domain(const dds_domainid_t domain, const char* config) {
  return SLP_DDS(dds_create_domain)(domain, config);
}
dds_entity_t dds_create_guardcondition(dds_entity_t participant) {
  return SLP_DDS(dds_create_guardcondition)(participant);
}
dds_listener_t* dds_create_listener(void* arg) { return SLP_DDS(dds_create_listener)(arg); }
dds_entity_t dds_create_participant(const dds_domainid_t domain, const dds_qos_t* qos,
                                    const dds_listener_t* listener) {
  return SLP_DDS(dds_create_participant)(domain, qos, listener);
}
dds_entity_t dds_create_publisher(dds_entity_t participant, const dds_qos_t* qos,
                                  const dds_listener_t* listener) {
  return SLP_DDS(dds_create_publisher)(participant, qos, listener);
}
dds_qos_t* dds_create_qos(void) { return SLP_DDS(dds_create_qos)(); }
dds_entity_t dds_create_reader(dds_entity_t participant_or_subscriber, dds_entity_t topic,
                               const dds_qos_t* qos, const dds_listener_t* listener) {
  return SLP_DDS(dds_create_reader)(participant_or_subscriber, topic, qos, listener);
}
dds_entity_t dds_create_subscriber(dds_entity_t participant, const dds_qos_t* qos,
                                   const dds_listener_t* listener) {
  return SLP_DDS(dds_create_subscriber)(participant, qos, listener);
}
dds_entity_t dds_create_topic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                              const char* name, const dds_qos_t* qos, const dds_listener_t* listener) {
  return SLP_DDS(dds_create_topic)(participant, descriptor, name, qos, listener);
}
dds_entity_t dds_create_waitset(dds_entity_t participant) { return SLP_DDS(dds_create_waitset)(participant); }
dds_entity_t dds_create_writer(dds_entity_t participant_or_publisher, dds_entity_t topic,
                               const dds_qos_t* qos, const dds_listener_t* listener) {
  return SLP_DDS(dds_create_writer)(participant_or_publisher, topic, qos, listener);
}
dds_return_t dds_delete(dds_entity_t entity) { return SLP_DDS(dds_delete)(entity); }
void dds_delete_listener(dds_listener_t* __restrict listener) { SLP_DDS(dds_delete_listener)(listener); }
void dds_delete_qos(dds_qos_t* __restrict qos) { SLP_DDS(dds_delete_qos)(qos); }
dds_return_t dds_get_liveliness_changed_status(dds_entity_t reader, dds_liveliness_changed_status_t* status) {
  return SLP_DDS(dds_get_liveliness_changed_status)(reader, status);
}
dds_builtintopic_endpoint_t* dds_get_matched_publication_data(dds_entity_t reader, dds_instance_handle_t ih) {
  return SLP_DDS(dds_get_matched_publication_data)(reader, ih);
}
dds_return_t dds_get_matched_publications(dds_entity_t reader, dds_instance_handle_t* wrs, size_t nwrs) {
  return SLP_DDS(dds_get_matched_publications)(reader, wrs, nwrs);
}
dds_return_t dds_get_publication_matched_status(dds_entity_t writer,
                                                dds_publication_matched_status_t* status) {
  return SLP_DDS(dds_get_publication_matched_status)(writer, status);
}
dds_return_t dds_get_subscription_matched_status(dds_entity_t reader,
                                                 dds_subscription_matched_status_t* status) {
  return SLP_DDS(dds_get_subscription_matched_status)(reader, status);
}
void dds_lset_data_available(dds_listener_t* __restrict listener, dds_on_data_available_fn callback) {
  SLP_DDS(dds_lset_data_available)(listener, callback);
}
void dds_lset_liveliness_changed(dds_listener_t* __restrict listener, dds_on_liveliness_changed_fn callback) {
  SLP_DDS(dds_lset_liveliness_changed)(listener, callback);
}
void dds_qset_durability(dds_qos_t* __restrict qos, dds_durability_kind_t kind) {
  SLP_DDS(dds_qset_durability)(qos, kind);
}
void dds_qset_history(dds_qos_t* __restrict qos, dds_history_kind_t kind, int32_t depth) {
  SLP_DDS(dds_qset_history)(qos, kind, depth);
}
void dds_qset_liveliness(dds_qos_t* __restrict qos, dds_liveliness_kind_t kind,
                         dds_duration_t lease_duration) {
  SLP_DDS(dds_qset_liveliness)(qos, kind, lease_duration);
}
void dds_qset_partition(dds_qos_t* __restrict qos, uint32_t n, const char** __restrict ps) {
  SLP_DDS(dds_qset_partition)(qos, n, ps);
}
void dds_qset_reliability(dds_qos_t* __restrict qos, dds_reliability_kind_t kind,
                          dds_duration_t max_blocking_time) {
  SLP_DDS(dds_qset_reliability)(qos, kind, max_blocking_time);
}
dds_return_t dds_read_mask(dds_entity_t reader_or_condition, void** buf, dds_sample_info_t* si, size_t bufsz,
                           uint32_t maxs, uint32_t mask) {
  return SLP_DDS(dds_read_mask)(reader_or_condition, buf, si, bufsz, maxs, mask);
}
dds_return_t dds_set_guardcondition(dds_entity_t guardcond, bool triggered) {
  return SLP_DDS(dds_set_guardcondition)(guardcond, triggered);
}
dds_return_t dds_set_listener(dds_entity_t entity, const dds_listener_t* listener) {
  return SLP_DDS(dds_set_listener)(entity, listener);
}
void dds_sleepfor(dds_duration_t reltime) { SLP_DDS(dds_sleepfor)(reltime); }
const char* dds_strretcode(dds_return_t ret) { return SLP_DDS(dds_strretcode)(ret); }
dds_return_t dds_take(dds_entity_t reader_or_condition, void** buf, dds_sample_info_t* si, size_t bufsz,
                      uint32_t maxs) {
  return SLP_DDS(dds_take)(reader_or_condition, buf, si, bufsz, maxs);
}
dds_time_t dds_time(void) { return SLP_DDS(dds_time)(); }
dds_return_t dds_unregister_instance(dds_entity_t writer, const void* data) {
  return SLP_DDS(dds_unregister_instance)(writer, data);
}
dds_return_t dds_waitset_attach(dds_entity_t waitset, dds_entity_t entity, dds_attach_t x) {
  return SLP_DDS(dds_waitset_attach)(waitset, entity, x);
}
dds_return_t dds_waitset_wait(dds_entity_t waitset, dds_attach_t* xs, size_t nxs, dds_duration_t reltimeout) {
  return SLP_DDS(dds_waitset_wait)(waitset, xs, nxs, reltimeout);
}
dds_return_t dds_write(dds_entity_t writer, const void* data) { return SLP_DDS(dds_write)(writer, data); }

}  // extern "C"
