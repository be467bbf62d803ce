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

}  // namespace follow::dds
