#pragma once
#include <stdexcept>

namespace follow::dds {

/// A DDS entity could not be made, or a call into the middleware failed.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A peer, a match or a sample did not come within its timeout.
class TimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A setting from a flag or the environment is out of range or unparsable.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace follow::dds
