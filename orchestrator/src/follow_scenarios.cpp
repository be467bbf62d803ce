// follow_scenarios: list, check and draw the workspace's scenarios.
//   follow_scenarios list                      every scenario found, with its summary
//   follow_scenarios validate FILE|NAME...     load and check; non-zero on the first error
//   follow_scenarios map NAME --out FILE.png   top-down map of a scenario
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <set>

#include "actor_driver/scenario_map.hpp"
#include "actor_driver/script_player.hpp"
#include "follow_scenario/scenario.hpp"

namespace {
namespace sc = follow::scenario;

void print_summary(const sc::Scenario& s) {
  const follow::actor::ScriptPlayer player(s.script, s.stride_length);
  std::printf("%-24s %4d episodes  seed %-6llu %-20s loop %5.1f m / %5.1f s  %s\n", s.name.c_str(), s.episodes,
              static_cast<unsigned long long>(s.seed), std::filesystem::path(s.world.file).filename().c_str(),
              player.length(), player.duration(), s.file.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"follow_scenarios: list, validate and map the scenarios"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "list every scenario on the search path");
  auto* validate = app.add_subcommand("validate", "load and check scenario files or names");
  std::vector<std::string> targets;
  validate->add_option("scenarios", targets, "names or files")->required();
  auto* map = app.add_subcommand("map", "draw a top-down map of a scenario as PNG");
  std::string name, out;
  double ppm = 50.0;
  map->add_option("scenario", name, "name or file")->required();
  map->add_option("--out", out, "PNG file to write")->required();
  map->add_option("--pixels-per-metre", ppm, "scale")->capture_default_str()->check(CLI::Range(5.0, 500.0));
  CLI11_PARSE(app, argc, argv);

  try {
    if (*list) {
      std::set<std::string> seen;
      for (const auto& dir : sc::scenario_search_path()) {
        for (const auto& f : sc::list_scenario_files(dir)) {
          const std::string stem = std::filesystem::path(f).stem().string();
          if (!seen.insert(stem).second) continue;  // an earlier directory shadows it
          print_summary(sc::load_scenario(f));
        }
      }
      if (seen.empty()) std::fprintf(stderr, "follow_scenarios: no scenarios found on the search path\n");
      return seen.empty() ? 1 : 0;
    }
    if (*validate) {
      for (const auto& t : targets) {
        const sc::Scenario s = sc::load_scenario(sc::resolve_scenario(t));
        (void)follow::actor::script_players(s);  // every script plays
        std::printf("ok  %s\n", s.file.c_str());
      }
      return 0;
    }
    const sc::Scenario s = sc::load_scenario(sc::resolve_scenario(name));
    follow::actor::MapOptions o;
    o.pixels_per_metre = ppm;
    follow::actor::write_scenario_map(s, out, o);
    std::printf("%s\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "follow_scenarios: %s\n", e.what());
    return 1;
  }
}
