#include "train_log.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace follow::a2c {
namespace {

constexpr const char* kHeader =
    "update,env_steps,episodes,policy_loss,value_loss,entropy,mean_return,grad_norm,steps_per_s,"
    "mean_episode_reward,aux_loss,teacher_loss,teacher_agreement,near_share,near_agreement,unseen_share,"
    "unseen_agreement";

// A share for the log: empty where there is none (NaN), else as the other cells are written.
std::string cell(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

std::ofstream open_train_log(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  if (fs::exists(file) && fs::file_size(file) > 0) {
    // Rows go on where a restarted run left off, in the columns its header names.
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    if (first != kHeader)
      throw std::runtime_error(file.string() + ": its columns are an older version's; move it aside to go on in this folder");
  }
  std::ofstream log(file, std::ios::app);
  if (log.tellp() == 0) log << kHeader << "\n";
  return log;
}

void write_train_log_row(std::ostream& log, const TrainingState& state, const UpdateStats& st, double steps_per_s,
                         double mean_episode_reward) {
  log << state.updates << "," << state.env_steps << "," << state.episodes << "," << st.policy_loss << ","
      << st.value_loss << "," << st.entropy << "," << st.mean_return << "," << st.grad_norm << "," << steps_per_s << ","
      << mean_episode_reward << "," << st.aux_loss << "," << st.teacher_loss << "," << st.teacher_agreement << ","
      << st.near_share << "," << cell(st.near_agreement) << "," << st.unseen_share << "," << cell(st.unseen_agreement)
      << "\n";
}

}  // namespace follow::a2c
