#include "reward_monitor/episode_csv.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace follow::reward {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::string errno_text() { return std::strerror(errno); }

// Holds an exclusive flock on the file: several reward monitors (one per environment)
// append to one run's CSV.
class FileLock {
 public:
  FileLock(int fd, const std::string& path) : fd_(fd) {
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) fail(path, "cannot lock: " + errno_text());
  }
  ~FileLock() { ::flock(fd_, LOCK_UN); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

std::string number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// Reads the whole file (episode CSVs are small: one line per episode).
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot read: " + errno_text());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

const std::string& episode_csv_header() {
  static const std::string header =
      "episode,attempt,seed,scenario,accumulated_reward,length,failed,cause,mean_distance_error,"
      "in_view_fraction,in_band_fraction,closest_approach,steps_too_close,reacquisitions,"
      "mean_reacquire_steps,max_reacquire_steps";
  return header;
}

std::string to_csv_line(const EpisodeMetrics& m) {
  if (m.id.scenario.find_first_of(",\"\n\r") != std::string::npos)
    throw std::invalid_argument("scenario name '" + m.id.scenario + "' cannot go in a CSV field");
  std::string line;
  line += std::to_string(m.id.episode) + "," + std::to_string(m.id.attempt) + "," +
          std::to_string(m.id.seed) + "," + m.id.scenario + ",";
  line += number(m.accumulated_reward) + "," + std::to_string(m.length) + "," +
          (m.failed ? "1" : "0") + "," + to_string(m.cause) + ",";
  line += number(m.mean_distance_error) + "," + number(m.in_view_fraction) + "," +
          number(m.in_band_fraction) + "," + number(m.closest_approach) + "," +
          std::to_string(m.steps_too_close) + "," + std::to_string(m.reacquisitions) + "," +
          number(m.mean_reacquire_steps) + "," + std::to_string(m.max_reacquire_steps);
  return line;
}

EpisodeCsv::EpisodeCsv(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, "cannot open for appending: " + errno_text());
  FileLock lock(fd_, path_);
  const std::string content = slurp(path_);
  if (content.empty()) {
    const std::string header = episode_csv_header() + "\n";
    if (::write(fd_, header.data(), header.size()) != static_cast<ssize_t>(header.size()))
      fail(path_, "cannot write the header: " + errno_text());
  } else {
    const std::size_t eol = content.find('\n');
    if (content.compare(0, eol == std::string::npos ? content.size() : eol, episode_csv_header()) != 0 ||
        eol == std::string::npos)
      fail(path_, "line 1: not an episode CSV of this version (header differs); use a new run directory");
    if (content.back() != '\n') drop_unfinished_line(content);
  }
  if (::lseek(fd_, 0, SEEK_END) < 0 || ::fsync(fd_) != 0) fail(path_, "cannot seek/sync: " + errno_text());
}

// A killed writer can leave a last line without its newline: cut the file back to the
// end of the last whole line (the header always ends in one) and go on from there.
void EpisodeCsv::drop_unfinished_line(const std::string& content) {
  const std::size_t keep = content.rfind('\n') + 1;
  repaired_bytes_ += content.size() - keep;
  if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
    fail(path_, "cannot remove an unfinished last line: " + errno_text());
}

EpisodeCsv::~EpisodeCsv() {
  if (fd_ >= 0) ::close(fd_);
}

void EpisodeCsv::append(const EpisodeMetrics& m) {
  const std::string line = to_csv_line(m) + "\n";
  FileLock lock(fd_, path_);
  // Another writer of this file may have been killed mid-line since: drop its unfinished
  // line first, or it would swallow this one.
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  if (end < 0) fail(path_, "cannot seek: " + errno_text());
  char last = '\n';
  if (end > 0 && ::pread(fd_, &last, 1, end - 1) != 1) fail(path_, "cannot read: " + errno_text());
  if (last != '\n') drop_unfinished_line(slurp(path_));
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size()))
    fail(path_, "cannot append episode " + std::to_string(m.id.episode) + ": " + errno_text());
  if (::fdatasync(fd_) != 0) fail(path_, "cannot sync episode " + std::to_string(m.id.episode) + ": " + errno_text());
}

CsvReadResult read_episode_csv(const std::string& path) {
  const std::string content = slurp(path);
  CsvReadResult result;
  // A writer creates the file and then writes its header: a reader polling a live run
  // can see it empty or with part of the header. That is a file with no episodes yet.
  if (content.find('\n') == std::string::npos && episode_csv_header().compare(0, content.size(), content) == 0)
    return result;
  std::istringstream in(content);
  std::string line;
  int number_of_line = 0;
  if (!std::getline(in, line) || line != episode_csv_header())
    fail(path, "line 1: not an episode CSV of this version (header differs)");
  ++number_of_line;
  const bool complete_last = !content.empty() && content.back() == '\n';
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string where = path + ":" + std::to_string(number_of_line) + ": ";
    if (in.eof() && !complete_last) {
      result.problems.push_back(where + "unfinished line (the writer was interrupted)");
      break;
    }
    const auto f = split(line);
    if (f.size() != 16) {
      result.problems.push_back(where + std::to_string(f.size()) + " fields, expected 16");
      continue;
    }
    try {
      EpisodeMetrics m;
      m.id.episode = static_cast<std::uint32_t>(std::stoul(f[0]));
      m.id.attempt = static_cast<std::uint32_t>(std::stoul(f[1]));
      m.id.seed = std::stoull(f[2]);
      m.id.scenario = f[3];
      m.accumulated_reward = std::stod(f[4]);
      m.length = std::stoi(f[5]);
      if (f[6] != "0" && f[6] != "1") throw std::invalid_argument("failed is '" + f[6] + "', not 0 or 1");
      m.failed = f[6] == "1";
      m.cause = parse_cause(f[7]);
      m.mean_distance_error = std::stod(f[8]);
      m.in_view_fraction = std::stod(f[9]);
      m.in_band_fraction = std::stod(f[10]);
      m.closest_approach = std::stod(f[11]);
      m.steps_too_close = std::stoi(f[12]);
      m.reacquisitions = std::stoi(f[13]);
      m.mean_reacquire_steps = std::stod(f[14]);
      m.max_reacquire_steps = std::stoi(f[15]);
      result.episodes.push_back(m);
    } catch (const std::exception& e) {
      result.problems.push_back(where + e.what());
    }
  }
  return result;
}

}  // namespace follow::reward
