#include "orchestrator/procedural.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "actor_driver/scenario_map.hpp"
#include "reward_monitor/judge.hpp"
#include "reward_monitor/reward.hpp"
#include "follow_episode/actions.hpp"
#include "follow_policies/clearance.hpp"
#include "follow_policies/oracle.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;

namespace {

reward::Contact worst_contact(const std::vector<sim::ContactEvent>& contacts) {
  reward::Contact worst = reward::Contact::kNone;
  for (const auto& c : contacts) {
    if (c.kind == sim::ContactKind::kPerson) worst = reward::Contact::kPerson;
    else if (c.kind == sim::ContactKind::kObstacle && worst != reward::Contact::kPerson) worst = reward::Contact::kObstacle;
    else if (c.kind == sim::ContactKind::kWall && worst == reward::Contact::kNone) worst = reward::Contact::kWall;
  }
  return worst;
}

// The scenario's termination as reward_monitor judges it: with the robot camera's field of view.
reward::TerminationParams judged_termination(const scenario::Scenario& s, const sim::RobotModel& robot) {
  reward::TerminationParams tp = s.termination;
  tp.camera_hfov = robot.camera.horizontal_fov;
  return tp;
}

reward::Pose2 pose2(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d f = X.linear().col(0);
  return {X.translation().x(), X.translation().y(), std::atan2(f.y(), f.x())};
}

// Eq. 1's terms and the geometry the judge reads, at a state of the episode.
reward::RewardTerms terms_at(const reward::RewardParams& rp, const sim::SimStep& st) {
  return reward::compute_reward(rp, {st.robot.x, st.robot.y, st.robot.yaw}, pose2(st.person.X_WH));
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  if (!f.flush()) throw scenario::ScenarioError(p.string() + ": cannot write");
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// A tile of `size` x `size` holding `img` scaled to fit, on white.
cv::Mat tile(const cv::Mat& img, int size, int interpolation) {
  cv::Mat out(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  const double k = std::min(static_cast<double>(size) / img.cols, static_cast<double>(size) / img.rows);
  cv::Mat scaled;
  cv::resize(img, scaled, cv::Size(std::max(1, static_cast<int>(img.cols * k)), std::max(1, static_cast<int>(img.rows * k))),
             0, 0, interpolation);
  scaled.copyTo(out(cv::Rect((size - scaled.cols) / 2, (size - scaled.rows) / 2, scaled.cols, scaled.rows)));
  return out;
}

}  // namespace

void write_scenario_sheet(const std::vector<std::string>& files, const std::vector<std::string>& captions,
                          const std::string& out, int columns) {
  const int size = 256, label = 22;
  const auto robot = follow::sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  const int rows = (static_cast<int>(files.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * (size + label), columns * 2 * size, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const scenario::Scenario s = scenario::load_scenario(files[i]);
    follow::actor::MapOptions mo;
    mo.pixels_per_metre = 20.0;
    const cv::Mat map = follow::actor::draw_scenario_map(s, mo);
    const follow::sim::RenderOptions ro = follow::sim::render_options(robot.camera);
    follow::sim::EpisodeSim env(s, robot, ro);
    env.reset(s.seed, 0);
    std::vector<std::uint8_t> rgb;
    env.render(rgb);
    const cv::Mat frame(ro.height, ro.width, CV_8UC3, rgb.data());
    cv::Mat bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const int x = c * 2 * size, y = r * (size + label);
    tile(map, size, cv::INTER_AREA).copyTo(sheet(cv::Rect(x, y + label, size, size)));
    tile(bgr, size, cv::INTER_NEAREST).copyTo(sheet(cv::Rect(x + size, y + label, size, size)));
    cv::putText(sheet, i < captions.size() ? captions[i] : s.name, cv::Point(x + 4, y + 16), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(out, sheet)) throw std::runtime_error(out + ": cannot write the sheet");
}

OracleCheck check_with_oracle(const scenario::Scenario& s, const sim::RobotModel& robot, int episodes) {
  const reward::RewardParams rp = s.reward;
  reward::EpisodeJudge judge(judged_termination(s, robot));
  sim::EpisodeSim env(s, robot);
  OracleCheck out;
  double reward_sum = 0, length_sum = 0;
  for (int e = 0; e < episodes; ++e) {
    env.reset(s.seed, static_cast<std::uint32_t>(e));
    judge.reset();
    reward::Verdict v;
    double accumulated = 0;
    while (!v.finished()) {
      const auto& st = env.state();
      const int a = policies::oracle_action(st.robot, st.person.X_WH.translation());
      const auto& next = env.step(episode::kPaperActions[a].linear, episode::kPaperActions[a].angular);
      const reward::RewardTerms terms = terms_at(rp, next);
      accumulated += terms.reward;
      v = judge.judge(terms, worst_contact(next.contacts));
    }
    ++out.episodes;
    if (v.status == reward::Status::kSuccess) ++out.successes;
    else ++out.causes[reward::to_string(v.cause)];
    reward_sum += accumulated;
    length_sum += v.step;
  }
  out.mean_reward = episodes > 0 ? reward_sum / episodes : 0.0;
  out.mean_length = episodes > 0 ? length_sum / episodes : 0.0;
  return out;
}

TrackedEpisode track_episode(const scenario::Scenario& s, const sim::RobotModel& robot, std::uint64_t seed,
                             std::uint32_t episode, const std::string& actions, double teacher_clearance,
                             double teacher_lead) {
  const reward::RewardParams rp = s.reward;
  const reward::TerminationParams tp = judged_termination(s, robot);
  reward::EpisodeJudge judge(tp);
  const policies::ClearanceMap map(s.world);
  policies::SafeTeacherOptions teacher;
  teacher.clearance = teacher_clearance;
  policies::PersonLead lead(teacher_lead);
  sim::EpisodeSim env(s, robot);
  TrackedEpisode out;
  out.world = s.name;
  out.episode = episode;
  out.half_fov = 0.5 * tp.camera_hfov;
  auto record = [&](const sim::SimStep& st, bool in_view, const reward::RewardTerms& terms) {
    TrackStep t;
    t.robot_x = st.robot.x;
    t.robot_y = st.robot.y;
    t.robot_yaw = st.robot.yaw;
    const Eigen::Vector3d p = st.person.X_WH.translation();
    t.person_x = p.x();
    t.person_y = p.y();
    t.distance = terms.distance;
    t.bearing = terms.bearing;
    t.in_view = in_view;
    t.teacher = policies::safe_oracle_action(st.robot, lead(st.time, st.robot, p, out.steps.empty()), map, teacher);
    out.steps.push_back(t);
  };
  const sim::SimStep& first = env.reset(seed, episode);
  judge.reset();
  const reward::RewardTerms t0 = terms_at(rp, first);
  record(first, judge.in_view(t0), t0);
  reward::Verdict v;
  for (std::size_t k = 0; k < actions.size() && !v.finished(); ++k) {
    const int a = actions[k] - '0';
    if (a < 0 || a >= episode::kActionCount)
      throw std::runtime_error("episode " + std::to_string(episode) + ": action " + std::to_string(k) + " is '" +
                               std::string(1, actions[k]) + "', not 0, 1 or 2");
    out.steps.back().action = a;
    const auto& next = env.step(episode::kPaperActions[a].linear, episode::kPaperActions[a].angular);
    const reward::RewardTerms terms = terms_at(rp, next);
    v = judge.judge(terms, worst_contact(next.contacts));
    record(next, v.person_in_view, terms);
  }
  out.status = v.status;
  out.cause = v.cause;
  return out;
}

CheckedScenario generate_checked(const scenario::Family& f, const std::string& split, std::uint64_t seed,
                                 const sim::RobotModel& robot, const std::string& dir) {
  (void)scenario::split_for(f, split, seed);  // so that what generate_scenario throws below is a draw that did not fit
  const int needed = static_cast<int>(std::ceil(f.check_min_success * f.check_episodes - 1e-9));
  std::string last;
  for (int draw = 0; draw < f.check_draws; ++draw) {
    CheckedScenario c;
    c.draws = draw + 1;
    try {
      c.generated = scenario::generate_scenario(f, split, seed, draw);
    } catch (const scenario::ScenarioError& e) {
      last = e.what();
      continue;  // no path fitted this room: draw again
    }
    const fs::path world = fs::path(dir) / c.generated.world_file, yaml = fs::path(dir) / c.generated.yaml_file;
    write_file(world, c.generated.sdf);
    write_file(yaml, c.generated.yaml);
    c.scenario = scenario::load_scenario(yaml.string());
    c.check = check_with_oracle(c.scenario, robot, f.check_episodes);
    std::ostringstream causes;
    for (const auto& [cause, n] : c.check.causes) causes << (causes.tellp() > 0 ? ", " : "") << "\"" << cause << "\": " << n;
    std::ostringstream js;
    js << "{\"scenario\": \"" << c.generated.name << "\", \"family\": \"" << f.name << "\", \"version\": " << f.version
       << ", \"split\": \"" << split << "\", \"seed\": " << seed << ", \"draw\": " << draw << ", \"draws_tried\": " << c.draws
       << ", \"check\": {\"policy\": \"oracle\", \"episodes\": " << c.check.episodes << ", \"successes\": "
       << c.check.successes << ", \"success_rate\": " << fixed(c.check.success_rate(), 3) << ", \"needed\": " << needed
       << ", \"failure_causes\": {" << causes.str() << "}, \"mean_accumulated_reward\": " << fixed(c.check.mean_reward, 2)
       << ", \"mean_length\": " << fixed(c.check.mean_length, 1) << "}}\n";
    c.check_json = js.str();
    if (c.check.successes >= needed) return c;
    last = c.generated.name + " draw " + std::to_string(draw) + ": the oracle followed " +
           std::to_string(c.check.successes) + " of " + std::to_string(c.check.episodes) + " episodes (needs " +
           std::to_string(needed) + ")";
    fs::remove(world);
    fs::remove(yaml);
  }
  throw scenario::ScenarioError("family " + f.name + ": seed " + std::to_string(seed) + ": no feasible draw in " +
                                std::to_string(f.check_draws) + " tries (feasibility.draws); the last: " + last);
}

std::vector<std::string> generate_split(const scenario::Family& f, const std::string& split, std::uint64_t first,
                                        int count, const std::string& out, bool quiet, bool skip_infeasible) {
  const scenario::Split& sp = scenario::find_split(f, split);
  if (count < 1) throw scenario::ScenarioError("--count " + std::to_string(count) + ": must be at least 1");
  const std::uint64_t last = first + static_cast<std::uint64_t>(count) - 1;
  if (!sp.contains(first) || (!skip_infeasible && !sp.contains(last)))
    throw scenario::ScenarioError("family " + f.name + ": seeds " + std::to_string(first) + "-" + std::to_string(last) +
                                  " are not all in its " + sp.name + " split [" + std::to_string(sp.first) + ", " +
                                  std::to_string(sp.last) + "]");
  const sim::RobotModel robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  const fs::path target = fs::absolute(out);
  const fs::path staging = target.parent_path() / (target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  std::vector<std::string> names;
  try {
    std::ostringstream index;
    index << "seed,scenario,draws,oracle_successes,oracle_episodes";
    // The labels that differ between the worlds of one split, as index.csv's last columns.
    auto indexed = [](const std::string& k) {
      return k != "seed" && k != "family" && k != "split" && k != "version" && k != "draw";
    };
    bool header = false;
    int draws = 0;
    const auto t0 = std::chrono::steady_clock::now();
    int skipped = 0;
    for (std::uint64_t seed = first; names.size() < static_cast<std::size_t>(count); ++seed) {
      if (!sp.contains(seed))
        throw scenario::ScenarioError("family " + f.name + ": its " + sp.name + " split ends at seed " +
                                      std::to_string(sp.last) + " with " + std::to_string(names.size()) + " of " +
                                      std::to_string(count) + " worlds feasible");
      std::optional<CheckedScenario> checked;
      try {
        checked = generate_checked(f, split, seed, robot, staging.string());
      } catch (const scenario::ScenarioError& e) {
        if (!skip_infeasible) throw;
        ++skipped;
        if (!quiet) std::fprintf(stderr, "follow_scenarios: seed %llu skipped: %s\n", static_cast<unsigned long long>(seed), e.what());
        continue;
      }
      const CheckedScenario& c = *checked;
      if (!header) {
        for (const auto& [k, v] : c.generated.tags)
          if (indexed(k)) index << "," << k;
        index << "\n";
        header = true;
      }
      index << seed << "," << c.generated.name << "," << c.draws << "," << c.check.successes << "," << c.check.episodes;
      for (const auto& [k, v] : c.generated.tags)
        if (indexed(k)) index << "," << v;
      index << "\n";
      write_file(staging / (c.generated.name + ".check.json"), c.check_json);
      actor::write_scenario_map(c.scenario, (staging / (c.generated.name + ".png")).string(), {25.0, 0.5});
      names.push_back(c.generated.yaml_file);
      draws += c.draws;
      if (!quiet) {
        auto tag = [&](const char* key) { return scenario::find_tag(c.generated.tags, key); };
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "follow_scenarios: %s: %s room, %s path, obstacles %s; draw %d kept, oracle %d/%d [%zu/%d, %.1f s]\n",
                     c.generated.name.c_str(), tag("room").c_str(), tag("path").c_str(), tag("obstacles").c_str(), c.draws - 1, c.check.successes, c.check.episodes,
                     names.size(), count, s);
      }
    }
    write_file(staging / "index.csv", index.str());
    fs::create_directories(target);
    for (const auto& e : fs::directory_iterator(staging)) fs::rename(e.path(), target / e.path().filename());
    fs::remove_all(staging);
    if (!quiet) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr,
                   "follow_scenarios: %d scenario(s) generated and checked in %.1f s (%.2f s each): %d draws, %d oracle "
                   "episodes%s\n",
                   count, s, s / count, draws, draws * f.check_episodes,
                   skipped > 0 ? (", " + std::to_string(skipped) + " seed(s) without a feasible draw skipped").c_str() : "");
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
  std::vector<std::string> files;
  for (const auto& n : names) files.push_back((target / n).string());
  return files;
}

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Copies the plain files of `from` into `to` through a staging folder beside `to`, all or
// nothing (the names already in `to` are replaced).
void copy_folder(const fs::path& from, const fs::path& to) {
  const fs::path staging = to.parent_path() / (to.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  try {
    fs::create_directories(staging);
    for (const auto& e : fs::directory_iterator(from))
      if (e.is_regular_file()) fs::copy_file(e.path(), staging / e.path().filename());
    fs::create_directories(to);
    for (const auto& e : fs::directory_iterator(staging)) fs::rename(e.path(), to / e.path().filename());
    fs::remove_all(staging);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
}

// The scenario files of a cached result in seed order, if every world in it is what the
// family makes today from its seed and kept draw; why not, otherwise.
std::optional<std::vector<std::string>> check_cached(const scenario::Family& f, const std::string& split,
                                                     std::uint64_t first, int count, bool skip_infeasible,
                                                     const fs::path& dir, std::string& why) {
  std::ifstream index(dir / "index.csv");
  if (!index) {
    why = "no index.csv";
    return std::nullopt;
  }
  std::string line;
  std::getline(index, line);  // the header
  std::vector<std::string> names;
  std::uint64_t next = first;
  while (std::getline(index, line)) {
    std::stringstream row(line);
    std::string seed_text, name, draws_text;
    std::getline(row, seed_text, ',');
    std::getline(row, name, ',');
    std::getline(row, draws_text, ',');
    std::uint64_t seed = 0;
    int draws = 0;
    try {
      seed = std::stoull(seed_text);
      draws = std::stoi(draws_text);
    } catch (const std::exception&) {
      why = "index.csv line \"" + line + "\" is not seed,scenario,draws,...";
      return std::nullopt;
    }
    if (seed < next || (!skip_infeasible && seed != next) || draws < 1) {
      why = "index.csv: seed " + seed_text + " out of order";
      return std::nullopt;
    }
    next = seed + 1;
    scenario::GeneratedScenario g;
    try {
      g = scenario::generate_scenario(f, split, seed, draws - 1);
    } catch (const scenario::ScenarioError& e) {
      why = name + ": " + e.what();
      return std::nullopt;
    }
    if (g.name != name || read_bytes(dir / g.world_file) != g.sdf || read_bytes(dir / g.yaml_file) != g.yaml ||
        !fs::exists(dir / (g.name + ".check.json"))) {
      why = name + " differs from what seed " + seed_text + " draw " + std::to_string(draws - 1) + " makes now";
      return std::nullopt;
    }
    names.push_back(g.yaml_file);
  }
  if (names.size() != static_cast<std::size_t>(count)) {
    why = std::to_string(names.size()) + " worlds, not " + std::to_string(count);
    return std::nullopt;
  }
  return names;
}

fs::path cache_entry(const std::string& cache, const scenario::Family& f, const std::string& split, std::uint64_t first,
                     int count, bool skip_infeasible) {
  return fs::path(cache) / (f.name + "-" + split + "-" + std::to_string(first) + "-" + std::to_string(count) +
                            (skip_infeasible ? "-skipping" : ""));
}

}  // namespace

bool train_worlds_cached(const std::string& family_name, int count) {
  const std::string cache = world_cache_dir();
  if (cache.empty() || count < 1) return false;
  const scenario::Family f = scenario::load_family(scenario::resolve_family(family_name));
  return fs::exists(cache_entry(cache, f, "train", scenario::find_split(f, "train").first, count, true) / "index.csv");
}

std::string world_cache_dir() {
  if (const char* c = std::getenv("FOLLOW_WORLD_CACHE")) return std::string(c) == "off" ? std::string() : std::string(c);
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "follow" / "worlds").string();
  if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".cache" / "follow" / "worlds").string();
  return {};
}

std::vector<std::string> generate_split_cached(const scenario::Family& f, const std::string& split, std::uint64_t first,
                                               int count, const std::string& out, const std::string& cache, bool quiet,
                                               bool skip_infeasible, bool* from_cache) {
  if (from_cache) *from_cache = false;
  if (cache.empty()) return generate_split(f, split, first, count, out, quiet, skip_infeasible);
  (void)scenario::find_split(f, split);  // an unknown split is the caller's error, not a cache miss
  const fs::path entry = cache_entry(cache, f, split, first, count, skip_infeasible);
  std::string why;
  if (fs::exists(entry)) {
    const auto t0 = std::chrono::steady_clock::now();
    if (const auto names = check_cached(f, split, first, count, skip_infeasible, entry, why)) {
      copy_folder(entry, fs::absolute(out));
      if (!quiet)
        std::fprintf(stderr,
                     "follow_scenarios: %d worlds of %s's %s split copied from the cache %s, each regenerated and "
                     "found identical (the oracle's checks reused) in %.1f s\n",
                     count, f.name.c_str(), split.c_str(), entry.c_str(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (from_cache) *from_cache = true;
      std::vector<std::string> files;
      for (const auto& n : *names) files.push_back((fs::absolute(out) / n).string());
      return files;
    }
    if (!quiet) std::fprintf(stderr, "follow_scenarios: the cache %s is stale (%s): generating anew\n", entry.c_str(), why.c_str());
  }
  const auto files = generate_split(f, split, first, count, out, quiet, skip_infeasible);
  const fs::path fresh = fs::path(cache) / (entry.filename().string() + ".new-" + std::to_string(::getpid()));
  try {
    fs::create_directories(cache);
    copy_folder(out, fresh);
    fs::remove_all(entry);
    fs::rename(fresh, entry);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove_all(fresh, ignored);
    std::fprintf(stderr, "follow_scenarios: warning: the worlds were not kept in the cache %s (%s)\n", entry.c_str(), e.what());
  }
  return files;
}

}  // namespace follow::orchestrator
