#pragma once
// A camera frame as a policy sees it: plain bytes, no message type.
#include <cstdint>
#include <vector>

namespace follow::episode {

/// Tightly packed rgb8, row-major, top row first: width * height * 3 bytes.
struct Frame {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;
};

}  // namespace follow::episode
