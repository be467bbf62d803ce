#include "follow_episode/params.hpp"

#include <stdexcept>
#include <string>

namespace follow::episode {

AlphaMode parse_alpha_mode(std::string_view text) {
  if (text == "bearing") return AlphaMode::kBearing;
  if (text == "heading" || text == "heading_difference") return AlphaMode::kHeadingDifference;
  throw std::invalid_argument("alpha mode '" + std::string(text) + "' is not 'bearing' or 'heading'");
}

const char* to_string(AlphaMode mode) { return mode == AlphaMode::kBearing ? "bearing" : "heading"; }

}  // namespace follow::episode
