/* A stand-in for Eclipse Cyclone DDS's C API (dds/dds.h, 0.10), for tests/c/test_node.c: the
 * calls the station node (c_runtime/mrs_node.inc) makes, with Cyclone's signatures and the
 * types' integer kinds. The bodies are test_node.c's: a network of one process, where the
 * readers' messages come from the test and the writers' messages go to it. The real header is
 * what a package's node is built against (tests/test_field_node.py builds it -Werror). */
#ifndef DDS_DDS_H
#define DDS_DDS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef int32_t dds_entity_t;
typedef int32_t dds_return_t;
typedef uint32_t dds_domainid_t;
typedef int64_t dds_duration_t;
typedef intptr_t dds_attach_t;
typedef int16_t dds_data_representation_id_t;
typedef struct dds_qos dds_qos_t;
typedef struct dds_listener dds_listener_t;
typedef struct dds_topic_descriptor { const char *m_typename; } dds_topic_descriptor_t;

typedef enum { DDS_RELIABILITY_BEST_EFFORT, DDS_RELIABILITY_RELIABLE } dds_reliability_kind_t;
typedef enum { DDS_DURABILITY_VOLATILE, DDS_DURABILITY_TRANSIENT_LOCAL } dds_durability_kind_t;
typedef enum { DDS_HISTORY_KEEP_LAST, DDS_HISTORY_KEEP_ALL } dds_history_kind_t;

typedef struct dds_sample_info {
    bool valid_data;
} dds_sample_info_t;

typedef struct dds_subscription_matched_status {
    uint32_t total_count;
    int32_t total_count_change;
    uint32_t current_count;
    int32_t current_count_change;
} dds_subscription_matched_status_t;

typedef struct dds_publication_matched_status {
    uint32_t total_count;
    int32_t total_count_change;
    uint32_t current_count;
    int32_t current_count_change;
} dds_publication_matched_status_t;

#define DDS_RETCODE_OK 0
#define DDS_RETCODE_ERROR (-1)
#define DDS_ANY_STATE 0x7fu
#define DDS_DATA_REPRESENTATION_XCDR1 0
#define DDS_MSECS(n) ((n) * 1000000LL)

dds_entity_t dds_create_participant(const dds_domainid_t domain, const dds_qos_t *qos, const dds_listener_t *listener);
dds_entity_t dds_create_topic(dds_entity_t participant, const dds_topic_descriptor_t *descriptor, const char *name,
                              const dds_qos_t *qos, const dds_listener_t *listener);
dds_entity_t dds_create_reader(dds_entity_t participant_or_subscriber, dds_entity_t topic, const dds_qos_t *qos,
                               const dds_listener_t *listener);
dds_entity_t dds_create_writer(dds_entity_t participant_or_publisher, dds_entity_t topic, const dds_qos_t *qos,
                               const dds_listener_t *listener);
dds_return_t dds_write(dds_entity_t writer, const void *data);
dds_return_t dds_take(dds_entity_t reader_or_condition, void **buf, dds_sample_info_t *si, size_t bufsz, uint32_t maxs);
dds_return_t dds_return_loan(dds_entity_t entity, void **buf, int32_t bufsz);
dds_entity_t dds_create_waitset(dds_entity_t participant);
dds_return_t dds_waitset_attach(dds_entity_t waitset, dds_entity_t entity, dds_attach_t x);
dds_return_t dds_waitset_wait(dds_entity_t waitset, dds_attach_t *xs, size_t nxs, dds_duration_t reltimeout);
dds_entity_t dds_create_readcondition(dds_entity_t reader, uint32_t mask);
dds_return_t dds_get_subscription_matched_status(dds_entity_t reader, dds_subscription_matched_status_t *status);
dds_return_t dds_get_publication_matched_status(dds_entity_t writer, dds_publication_matched_status_t *status);
dds_qos_t *dds_create_qos(void);
void dds_delete_qos(dds_qos_t *qos);
void dds_qset_reliability(dds_qos_t *qos, dds_reliability_kind_t kind, dds_duration_t max_blocking_time);
void dds_qset_durability(dds_qos_t *qos, dds_durability_kind_t kind);
void dds_qset_history(dds_qos_t *qos, dds_history_kind_t kind, int32_t depth);
void dds_qset_data_representation(dds_qos_t *qos, uint32_t n, const dds_data_representation_id_t *values);
dds_return_t dds_delete(dds_entity_t entity);
const char *dds_strretcode(dds_return_t ret);
void dds_sleepfor(dds_duration_t reltime);

#endif
