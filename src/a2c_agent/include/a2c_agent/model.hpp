#pragma once
// The paper's network (Table 2): four 3x3 convolutions of 32 channels with stride 2 over
// the normalised 128x128x3 frame, an LSTM of 256, an actor head of 3 logits and a critic
// head of 1. One step at a time, batched over environments, with the LSTM state handed in
// and out so that callers reset it per environment at episode start.
#include <torch/torch.h>

#include <cstdint>
#include <string>

namespace follow::a2c {

struct NetConfig {
  std::int64_t height = 128;
  std::int64_t width = 128;
  std::int64_t conv_channels = 32;
  std::int64_t conv_layers = 4;
  std::int64_t hidden = 256;
  std::int64_t actions = 3;
  /// Each frame standardised on its own (its mean subtracted, divided by its deviation)
  /// rather than scaled to [0, 1]: a frame twice as bright, or with half the contrast,
  /// gives the same input. Off in the paper's network and in files before it existed.
  bool frame_norm = false;
  /// The LSTM also takes the action taken before each frame, one-hot (zeros at an
  /// episode's first frame), beside the frame's features: the network knows how it has
  /// just moved when the frame alone cannot tell (the person out of view, a wall filling
  /// it). Off in the paper's network and in files before it existed.
  bool prev_action = false;
};

struct LstmState {
  torch::Tensor h;  ///< [N, hidden]
  torch::Tensor c;
  /// [N, actions] float: the one-hot action taken since h and c were made (zeros before
  /// an episode's first action), where the network takes it (NetConfig::prev_action);
  /// undefined otherwise. recur() hands it back undefined: the caller sets it with
  /// A2CNetImpl::took once the action is chosen.
  torch::Tensor action{};  // {h, c} alone leaves it undefined
};

struct StepOutput {
  torch::Tensor logits;  ///< [N, actions]
  torch::Tensor value;   ///< [N]
  LstmState state;
};

class A2CNetImpl : public torch::nn::Module {
 public:
  explicit A2CNetImpl(const NetConfig& config = {});
  /// obs: [N, 3, H, W] floats, as frames_to_input gives them.
  StepOutput step(const torch::Tensor& obs, const LstmState& state);
  /// The observation encoder alone: [M, 3, H, W] -> [M, features] (batch a whole rollout).
  torch::Tensor encode(const torch::Tensor& obs);
  /// The LSTM and both heads on encoded features.
  StepOutput recur(const torch::Tensor& features, const LstmState& state);
  LstmState initial_state(std::int64_t batch) const;
  /// `state` with the actions ([N] int64) just taken recorded for the next step, where the
  /// network takes them (config().prev_action); `state` itself otherwise.
  LstmState took(const LstmState& state, const torch::Tensor& actions) const;
  /// The critic head's weight and bias (what a critic warm-up trains).
  std::vector<torch::Tensor> critic_parameters() { return critic_->parameters(); }
  const NetConfig& config() const { return config_; }
  /// "conv 4 x 3x3/2 x 32, LSTM 256, 3 actions: 2,394,820 parameters" or the like.
  std::string describe();

 private:
  NetConfig config_;
  torch::nn::Sequential encoder_{nullptr};
  torch::nn::LSTMCell lstm_{nullptr};
  torch::nn::Linear actor_{nullptr};
  torch::nn::Linear critic_{nullptr};
};
TORCH_MODULE(A2CNet);

/// Floating-point operations (a multiply-add counts two) of one sample's forward pass:
/// the convolutions and the LSTM's two matrix products, the element-wise work left out.
/// `first_conv` gives the first convolution's alone (its input needs no gradient, so a
/// backward pass costs two forwards less that one).
double forward_flops(const NetConfig& config);
double first_conv_flops(const NetConfig& config);

/// rgb8 frames as received, [N, H, W, 3] uint8, into the network's input: [N, 3, H, W]
/// floats in [0, 1], or with `config.frame_norm` each frame at mean 0 and deviation 1
/// over its pixels and channels (the deviation floored at kFrameNormMinStd, so a black
/// frame's noise is not blown up).
torch::Tensor frames_to_input(const torch::Tensor& frames, const NetConfig& config);
inline constexpr float kFrameNormMinStd = 0.02f;

/// Zeroes the LSTM state rows (and the previous action's, where it has one) where `reset`
/// ([N] bool) is true (an episode starts there).
LstmState mask_state(const LstmState& s, const torch::Tensor& reset);

/// The rows `index` ([K] int64) of `s`, its previous actions with them where it has them.
LstmState select_state(const LstmState& s, const torch::Tensor& index);
/// `rows` into `s`'s rows `index`, in place; the previous actions too where both have them.
void copy_state(LstmState& s, const torch::Tensor& index, const LstmState& rows);

}  // namespace follow::a2c
