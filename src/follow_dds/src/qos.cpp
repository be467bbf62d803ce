#include "follow_dds/qos.hpp"

#include <algorithm>

namespace follow::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

struct Policy {
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  int depth;
};

Policy policy_of(QosPreset preset) {
  switch (preset) {
    case QosPreset::kDefault:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 10};
    case QosPreset::kSensorData:
      return {fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 5};
    case QosPreset::kClock:
      return {fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1};
    case QosPreset::kLatched:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1};
  }
  return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 10};
}

template <class Qos>
void apply(Qos& qos, QosPreset preset, int depth) {
  const Policy p = policy_of(preset);
  qos.reliability().kind = p.reliability;
  qos.durability().kind = p.durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth > 0 ? depth : p.depth;
  // Unbounded types (Image, TFMessage) need buffers that grow with the sample.
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

const char* to_string(QosPreset preset) {
  switch (preset) {
    case QosPreset::kDefault: return "default";
    case QosPreset::kSensorData: return "sensor_data";
    case QosPreset::kClock: return "clock";
    case QosPreset::kLatched: return "latched";
  }
  return "unknown";
}

fdds::DataWriterQos writer_qos(QosPreset preset, int depth) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply(qos, preset, depth);
  // Synchronous publication: the sample is on its way when write() returns.
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // ROS types are neither bounded nor plain: no data sharing (it would be refused).
  qos.data_sharing().off();
  return qos;
}

fdds::DataReaderQos reader_qos(QosPreset preset, int depth) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply(qos, preset, depth);
  qos.data_sharing().off();
  return qos;
}

namespace {
template <class Qos>
void keep_all_samples(Qos& qos, int max_samples) {
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = max_samples;
  qos.resource_limits().max_samples_per_instance = max_samples;
  qos.resource_limits().allocated_samples = std::min(qos.resource_limits().allocated_samples, max_samples);
}
}  // namespace

void keep_all(fdds::DataWriterQos& qos, int in_flight, double block_seconds) {
  keep_all_samples(qos, in_flight);
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(block_seconds);
}

void keep_all(fdds::DataReaderQos& qos, int max_samples) { keep_all_samples(qos, max_samples); }

}  // namespace follow::dds
