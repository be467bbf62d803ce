#include "follow_dds/shm.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <system_error>
#include <vector>

namespace follow::dds {
namespace {

namespace fs = std::filesystem;

const std::string kPrefix = "fastrtps_";
const std::string kLockSuffix = "_el";
constexpr long kPortBase = 7400, kDomainGain = 250, kFirstUnicastOffset = 10;

// True when no process holds `lock` locked: the test lock is taken and let go at once.
bool unlocked(const fs::path& lock) {
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);  // closing lets go of the lock
  return free;
}

std::uintmax_t remove_file(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  return fs::remove(p, ec) && !ec ? size : 0;
}

}  // namespace

StaleShm remove_stale_shm(const fs::path& dir, std::chrono::seconds min_age) {
  StaleShm out;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() > kPrefix.size() + kLockSuffix.size() && n.rfind(kPrefix, 0) == 0 &&
        n.compare(n.size() - kLockSuffix.size(), kLockSuffix.size(), kLockSuffix) == 0)
      locks.push_back(it->path());
  }
  const auto now = fs::file_time_type::clock::now();
  for (const auto& lock : locks) {
    std::error_code age_ec;
    const auto written = fs::last_write_time(lock, age_ec);
    if (age_ec || now - written < min_age || !unlocked(lock)) continue;
    const std::string name = lock.filename().string();
    const std::string base = name.substr(0, name.size() - kLockSuffix.size());
    const bool port = base.rfind(kPrefix + "port", 0) == 0;
    out.bytes += remove_file(dir / base);
    if (port) out.bytes += remove_file(dir / ("sem." + base + "_mutex"));
    remove_file(lock);
    ++(port ? out.ports : out.segments);
  }
  // A unicast port with no lock beside it at all: its listener is gone (a unicast port's
  // listener holds an "_el" lock; a multicast port is opened shared, with no lock, so it
  // is never taken here). Runs whose recorder was starved of CPU and killed left three;
  // a participant given one of those port numbers was never heard, and every later run on
  // that DDS domain failed to connect.
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    const std::string digits = n.substr(std::min(n.size(), (kPrefix + "port").size()));
    if (n.rfind(kPrefix + "port", 0) != 0 || digits.empty() || digits.size() > 5 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    // RTPS's port mapping (PB 7400, DG 250): offsets 0 and 1 in a domain's range are its
    // multicast ports, 10 and up its participants' unicast ones.
    const long number = std::stol(digits);
    if (number < kPortBase || (number - kPortBase) % kDomainGain < kFirstUnicastOffset) continue;
    std::error_code e;
    const auto written = fs::last_write_time(it->path(), e);
    if (e || now - written < min_age || fs::exists(dir / (n + kLockSuffix), e)) continue;
    out.bytes += remove_file(it->path());
    out.bytes += remove_file(dir / ("sem." + n + "_mutex"));
    ++out.ports;
  }
  return out;
}

}  // namespace follow::dds
