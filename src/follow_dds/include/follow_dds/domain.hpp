#pragma once
// The DDS domain a participant joins, as ROS 2 picks it.
#include <optional>
#include <string_view>

namespace follow::dds {

/// Highest domain id whose RTPS ports fit in 16 bits (7400 + 250 * id + offsets).
inline constexpr int kMaxDomainId = 232;

/// Parses a domain id from `text`; `source` names where it came from ("ROS_DOMAIN_ID",
/// "--domain") for the error. Throws ConfigError when not an integer in [0, 232].
int parse_domain_id(std::string_view text, std::string_view source);

/// The domain id to use: the flag when given, else ROS_DOMAIN_ID, else 0 (as ROS 2).
int resolve_domain_id(std::optional<int> flag);

/// True when ROS_LOCALHOST_ONLY=1: traffic stays on the loopback interface (as ROS 2).
bool localhost_only_from_env();

}  // namespace follow::dds
