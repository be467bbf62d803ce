#include "follow_episode/episode_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace follow::episode {
namespace {

using Json = nlohmann::ordered_json;

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace

void fnv1a(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

EpisodeLog::EpisodeLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open for appending: " + std::strerror(errno));
}

EpisodeLog::~EpisodeLog() {
  if (fd_ >= 0) ::close(fd_);
}

void EpisodeLog::append(const EpisodeRecord& r) {
  Json j;
  j["episode"] = r.episode;
  j["attempt"] = r.attempt;
  j["seed"] = r.seed;
  j["steps"] = r.steps;
  j["observation_hash"] = hex(r.observation_hash);
  j["actions"] = r.actions;
  const std::string line = j.dump() + "\n";
  if (::write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || ::fdatasync(fd_) != 0)
    throw std::runtime_error(path_ + ": cannot append episode " + std::to_string(r.episode) + ": " +
                             std::strerror(errno));
}

std::map<std::uint32_t, EpisodeRecord> read_episode_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::map<std::uint32_t, EpisodeRecord> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    EpisodeRecord r;
    try {
      const Json j = Json::parse(line);
      r.episode = j.at("episode").get<std::uint32_t>();
      r.attempt = j.at("attempt").get<std::uint32_t>();
      r.seed = j.at("seed").get<std::uint64_t>();
      r.steps = j.at("steps").get<std::uint32_t>();
      const std::string hash = j.at("observation_hash").get<std::string>();
      std::size_t used = 0;
      r.observation_hash = std::stoull(hash, &used, 16);
      if (used != hash.size()) throw std::invalid_argument(hash);
      r.actions = j.at("actions").get<std::string>();
    } catch (const Json::parse_error&) {
      throw std::runtime_error(where + ": unfinished line, or not JSON");
    } catch (const Json::exception& e) {
      throw std::runtime_error(where + ": not an episode record (" + e.what() + ")");
    } catch (const std::logic_error&) {
      throw std::runtime_error(where + ": the observation hash is not a hexadecimal number");
    }
    if (r.actions.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error(where + ": actions are not digits");
    auto it = out.find(r.episode);
    if (it == out.end() || r.attempt >= it->second.attempt) out[r.episode] = r;
  }
  return out;
}

}  // namespace follow::episode
