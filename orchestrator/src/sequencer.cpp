#include "orchestrator/sequencer.hpp"

namespace follow::orchestrator {

void Sequencer::begin(std::uint32_t episode, Time now) {
  key_ = {episode, 0};
  stalls_ = 0;
  reset(now);
}

void Sequencer::retry(Time now) {
  ++key_.attempt;
  reset(now);
}

void Sequencer::reset(Time now) {
  phase_ = Phase::kResetting;
  resend_ = reset_since_ = now;
}

EnvCommand Sequencer::advance(Time now, const std::vector<NodeView>& views) {
  if (phase_ != Phase::kResetting) return {};
  bool all = true;
  for (const auto& v : views) all = all && v.reset_done && v.key == key_;
  if (all) {
    phase_ = Phase::kRunning;
    progress_ = 0;
    progress_at_ = now;
    return {EnvCommand::Kind::kStart, key_};
  }
  if (now < resend_) return {};
  resend_ = now + std::chrono::duration_cast<Clock::duration>(resend_period_);
  return {EnvCommand::Kind::kReset, key_};
}

bool Sequencer::finish(const episode::EpisodeKey& key) {
  if (phase_ != Phase::kRunning || key != key_) return false;
  phase_ = Phase::kIdle;
  return true;
}

bool Sequencer::stalled(Time now, const std::vector<NodeView>& views, std::chrono::duration<double> timeout) {
  if (phase_ != Phase::kRunning) return false;
  std::uint64_t progress = 0;
  for (const auto& v : views) progress += v.step;
  if (progress != progress_) {
    progress_ = progress;
    progress_at_ = now;
    return false;
  }
  if (now - progress_at_ < timeout) return false;
  ++stalls_;
  return true;
}

}  // namespace follow::orchestrator
