#pragma once
// QoS presets that mirror ROS 2's (rmw_qos_profile_default, _sensor_data, the /clock reader).
// Every field that differs between Fast DDS's defaults and ROS's is set explicitly.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace follow::dds {

enum class QosPreset {
  kDefault,     ///< RELIABLE, VOLATILE, KEEP_LAST 10 (ROS default)
  kSensorData,  ///< BEST_EFFORT, VOLATILE, KEEP_LAST 5 (ROS sensor data)
  kClock,       ///< BEST_EFFORT, VOLATILE, KEEP_LAST 1 (how ROS reads /clock)
  kLatched,     ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (static data for late joiners)
};

/// Human-readable name of a preset, for logs and errors.
const char* to_string(QosPreset preset);

/// Writer QoS for `preset`; `depth` > 0 overrides the preset's history depth.
eprosima::fastdds::dds::DataWriterQos writer_qos(QosPreset preset, int depth = 0);

/// Reader QoS for `preset`; `depth` > 0 overrides the preset's history depth.
eprosima::fastdds::dds::DataReaderQos reader_qos(QosPreset preset, int depth = 0);

/// Turns `qos` into a writer that keeps every sample until each matched reliable reader
/// has acknowledged it (KEEP_ALL), `in_flight` at most: with that many unacknowledged,
/// write() waits up to `block_seconds` for room and returns false if none came. A reader
/// that falls behind then slows the writer instead of missing samples.
void keep_all(eprosima::fastdds::dds::DataWriterQos& qos, int in_flight, double block_seconds);

/// Turns `qos` into a reader that holds every sample until it is taken (KEEP_ALL), up to
/// `max_samples`, rather than dropping the oldest unread one when a new one comes (KEEP_LAST):
/// a reader whose thread falls behind its middleware's receiving thread loses nothing.
/// Past `max_samples` it refuses new samples, and a reliable writer resends them while they
/// are still in its own history.
void keep_all(eprosima::fastdds::dds::DataReaderQos& qos, int max_samples);

}  // namespace follow::dds
