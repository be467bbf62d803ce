#include "follow_dds/domain.hpp"

#include <charconv>
#include <cstdlib>
#include <string>

#include "follow_dds/errors.hpp"

namespace follow::dds {

int parse_domain_id(std::string_view text, std::string_view source) {
  int value = -1;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || end != last)
    throw ConfigError(std::string(source) + "='" + std::string(text) +
                      "' is not a domain id (an integer in 0.." + std::to_string(kMaxDomainId) + ")");
  if (value < 0 || value > kMaxDomainId)
    throw ConfigError(std::string(source) + "=" + std::to_string(value) +
                      " is out of range: DDS domain ids go from 0 to " + std::to_string(kMaxDomainId));
  return value;
}

int resolve_domain_id(std::optional<int> flag) {
  if (flag) return parse_domain_id(std::to_string(*flag), "--domain");
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  return parse_domain_id(env, "ROS_DOMAIN_ID");
}

bool localhost_only_from_env() {
  const char* env = std::getenv("ROS_LOCALHOST_ONLY");
  return env != nullptr && std::string_view(env) == "1";
}

}  // namespace follow::dds
