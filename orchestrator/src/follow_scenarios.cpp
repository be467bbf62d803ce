// follow_scenarios: list, check, draw and generate the workspace's scenarios.
//   follow_scenarios list                      every scenario found, with its summary
//   follow_scenarios validate FILE|NAME...     load and check; non-zero on the first error
//   follow_scenarios map NAME --out FILE.png   top-down map of a scenario
//   follow_scenarios families                  the procedural families and their splits
//   follow_scenarios generate FAMILY --split S --count N --out DIR   procedural scenarios
//   follow_scenarios sheet DIR --out FILE.png  maps and first frames of generated scenarios
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include "actor_driver/scenario_map.hpp"
#include "actor_driver/script_player.hpp"
#include "follow_scenario/procedural.hpp"
#include "follow_scenario/scenario.hpp"
#include "orchestrator/procedural.hpp"

namespace {
namespace sc = follow::scenario;
namespace fs = std::filesystem;

void print_summary(const sc::Scenario& s) {
  const follow::actor::ScriptPlayer player(s.script, s.stride_length);
  const std::string note = s.derived_from.empty() ? "" : "  LOOK-ALIKE of " + s.derived_from_text();
  std::printf("%-24s %4d episodes  seed %-6llu %-20s loop %5.1f m / %5.1f s  %s%s\n", s.name.c_str(), s.episodes,
              static_cast<unsigned long long>(s.seed), fs::path(s.world.file).filename().c_str(), player.length(),
              player.duration(), s.file.c_str(), note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"follow_scenarios: list, validate, map and generate the scenarios"};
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
  auto* families = app.add_subcommand("families", "list the procedural scenario families and their splits");
  auto* generate = app.add_subcommand("generate", "write procedural scenarios of a family's split: worlds, YAMLs, maps, checks");
  std::string family, split;
  int count = 1;
  std::optional<std::uint64_t> seed;
  generate->add_option("family", family, "family name (e.g. rooms-v1) or file")->required();
  generate->add_option("--split", split, "train, validation or test (the family's splits)")->required();
  generate->add_option("--count", count, "scenarios, from the split's first seed or --seed")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  generate->add_option("--seed", seed, "first seed (default: the split's first); must lie in the split");
  generate->add_option("--out", out, "folder to write into")->required();
  auto* sheet = app.add_subcommand("sheet", "a picture sheet: each scenario's map beside the robot's first frame");
  std::vector<std::string> sheet_files;
  int columns = 4;
  sheet->add_option("scenarios", sheet_files, "scenario files or names, or a folder of them")->required();
  sheet->add_option("--out", out, "PNG file to write")->required();
  sheet->add_option("--columns", columns, "pairs a row")->capture_default_str()->check(CLI::Range(1, 16));
  CLI11_PARSE(app, argc, argv);

  try {
    if (*list) {
      std::set<std::string> seen;
      for (const auto& dir : sc::scenario_search_path()) {
        for (const auto& f : sc::list_scenario_files(dir)) {
          const std::string stem = fs::path(f).stem().string();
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
    if (*families) {
      for (const auto& dir : sc::scenario_search_path()) {
        const fs::path d = fs::path(dir) / "families";
        if (!fs::is_directory(d)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(d))
          if (e.path().extension() == ".yaml") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto& p : files) {
          const sc::Family f = sc::load_family(p.string());
          std::printf("%-12s version %d ", f.name.c_str(), f.version);
          for (const auto& s : f.splits)
            std::printf(" %s %llu-%llu", s.name.c_str(), static_cast<unsigned long long>(s.first),
                        static_cast<unsigned long long>(s.last));
          std::printf("  %s\n", p.c_str());
        }
      }
      return 0;
    }
    if (*generate) {
      const sc::Family f = sc::load_family(sc::resolve_family(family));
      const sc::Split& s = sc::find_split(f, split);
      const auto files = follow::orchestrator::generate_split(f, split, seed.value_or(s.first), count, out);
      std::printf("%zu scenario(s) of %s, %s split, in %s (index.csv lists them)\n", files.size(), f.name.c_str(),
                  split.c_str(), out.c_str());
      return 0;
    }
    if (*sheet) {
      std::vector<std::string> files;
      for (const auto& t : sheet_files) {
        if (fs::is_directory(t)) {
          for (const auto& f : sc::list_scenario_files(t)) files.push_back(f);
        } else {
          files.push_back(sc::resolve_scenario(t));
        }
      }
      std::vector<std::string> captions;
      for (const auto& f : files) {
        const sc::Scenario s = sc::load_scenario(f);
        captions.push_back(s.name + (s.tag("room").empty() ? std::string()
                                                           : ": " + s.tag("room") + " room, " + s.tag("path") +
                                                                 ", obstacles " + s.tag("obstacles")));
      }
      follow::orchestrator::write_scenario_sheet(files, captions, out, columns);
      std::printf("%s\n", out.c_str());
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
