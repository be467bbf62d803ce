// The training options: one set of flags, one set of checks, one file.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "a2c_agent/config.hpp"

namespace follow::a2c {
namespace {

namespace fs = std::filesystem;

TrainingOptions parse(std::vector<std::string> args) {
  TrainingOptions o;
  CLI::App app;
  add_training_flags(app, o);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return o;
}

std::string temp_file(const std::string& name) { return (fs::temp_directory_path() / name).string(); }

TEST(TrainingOptions, TheDefaultsAreThePapersAndPassTheChecks) {
  const TrainingOptions o;
  EXPECT_DOUBLE_EQ(o.a2c.learning_rate, 1e-4);
  EXPECT_FLOAT_EQ(o.a2c.gamma, 0.99f);
  EXPECT_EQ(o.a2c.rollout, 20);
  EXPECT_TRUE(std::isinf(o.a2c.reward_floor));
  EXPECT_EQ(check_training_options(o), "");
}

TEST(TrainingOptions, FlagsGoThroughTheFileUnchanged) {
  TrainingOptions o = parse({"--lr", "1e-07", "--lr-decay", "2000", "8000", "--gamma", "0.95", "--rollout", "40", "--reward-floor", "-3.5",
                             "--teacher-coef", "1", "--teacher-decay", "1000", "5000", "--teacher-drive", "0.5",
                             "20000", "--teacher-near-weight", "3", "--teacher-near-distance", "1.5", "--teacher-aside-weight", "2.5",
                             "--teacher-aside-angle", "0.4", "--teacher-lead", "0.5", "--pg-coef", "0", "--checkpoint-every", "7", "--overlap-update", "--value-norm",
                             "--advantage-norm", "--frame-norm", "--prev-action"});
  o.teacher_worlds = {"a.world", "b.world"};
  o.seed = 42;
  ASSERT_EQ(check_training_options(o), "");
  const std::string file = temp_file("follow_training_options.json");
  write_training_options(file, o);
  const TrainingOptions r = read_training_options(file);
  EXPECT_DOUBLE_EQ(r.a2c.learning_rate, 1e-7) << "written exactly, not to 6 decimals";
  EXPECT_EQ(r.a2c.lr_decay_start, 2000u);
  EXPECT_EQ(r.a2c.lr_decay_end, 8000u);
  EXPECT_FLOAT_EQ(r.a2c.gamma, 0.95f);
  EXPECT_EQ(r.a2c.rollout, 40);
  EXPECT_DOUBLE_EQ(r.a2c.reward_floor, -3.5);
  EXPECT_EQ(r.a2c.teacher_decay_start, 1000u);
  EXPECT_EQ(r.a2c.teacher_decay_end, 5000u);
  EXPECT_DOUBLE_EQ(r.a2c.teacher_drive, 0.5);
  EXPECT_EQ(r.a2c.teacher_drive_end, 20000u);
  EXPECT_FLOAT_EQ(r.a2c.teacher_near_weight, 3.0f);
  EXPECT_DOUBLE_EQ(r.a2c.teacher_near_distance, 1.5);
  EXPECT_FLOAT_EQ(r.a2c.teacher_aside_weight, 2.5f);
  EXPECT_DOUBLE_EQ(r.a2c.teacher_aside_angle, 0.4);
  EXPECT_DOUBLE_EQ(r.teacher_lead, 0.5);
  EXPECT_FLOAT_EQ(r.a2c.pg_coef, 0.0f);
  EXPECT_EQ(r.checkpoint_every, 7);
  EXPECT_FALSE(r.synchronous);
  EXPECT_TRUE(r.a2c.value_norm);
  EXPECT_TRUE(r.a2c.advantage_norm);
  EXPECT_TRUE(r.frame_norm);
  EXPECT_TRUE(r.prev_action);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.teacher_worlds, o.teacher_worlds);
  // No floor stays no floor; the paper's synchronous A2C is the default.
  write_training_options(file, TrainingOptions{});
  EXPECT_TRUE(std::isinf(read_training_options(file).a2c.reward_floor));
  EXPECT_TRUE(read_training_options(file).synchronous);
  EXPECT_TRUE(parse({"--synchronous"}).synchronous);
  // A run's file from before the option existed was synchronous A2C.
  TrainingOptions overlapped;
  overlapped.synchronous = false;
  write_training_options(file, overlapped);
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  std::string old = text.str();
  const auto at = old.find("  \"synchronous\"");
  ASSERT_NE(at, std::string::npos);
  old.erase(at, old.find('\n', at) - at + 1);
  std::ofstream(file) << old;
  EXPECT_TRUE(read_training_options(file).synchronous);
  // Nor did it normalise values, advantages or frames, or feed the LSTM the last action.
  for (const char* key : {"  \"value_norm\"", "  \"advantage_norm\"", "  \"frame_norm\"", "  \"prev_action\""}) {
    const auto k = old.find(key);
    ASSERT_NE(k, std::string::npos) << key;
    old.erase(k, old.find('\n', k) - k + 1);
  }
  std::ofstream(file) << old;
  EXPECT_FALSE(read_training_options(file).a2c.value_norm);
  EXPECT_FALSE(read_training_options(file).a2c.advantage_norm);
  EXPECT_FALSE(read_training_options(file).frame_norm);
  EXPECT_FALSE(read_training_options(file).prev_action);
  // Nor did its teacher lead the person.
  const auto lead = old.find("  \"teacher_lead\": 0.0,\n");
  ASSERT_NE(lead, std::string::npos) << old;
  old.erase(lead, old.find('\n', lead) - lead + 1);
  std::ofstream(file) << old;
  EXPECT_DOUBLE_EQ(read_training_options(file).teacher_lead, 0.0);
  // Nor did it weigh the teacher's steps near the person, or aside of the heading.
  for (const char* key : {"  \"teacher_near\"", "  \"teacher_aside\""}) {
    const auto k = old.find(key);
    ASSERT_NE(k, std::string::npos) << key;
    old.erase(k, old.find("],\n", k) + 3 - k);
  }
  std::ofstream(file) << old;
  const TrainingOptions plain = read_training_options(file);
  EXPECT_FLOAT_EQ(plain.a2c.teacher_near_weight, 1.0f);
  EXPECT_DOUBLE_EQ(plain.a2c.teacher_near_distance, 2.0);
  EXPECT_FLOAT_EQ(plain.a2c.teacher_aside_weight, 1.0f);
  EXPECT_DOUBLE_EQ(plain.a2c.teacher_aside_angle, 0.25);
  fs::remove(file);
}

TEST(TrainingOptions, EachRuleNamesItsFlag) {
  auto why = [](std::vector<std::string> args) { return check_training_options(parse(std::move(args))); };
  EXPECT_EQ(why({"--lr", "0"}).rfind("--lr 0: must be > 0", 0), 0u) << why({"--lr", "0"});
  EXPECT_EQ(why({"--gamma", "1.5"}), "--gamma 1.5: must be in [0, 1]");
  EXPECT_EQ(why({"--rollout", "0"}).rfind("--rollout 0:", 0), 0u);
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-decay", "500", "100"}), "--teacher-decay 500 100: END must be past START");
  EXPECT_EQ(why({"--lr-decay", "500", "500"}), "--lr-decay 500 500: END must be past START");
  EXPECT_EQ(why({"--teacher-decay", "100", "500"}), "--teacher-decay needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--pg-coef", "0"}), "--pg-coef 0 needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--teacher-near-weight", "3"}), "--teacher-near-weight needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-near-weight", "0"}), "--teacher-near-weight 0: must be > 0 and <= 100");
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-near-distance", "7"}),
            "--teacher-near-distance 7: must be > 0 and <= 6");
  EXPECT_EQ(why({"--teacher-aside-weight", "3"}), "--teacher-aside-weight needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-aside-weight", "-1"}).rfind("--teacher-aside-weight -1: must be > 0", 0), 0u);
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-aside-angle", "4"}).rfind("--teacher-aside-angle 4: must be > 0", 0), 0u);
  EXPECT_EQ(why({"--teacher-lead", "0.5"}), "--teacher-lead needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-lead", "-0.5"}), "--teacher-lead -0.5: must be in [0, 5]");
  EXPECT_EQ(why({"--teacher-drive", "0.5", "100"}), "--teacher-drive needs a teacher (--teacher-coef > 0)");
  EXPECT_EQ(why({"--teacher-coef", "1", "--teacher-drive", "1.5", "100"}), "--teacher-drive 1.5: must be in [0, 1]");
  EXPECT_THROW(parse({"--teacher-drive", "0.5", "0"}), CLI::ValidationError);
  TrainingOptions o;
  o.teacher_worlds = {"w.world"};
  EXPECT_EQ(check_training_options(o), "--safe-teacher (a2c_agent --teacher-world) needs a teacher (--teacher-coef > 0)");
}

TEST(TrainingOptions, ABadFileFailsNamingItAndTheKey) {
  const std::string file = temp_file("follow_training_options_bad.json");
  auto error_of = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      read_training_options(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  write_training_options(file, TrainingOptions{});
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  const std::string good = text.str();
  EXPECT_NE(error_of("{").find(file + ": not JSON"), std::string::npos);
  EXPECT_EQ(error_of("[1]"), file + ": not a JSON object of training options");
  std::string unknown = good;
  unknown.insert(unknown.find('{') + 1, "\"learning_rate\": 0.1,");
  EXPECT_EQ(error_of(unknown), file + ": unknown option \"learning_rate\"");
  std::string wrong = good;
  wrong.replace(wrong.find("\"rollout\": 20"), 13, "\"rollout\": \"x\"");
  EXPECT_EQ(error_of(wrong), file + ": \"rollout\" is string, not what the option takes");
  std::string missing = good;
  const auto at = missing.find("  \"gamma\"");
  missing.erase(at, missing.find('\n', at) - at + 1);
  EXPECT_EQ(error_of(missing), file + ": no \"gamma\"");
  std::string out_of_range = good;
  out_of_range.replace(out_of_range.find("\"rollout\": 20"), 13, "\"rollout\": 0");
  EXPECT_EQ(error_of(out_of_range).rfind(file + ": --rollout 0:", 0), 0u);
  std::string three = good;
  three.insert(three.find("\"teacher_aside\": [") + 18, "7.0, ");
  EXPECT_EQ(error_of(three), file + ": teacher_aside holds two numbers (weight, angle)");
  fs::remove(file);
}

}  // namespace
}  // namespace follow::a2c
