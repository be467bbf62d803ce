// sim_frames: plays an episode of a scenario in one process and writes camera frames and
// a top-down view of the episode as PNG files. The oracle follower drives, or the actions
// a run logged (--actions RUN/actions.jsonl) for that episode; --strip FILE writes the
// episode as one image: camera frames side by side, then the top-down view; --video FILE
// writes it as a clip (Motion JPEG AVI, 4 steps a second: twice real time), every step's
// camera frame beside the top-down view with the robot's track so far.
//   sim_frames SCENARIO --out DIR [--steps 40] [--every 10] [--episode 0] [--width W --height H]
//   sim_frames SCENARIO --out DIR --actions RUN/actions.jsonl --episode 3 --strip clip.png --video clip.avi
#include <CLI/CLI.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <filesystem>

#include "actor_driver/scenario_map.hpp"
#include "follow_node/env_link.hpp"
#include "follow_episode/actions.hpp"
#include "follow_policies/oracle.hpp"
#include "sim_bridge/episode_sim.hpp"

int main(int argc, char** argv) {
  namespace sim = follow::sim;
  CLI::App app{"sim_frames: camera frames and a top-down view of one episode, as PNG"};
  std::string name, out, urdf = FOLLOW_DEFAULT_URDF;
  int steps = 40, every = 10, width = 0, height = 0;
  unsigned episode = 0;
  app.add_option("scenario", name, "scenario name or file")->required();
  app.add_option("--out", out, "folder for the PNG files")->required();
  app.add_option("--steps", steps, "control steps to play")->capture_default_str()->check(CLI::Range(1, 10000));
  app.add_option("--every", every, "write a frame every N steps")->capture_default_str()->check(CLI::Range(1, 10000));
  app.add_option("--episode", episode, "episode index (its seeded variation)")->capture_default_str();
  app.add_option("--width", width, "image width (default: the URDF camera's)")->check(CLI::Range(1, 640));
  app.add_option("--height", height, "image height (default: the URDF camera's)")->check(CLI::Range(1, 480));
  app.add_option("--urdf", urdf, "robot description")->capture_default_str();
  std::string actions_file, strip, video;
  std::uint64_t seed_override = 0;
  app.add_option("--actions", actions_file, "play the actions this episode log holds for --episode")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed_override, "run seed (default: the scenario's, or the log's)");
  app.add_option("--strip", strip, "also write the episode as one PNG strip here");
  app.add_option("--video", video, "also write the episode as a clip here (Motion JPEG .avi)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto scenario = follow::scenario::load_scenario(follow::scenario::resolve_scenario(name));
    const auto robot = sim::load_robot_model(urdf);
    sim::EpisodeSim env(scenario, robot, sim::render_options(robot.camera, width, height));
    std::filesystem::create_directories(out);
    std::string actions;
    std::uint64_t seed = seed_override != 0 ? seed_override : scenario.seed;
    if (!actions_file.empty()) {
      const auto log = follow::node::read_episode_log(actions_file);
      const auto it = log.find(episode);
      if (it == log.end())
        throw std::runtime_error(actions_file + ": no episode " + std::to_string(episode));
      actions = it->second.actions;
      if (seed_override == 0) seed = it->second.seed;
      steps = static_cast<int>(actions.size());
    }
    env.reset(seed, episode);
    std::vector<cv::Mat> frames;
    cv::Mat map = follow::actor::draw_scenario_map(scenario);
    const follow::actor::MapOptions mo;
    std::vector<cv::Point> path;
    auto to_px = [&](double x, double y) {  // the map's own projection
      const Eigen::Vector4d e = scenario.world.extent_xy();
      return cv::Point(static_cast<int>((x - (e[0] - mo.margin)) * mo.pixels_per_metre),
                       static_cast<int>(((e[3] + mo.margin) - y) * mo.pixels_per_metre) + 40);
    };
    std::vector<std::uint8_t> rgb;
    cv::VideoWriter clip;
    auto camera_bgr = [&]() {
      env.render(rgb);
      const auto& o = robot.camera;
      cv::Mat img(height > 0 ? height : o.height, width > 0 ? width : o.width, CV_8UC3, rgb.data());
      cv::Mat bgr;
      cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
      return bgr;
    };
    for (int k = 0; k <= steps; ++k) {
      if (k > 0) {
        const int a = actions.empty() ? follow::policies::oracle_action(env.state().robot, env.state().person.X_WH.translation())
                                      : actions[static_cast<std::size_t>(k - 1)] - '0';
        env.step(follow::episode::kPaperActions[a].linear, follow::episode::kPaperActions[a].angular);
      }
      path.push_back(to_px(env.state().robot.x, env.state().robot.y));
      const bool keep = k % every == 0;
      if (video.empty() && !keep) continue;
      const cv::Mat bgr = camera_bgr();  // one render a step, for the clip and the frames both
      auto labelled = [&](cv::Size size) {  // scaled up, with the step written on it
        cv::Mat m;
        cv::resize(bgr, m, size, 0, 0, cv::INTER_NEAREST);
        cv::putText(m, "step " + std::to_string(k), {4, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1,
                    cv::LINE_AA);
        return m;
      };
      if (!video.empty()) {
        const cv::Mat cam = labelled({256, 256});
        cv::Mat view = map.clone();
        cv::polylines(view, path, false, cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
        cv::circle(view, path.back(), static_cast<int>(0.27 * mo.pixels_per_metre), cv::Scalar(60, 160, 60), 2,
                   cv::LINE_AA);
        const Eigen::Vector3d p = env.state().person.X_WH.translation();
        cv::circle(view, to_px(p.x(), p.y()), static_cast<int>(0.25 * mo.pixels_per_metre), cv::Scalar(40, 40, 220),
                   cv::FILLED, cv::LINE_AA);
        cv::Mat side;
        cv::resize(view, side, {view.cols * 256 / view.rows, 256});
        cv::Mat both;
        cv::hconcat(cam, side, both);
        if (!clip.isOpened()) {
          clip.open(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 4.0, both.size());
          if (!clip.isOpened()) throw std::runtime_error(video + ": cannot write a Motion JPEG clip there");
        }
        clip.write(both);
      }
      if (keep) {
        char file[64];
        std::snprintf(file, sizeof file, "frame_%04d.png", k);
        cv::imwrite((std::filesystem::path(out) / file).string(), bgr);
        frames.push_back(labelled({2 * bgr.cols, 2 * bgr.rows}));
      }
    }
    cv::polylines(map, path, false, cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
    cv::imwrite((std::filesystem::path(out) / "episode_topdown.png").string(), map);
    if (!strip.empty()) {
      // Rows of at most 8 frames, the top-down view scaled to the rows' height beside them.
      const int per_row = 8, fw = frames.front().cols, fh = frames.front().rows;
      const int rows = (static_cast<int>(frames.size()) + per_row - 1) / per_row;
      cv::Mat grid(rows * fh, std::min<int>(per_row, static_cast<int>(frames.size())) * fw, CV_8UC3, cv::Scalar(40, 40, 40));
      for (std::size_t i = 0; i < frames.size(); ++i)
        frames[i].copyTo(grid(cv::Rect(static_cast<int>(i % per_row) * fw, static_cast<int>(i / per_row) * fh, fw, fh)));
      cv::Mat side;
      cv::resize(map, side, {map.cols * grid.rows / map.rows, grid.rows});
      cv::Mat both;
      cv::hconcat(grid, side, both);
      cv::imwrite(strip, both);
    }
    std::printf("%s: %d steps, frames every %d, episode_topdown.png\n", out.c_str(), steps, every);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_frames: %s\n", e.what());
    return 1;
  }
}
