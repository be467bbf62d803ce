#include "a2c_agent/model.hpp"

#include <sstream>

namespace follow::a2c {

A2CNetImpl::A2CNetImpl(const NetConfig& config) : config_(config) {
  encoder_ = torch::nn::Sequential();
  std::int64_t in = 3, h = config.height, w = config.width;
  for (std::int64_t i = 0; i < config.conv_layers; ++i) {
    encoder_->push_back(torch::nn::Conv2d(
        torch::nn::Conv2dOptions(in, config.conv_channels, 3).stride(2).padding(1)));
    encoder_->push_back(torch::nn::ELU());
    in = config.conv_channels;
    h = (h - 1) / 2 + 1;
    w = (w - 1) / 2 + 1;
  }
  encoder_->push_back(torch::nn::Flatten());
  register_module("encoder", encoder_);
  const std::int64_t action_inputs = config.prev_action ? config.actions : 0;
  lstm_ = register_module("lstm", torch::nn::LSTMCell(in * h * w + action_inputs, config.hidden));
  actor_ = register_module("actor", torch::nn::Linear(config.hidden, config.actions));
  critic_ = register_module("critic", torch::nn::Linear(config.hidden, 1));
  // Small initial logits: the first policy is near uniform.
  torch::NoGradGuard no_grad;
  actor_->weight.mul_(0.01);
  actor_->bias.zero_();
  critic_->bias.zero_();
  lstm_->bias_ih.zero_();
  lstm_->bias_hh.zero_();
}

StepOutput A2CNetImpl::step(const torch::Tensor& obs, const LstmState& state) { return recur(encode(obs), state); }

torch::Tensor A2CNetImpl::encode(const torch::Tensor& obs) { return encoder_->forward(obs); }

StepOutput A2CNetImpl::recur(const torch::Tensor& features, const LstmState& state) {
  torch::Tensor input = features;
  if (config_.prev_action) {
    TORCH_CHECK(state.action.defined() && state.action.size(0) == features.size(0),
                "the network takes the previous action, and the state holds none for this batch");
    input = torch::cat({features, state.action.to(features.scalar_type())}, 1);
  }
  auto [h, c] = lstm_->forward(input, std::make_tuple(state.h, state.c));
  return {actor_->forward(h), critic_->forward(h).squeeze(-1), {h, c}};
}

LstmState A2CNetImpl::initial_state(std::int64_t batch) const {
  LstmState s{torch::zeros({batch, config_.hidden}), torch::zeros({batch, config_.hidden})};
  if (config_.prev_action) s.action = torch::zeros({batch, config_.actions});
  return s;
}

LstmState A2CNetImpl::took(const LstmState& state, const torch::Tensor& actions) const {
  if (!config_.prev_action) return state;
  return {state.h, state.c, torch::one_hot(actions.to(torch::kInt64), config_.actions).to(torch::kFloat32)};
}

std::string A2CNetImpl::describe() {
  std::int64_t n = 0;
  for (const auto& p : parameters()) n += p.numel();
  std::ostringstream s;
  s << "conv " << config_.conv_layers << " x 3x3/2 x " << config_.conv_channels << " on " << config_.height << "x"
    << config_.width << "x3, LSTM " << config_.hidden << ", " << config_.actions << " actions: " << n
    << " parameters" << (config_.frame_norm ? ", each frame standardised" : "")
    << (config_.prev_action ? ", the previous action into the LSTM" : "");
  return s.str();
}

double first_conv_flops(const NetConfig& c) {
  const double h = static_cast<double>((c.height - 1) / 2 + 1), w = static_cast<double>((c.width - 1) / 2 + 1);
  return 2.0 * h * w * static_cast<double>(c.conv_channels) * 3.0 * 9.0;
}

double forward_flops(const NetConfig& c) {
  double flops = 0.0;
  std::int64_t in = 3, h = c.height, w = c.width;
  for (std::int64_t i = 0; i < c.conv_layers; ++i) {
    h = (h - 1) / 2 + 1;
    w = (w - 1) / 2 + 1;
    flops += 2.0 * static_cast<double>(h * w * c.conv_channels * in * 9);
    in = c.conv_channels;
  }
  const double features = static_cast<double>(in * h * w + (c.prev_action ? c.actions : 0)),
               gates = 4.0 * static_cast<double>(c.hidden);
  flops += 2.0 * (features + static_cast<double>(c.hidden)) * gates;             // the LSTM's input and hidden products
  flops += 2.0 * static_cast<double>(c.hidden) * static_cast<double>(c.actions + 1);  // the two heads
  return flops;
}

torch::Tensor frames_to_input(const torch::Tensor& frames, const NetConfig& config) {
  torch::Tensor x = frames.permute({0, 3, 1, 2}).to(torch::kFloat32).div_(255.0f);
  if (!config.frame_norm) return x;
  const torch::Tensor mean = x.mean({1, 2, 3}, /*keepdim=*/true);
  const torch::Tensor std = x.std({1, 2, 3}, /*unbiased=*/false, /*keepdim=*/true).clamp_min_(kFrameNormMinStd);
  return x.sub_(mean).div_(std);
}

LstmState mask_state(const LstmState& s, const torch::Tensor& reset) {
  const torch::Tensor keep = (~reset).to(torch::kFloat32).unsqueeze(1);
  return {s.h * keep, s.c * keep, s.action.defined() ? s.action * keep : torch::Tensor()};
}

LstmState select_state(const LstmState& s, const torch::Tensor& index) {
  return {s.h.index_select(0, index), s.c.index_select(0, index),
          s.action.defined() ? s.action.index_select(0, index) : torch::Tensor()};
}

void copy_state(LstmState& s, const torch::Tensor& index, const LstmState& rows) {
  s.h.index_copy_(0, index, rows.h);
  s.c.index_copy_(0, index, rows.c);
  if (s.action.defined() && rows.action.defined()) s.action.index_copy_(0, index, rows.action);
}

}  // namespace follow::a2c
