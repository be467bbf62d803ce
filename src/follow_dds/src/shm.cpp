#include "follow_dds/shm.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <string>
#include <system_error>
#include <vector>

namespace follow::dds {
namespace {

namespace fs = std::filesystem;

const std::string kPrefix = "fastrtps_";
const std::string kLockSuffix = "_el";
const std::string kPortPrefix = kPrefix + "port";
constexpr long kPortBase = 7400, kDomainGain = 250, kFirstUnicastOffset = 10;

// True for a port file's name (no suffix) whose number is a unicast one. RTPS's port
// mapping (PB 7400, DG 250): offsets 0 and 1 in a domain's range are its multicast ports,
// 10 and up its participants' unicast ones.
bool unicast_port(const std::string& name) {
  if (name.rfind(kPortPrefix, 0) != 0) return false;
  const std::string digits = name.substr(kPortPrefix.size());
  if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  const long number = std::stol(digits);
  return number >= kPortBase && (number - kPortBase) % kDomainGain >= kFirstUnicastOffset;
}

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

// A port's file and its named semaphore (the port's mutex); their bytes.
std::uintmax_t remove_port(const fs::path& dir, const std::string& port) {
  return remove_file(dir / port) + remove_file(dir / ("sem." + port + "_mutex"));
}

}  // namespace

StaleShm remove_stale_shm(const fs::path& dir, std::chrono::seconds min_age) {
  StaleShm out;
  std::error_code ec;
  std::vector<fs::path> locks, lockless;  // lock files; unicast ports to check for one
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() > kPrefix.size() + kLockSuffix.size() && n.rfind(kPrefix, 0) == 0 &&
        n.compare(n.size() - kLockSuffix.size(), kLockSuffix.size(), kLockSuffix) == 0)
      locks.push_back(it->path());
    else if (unicast_port(n))
      lockless.push_back(it->path());
  }
  const auto now = fs::file_time_type::clock::now();
  auto young = [&](const fs::path& p) {
    std::error_code age_ec;
    const auto written = fs::last_write_time(p, age_ec);
    return age_ec || now - written < min_age;
  };
  for (const auto& lock : locks) {
    if (young(lock) || !unlocked(lock)) continue;
    const std::string name = lock.filename().string();
    const std::string base = name.substr(0, name.size() - kLockSuffix.size());
    const bool port = base.rfind(kPortPrefix, 0) == 0;
    out.bytes += port ? remove_port(dir, base) : remove_file(dir / base);
    remove_file(lock);
    ++(port ? out.ports : out.segments);
  }
  // A unicast port with no lock beside it at all: its listener is gone (a unicast port's
  // listener holds an "_el" lock; a multicast port is opened shared, with no lock, so it
  // is never taken here). Runs whose recorder was starved of CPU and killed left three;
  // a participant given one of those port numbers was never heard, and every later run on
  // that DDS domain failed to connect. One whose lock the loop above took went with it.
  for (const auto& port : lockless) {
    const std::string n = port.filename().string();
    std::error_code e;
    if (!fs::exists(port, e) || fs::exists(dir / (n + kLockSuffix), e) || young(port)) continue;
    out.bytes += remove_port(dir, n);
    ++out.ports;
  }
  return out;
}

}  // namespace follow::dds
