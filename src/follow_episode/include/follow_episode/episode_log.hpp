#pragma once
// What an episode looked like from the policy's side, for checking determinism, and the
// JSON-lines file a run keeps them in (RUN/actions.jsonl).
#include <cstdint>
#include <map>
#include <string>

namespace follow::episode {

/// A hash of every frame and reward a policy received and the actions it took, in order.
struct EpisodeRecord {
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  std::uint64_t seed = 0;
  std::uint32_t steps = 0;             ///< steps received, the initial state included
  std::uint64_t observation_hash = 0;  ///< FNV-1a 64 over frames (bytes) and rewards (bits)
  std::string actions;                 ///< one digit an action
};

/// FNV-1a 64, the observation hash: its offset, and one step of it over `n` bytes.
inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
void fnv1a(std::uint64_t& hash, const void* data, std::size_t n);

/// Appends episode records to a JSON-lines file, one line each, synced to disk.
class EpisodeLog {
 public:
  explicit EpisodeLog(const std::string& path);  ///< throws std::runtime_error naming it
  ~EpisodeLog();
  EpisodeLog(const EpisodeLog&) = delete;
  EpisodeLog& operator=(const EpisodeLog&) = delete;
  void append(const EpisodeRecord& r);

 private:
  std::string path_;
  int fd_ = -1;
};

/// Reads what EpisodeLog wrote: the last record of each episode (a retried episode's
/// latest attempt). Throws std::runtime_error naming file and line on a malformed line.
std::map<std::uint32_t, EpisodeRecord> read_episode_log(const std::string& path);

}  // namespace follow::episode
