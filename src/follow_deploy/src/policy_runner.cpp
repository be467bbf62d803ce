#include "follow_deploy/policy_runner.hpp"

#include <stdexcept>

#include "a2c_agent/a2c.hpp"
#include "a2c_agent/model.hpp"

namespace follow::deploy {

struct PolicyRunner::Impl {
  a2c::A2CNet net{nullptr};
  a2c::LstmState state;
};

PolicyRunner::PolicyRunner(const std::string& file, int threads) : impl_(std::make_unique<Impl>()) {
  torch::set_num_threads(threads);
  impl_->net = a2c::load_policy(file);
  if (impl_->net->config().actions != 3)
    throw std::runtime_error(file + ": a policy of " + std::to_string(impl_->net->config().actions) +
                             " actions; the base takes the paper's 3");
  reset();
}

PolicyRunner::~PolicyRunner() = default;

int PolicyRunner::width() const { return static_cast<int>(impl_->net->config().width); }
int PolicyRunner::height() const { return static_cast<int>(impl_->net->config().height); }
std::string PolicyRunner::describe() const { return impl_->net->describe(); }

void PolicyRunner::reset() {
  c10::InferenceMode guard;
  impl_->state = impl_->net->initial_state(1);
}

int PolicyRunner::act(const episode::Frame& frame) {
  if (static_cast<int>(frame.width) != width() || static_cast<int>(frame.height) != height() ||
      frame.rgb.size() != static_cast<std::size_t>(width()) * height() * 3)
    throw std::invalid_argument("a frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                                " for a policy of " + std::to_string(width()) + "x" + std::to_string(height()));
  c10::InferenceMode guard;
  const auto pixels = torch::from_blob(const_cast<std::uint8_t*>(frame.rgb.data()),
                                       {1, height(), width(), 3}, torch::kUInt8);
  const a2c::StepOutput out = impl_->net->step(a2c::frames_to_input(pixels, impl_->net->config()), impl_->state);
  const auto logits = out.logits[0].contiguous();
  const float* l = logits.data_ptr<float>();
  for (int i = 0; i < 3; ++i) logits_[static_cast<std::size_t>(i)] = l[i];
  const std::int64_t action = logits.argmax().item<std::int64_t>();
  impl_->state = impl_->net->took(out.state, torch::tensor({action}, torch::kInt64));
  return static_cast<int>(action);
}

}  // namespace follow::deploy
