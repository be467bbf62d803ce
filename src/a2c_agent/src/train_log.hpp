#pragma once
// train_log.csv: one row per update of a training run, appended across restarts of it.
#include <filesystem>
#include <fstream>

#include "a2c_agent/a2c.hpp"

namespace follow::a2c {

/// Opens `file` to append to, writing the header into a new or empty file. A file whose
/// header is not this version's is refused (std::runtime_error naming it) and left as it is.
std::ofstream open_train_log(const std::filesystem::path& file);

/// One update's row: the run's counters after it, its stats, the run's steps/s so far and
/// the mean reward of its recent episodes. An agreement over no step is an empty cell.
void write_train_log_row(std::ostream& log, const TrainingState& state, const UpdateStats& st, double steps_per_s,
                         double mean_episode_reward);

}  // namespace follow::a2c
