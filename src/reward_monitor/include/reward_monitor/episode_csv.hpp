#pragma once
// The run's per-episode CSV: one line per finished episode, appended and flushed to disk
// at once, so a crash loses at most the episode in progress. A line cut short by a
// killed process is found when the file is opened again and removed before appending.
#include <cstddef>
#include <string>
#include <vector>

#include "reward_monitor/metrics.hpp"

namespace follow::reward {

/// The header line (without newline) every episode CSV starts with.
const std::string& episode_csv_header();

/// One CSV line (without newline) for `m`; throws std::invalid_argument for a scenario
/// name that would break the line (a comma, a quote, a newline).
std::string to_csv_line(const EpisodeMetrics& m);

class EpisodeCsv {
 public:
  /// Opens `path` for appending, writing the header to a new or empty file. Throws
  /// std::runtime_error naming the file when it cannot be opened or its header differs.
  explicit EpisodeCsv(std::string path);
  ~EpisodeCsv();
  EpisodeCsv(const EpisodeCsv&) = delete;
  EpisodeCsv& operator=(const EpisodeCsv&) = delete;

  /// Appends one episode with a single write and fsyncs it; throws std::runtime_error
  /// naming the file on failure.
  void append(const EpisodeMetrics& m);
  /// Bytes of unfinished last lines (of killed writers) removed so far, when the file was
  /// opened or before an append (0 if none).
  std::size_t repaired_bytes() const { return repaired_bytes_; }
  const std::string& path() const { return path_; }

 private:
  void drop_unfinished_line(const std::string& content);
  std::string path_;
  int fd_ = -1;
  std::size_t repaired_bytes_ = 0;
};

struct CsvReadResult {
  std::vector<EpisodeMetrics> episodes;
  /// "FILE:LINE: what is wrong" for every line that could not be read.
  std::vector<std::string> problems;
};

/// Reads an episode CSV; lines that do not parse are reported, not fatal. An empty file,
/// or one holding only the start of the header (a writer has just created it), has no
/// episodes. Throws std::runtime_error naming the file when it cannot be read or has the
/// wrong header.
CsvReadResult read_episode_csv(const std::string& path);

}  // namespace follow::reward
