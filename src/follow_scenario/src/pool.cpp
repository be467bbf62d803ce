#include "follow_scenario/pool.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <utility>

namespace follow::scenario {
namespace fs = std::filesystem;
namespace {

struct Listed {
  std::string file;
  int line = 0;
};

std::vector<Listed> read_listed(const std::string& pool_file) {
  std::ifstream in(pool_file);
  if (!in) throw ScenarioError(pool_file + ": cannot read the scenario pool file");
  const fs::path base = fs::absolute(pool_file).parent_path();
  std::vector<Listed> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    line = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    const fs::path p = fs::path(line).is_absolute() ? fs::path(line) : base / line;
    if (!fs::is_regular_file(p))
      throw ScenarioError(pool_file + ":" + std::to_string(n) + ": " + p.string() + ": no such scenario file");
    out.push_back({p.lexically_normal().string(), n});
  }
  return out;
}

// The scenario's name alone, without its world (a pool may list thousands): its `name`,
// or its file's stem, as load_scenario reads it.
std::string read_name(const std::string& file, const std::string& where) {
  try {
    const YAML::Node root = YAML::LoadFile(file);
    if (!root.IsMap()) throw ScenarioError(where + ": " + file + ": not a scenario (expected a mapping of keys)");
    if (!root["name"]) return fs::path(file).stem().string();
    if (root["name"].IsScalar() && !root["name"].as<std::string>().empty()) return root["name"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + ": " + file + ": " + e.what());
  }
  throw ScenarioError(where + ": " + file + ": the scenario's name is not a string");
}

}  // namespace

ScenarioPool::ScenarioPool(Scenario first) : source_(first.file) {
  const std::string name = first.name;
  Entry e{first.file, std::make_unique<const Scenario>(std::move(first))};
  front_ = e.loaded.get();
  entries_.emplace(name, std::move(e));
}

ScenarioPool::ScenarioPool(Scenario first, const std::string& pool_file) : ScenarioPool(std::move(first)) {
  if (pool_file.empty()) return;
  source_ = pool_file;
  add_listed(pool_file);
}

ScenarioPool::ScenarioPool(const std::string& pool_file) : source_(pool_file) {
  const std::string first = add_listed(pool_file);
  if (first.empty()) throw ScenarioError(pool_file + ": the scenario pool lists no scenario");
  front_ = &get(first);
}

std::string ScenarioPool::add_listed(const std::string& pool_file) {
  std::string first;
  for (const auto& l : read_listed(pool_file)) {
    const std::string where = pool_file + ":" + std::to_string(l.line);
    const std::string name = read_name(l.file, where);
    if (first.empty()) first = name;
    if (const auto it = entries_.find(name); it != entries_.end()) {
      const bool own = front_ != nullptr && it->second.loaded.get() == front_;
      if (own && fs::weakly_canonical(it->second.file) == fs::weakly_canonical(l.file)) continue;  // the node's own, listed
      throw ScenarioError(where + ": scenario '" + name + "' is also " + it->second.file);
    }
    entries_.emplace(name, Entry{l.file, nullptr});
  }
  return first;
}

bool ScenarioPool::contains(const std::string& name) const { return entries_.count(name) > 0; }

const Scenario& ScenarioPool::get(const std::string& name) {
  const auto it = entries_.find(name);
  if (it == entries_.end())
    throw ScenarioError("scenario '" + name + "' is not among the " + std::to_string(entries_.size()) + " of " + source_);
  if (!it->second.loaded) {
    Scenario s = load_scenario(it->second.file);
    if (s.name != name) throw ScenarioError(it->second.file + ": its name changed to '" + s.name + "' since it was listed");
    it->second.loaded = std::make_unique<const Scenario>(std::move(s));
  }
  return *it->second.loaded;
}

std::vector<std::string> read_pool_file(const std::string& pool_file) {
  std::vector<std::string> files;
  for (const auto& l : read_listed(pool_file)) files.push_back(l.file);
  return files;
}

void write_pool_file(const std::string& pool_file, const std::vector<std::string>& files, const std::string& comment) {
  const std::string tmp = pool_file + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw ScenarioError(pool_file + ": cannot write the scenario pool file");
    out << "# " << comment << "\n";
    for (const auto& f : files) out << fs::absolute(f).lexically_normal().string() << "\n";
    if (!out) throw ScenarioError(pool_file + ": cannot write the scenario pool file");
  }
  fs::rename(tmp, pool_file);
}

}  // namespace follow::scenario
