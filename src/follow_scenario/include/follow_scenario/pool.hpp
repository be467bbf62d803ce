#pragma once
// The scenarios one environment may play, an episode each: the node's own scenario, and
// the scenarios a pool file lists. The orchestrator names the episode's scenario in each
// RESET; a node switches to it by name. Training on a procedural family's train split
// plays a new world each episode this way, with no process started again.
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"

namespace follow::scenario {

class ScenarioPool {
 public:
  /// `first` alone.
  explicit ScenarioPool(Scenario first);
  /// `first`, then each scenario file `pool_file` lists: one path a line, relative to the
  /// pool file's folder unless absolute; blank lines and lines from '#' are skipped. Each
  /// file's name is read now and its world when an episode first asks for it. Throws
  /// ScenarioError naming the pool file and line for a missing file, one without a name,
  /// or a name given twice. An empty `pool_file` is `first` alone.
  ScenarioPool(Scenario first, const std::string& pool_file);
  /// The scenarios `pool_file` lists, the first of them loaded now as front(); it lists
  /// at least one.
  explicit ScenarioPool(const std::string& pool_file);
  ScenarioPool(const ScenarioPool&) = delete;
  ScenarioPool& operator=(const ScenarioPool&) = delete;

  /// The node's own scenario (what it plays before any RESET names another).
  const Scenario& front() const { return *front_; }
  /// Whether a scenario of this name is in the pool.
  bool contains(const std::string& name) const;
  /// The scenario named `name`, loaded on first use; its address stays valid for the
  /// pool's life. Throws ScenarioError for a name not in the pool (naming the pool) or a
  /// file that does not load.
  const Scenario& get(const std::string& name);
  /// Scenarios in the pool, the node's own included.
  std::size_t size() const { return entries_.size(); }
  /// Where it came from, for messages: the pool file, or the scenario's own file.
  const std::string& source() const { return source_; }

 private:
  // Adds the scenarios `pool_file` lists (names only); returns the first one's name, "" for none.
  std::string add_listed(const std::string& pool_file);
  struct Entry {
    std::string file;
    std::unique_ptr<const Scenario> loaded;
  };
  const Scenario* front_ = nullptr;
  std::map<std::string, Entry> entries_;
  std::string source_;
};

/// A pool file's scenario paths (resolved as ScenarioPool resolves them), not loaded.
/// Throws ScenarioError for an unreadable file or a listed file that does not exist.
std::vector<std::string> read_pool_file(const std::string& pool_file);
/// Writes `files` as a pool file, one absolute path a line, after a comment line.
void write_pool_file(const std::string& pool_file, const std::vector<std::string>& files, const std::string& comment);

}  // namespace follow::scenario
