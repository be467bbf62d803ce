// Stale shared-memory files: a participant killed by SIGKILL leaves its segment and port in
// /dev/shm; remove_stale_shm takes those and leaves a live participant's alone.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/shm.hpp"

namespace follow::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kShm = "/dev/shm";

std::set<std::string> fastdds_files() {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(kShm)) {
    const std::string n = e.path().filename().string();
    if (n.find("fastrtps_") != std::string::npos) out.insert(n);
  }
  return out;
}

// The Fast DDS files process `pid` owns: a live owner keeps each file's "_el" lock open
// (and locked), so its open descriptors name them, whatever other processes on the machine
// (other tests, a training run) create in /dev/shm meanwhile.
std::set<std::string> owned_files(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const fs::path target = fs::read_symlink(e.path(), ec);
    if (ec || target.parent_path() != kShm) continue;
    const std::string n = target.filename().string();
    if (n.rfind("fastrtps_", 0) != 0 || n.size() < 4 || n.compare(n.size() - 3, 3, "_el") != 0) continue;
    out.insert(n);
    out.insert(n.substr(0, n.size() - 3));
  }
  return out;
}

ParticipantOptions options(const char* name) {
  ParticipantOptions o;
  o.name = name;
  // Not 100-199, where the orchestrator's runs and the other tests' participants are: a
  // peer in the same domain could share a port file with ours.
  o.domain_id = 201 + static_cast<int>(getpid() % 20);  // 232 is the highest, with no room for ports
  o.localhost_only = true;
  o.ros_graph = false;
  o.security_from_environment = false;
  return o;
}

// A child process with a participant on the shared-memory transport, killed by SIGKILL
// once it is up: what a node killed by the orchestrator's restart leaves. `owned` gets the
// files it held.
void participant_killed_by_sigkill(std::set<std::string>& owned) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();  // before this process has any DDS thread
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(ready[0]);
    Participant p(options("killed"));
    const char up = 1;
    if (::write(ready[1], &up, 1) != 1) ::_exit(2);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char up = 0;
  ASSERT_EQ(::read(ready[0], &up, 1), 1) << "the child's participant did not start";
  ::close(ready[0]);
  owned = owned_files(pid);
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
}

TEST(StaleShm, ASegmentAKilledParticipantLeftIsRemovedALiveOnesIsNot) {
  std::set<std::string> owned;
  participant_killed_by_sigkill(owned);
  if (HasFatalFailure()) return;
  // What it left: the files it held that are still there.
  std::set<std::string> left;
  for (const auto& n : fastdds_files())
    if (owned.count(n)) left.insert(n);
  int segments = 0;
  for (const auto& n : left)
    if (n.find("port") == std::string::npos && n.compare(n.size() - 3, 3, "_el") != 0) ++segments;
  ASSERT_GE(segments, 1) << "the killed participant left no segment to remove (" << left.size() << " of its "
                         << owned.size() << " files)";

  Participant live(options("live"));
  const auto live_files = owned_files(getpid());
  ASSERT_FALSE(live_files.empty());

  // Anything younger than a second is left alone: wait past that for the dead one's files.
  std::this_thread::sleep_for(1500ms);
  const StaleShm removed = remove_stale_shm(kShm, 1s);
  EXPECT_GE(removed.segments, segments);
  EXPECT_GE(removed.bytes, 8u * 1024u * 1024u);
  const auto now = fastdds_files();
  for (const auto& n : left) {
    if (!live_files.count(n)) {
      EXPECT_FALSE(now.count(n)) << n << " the killed participant left is still there";
    }
  }
  for (const auto& n : live_files) EXPECT_TRUE(now.count(n)) << n << " of the live participant was removed";
}

TEST(StaleShm, YoungFilesAndOtherFilesAreLeftAlone) {
  const fs::path dir = fs::temp_directory_path() / ("stale_shm_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const char* n : {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el", "other_el", "fastrtps_el"})
    std::ofstream(dir / n) << "x";
  // Just written: younger than the default 10 s, so nothing is stale yet.
  EXPECT_EQ(remove_stale_shm(dir).segments, 0);
  EXPECT_TRUE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  // With no minimum age the unlocked pair goes, and the files that are not Fast DDS's stay.
  const StaleShm removed = remove_stale_shm(dir, 0s);
  EXPECT_EQ(removed.segments, 1);
  EXPECT_EQ(removed.ports, 0);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef_el"));
  EXPECT_TRUE(fs::exists(dir / "other_el"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_el"));
  // A unicast port with no lock beside it (its listener is gone) goes; so does one whose
  // lock is free. A multicast port (domain 1's 7650 and 7651, opened shared, never with a
  // lock) stays, as does a name that is not a port's.
  for (const char* n : {"fastrtps_port7411", "sem.fastrtps_port7411_mutex", "fastrtps_port7412", "fastrtps_port7412_el",
                        "fastrtps_port74x", "fastrtps_port7650", "fastrtps_port7651"})
    std::ofstream(dir / n) << "x";
  EXPECT_EQ(remove_stale_shm(dir).ports, 0);  // young: left alone
  EXPECT_EQ(remove_stale_shm(dir, 0s).ports, 2);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7411"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7411_mutex"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7412"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7412_el"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port74x"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7650"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7651"));
  // A directory that does not exist is nothing to clean.
  EXPECT_EQ(remove_stale_shm(dir / "missing", 0s).segments, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace follow::dds
