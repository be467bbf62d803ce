#pragma once
// Whether this process can run the A2C update in bfloat16 at speed: no tensors, so it is
// cheap to build and test.
#include <string>

namespace follow::a2c {

/// Why this process cannot run the update in bfloat16 at speed, in words; "" where it can:
/// an x86 CPU with bfloat16 instructions (avx512_bf16 or amx_bf16), oneDNN not capped
/// below them (ONEDNN_MAX_CPU_ISA, or DNNL_MAX_CPU_ISA). Without them LibTorch emulates
/// bfloat16, slower than 32 bits, or oneDNN stops the process, so a Learner asked for
/// bf16_update then updates in 32 bits (its config() says which it does).
std::string bf16_unavailable();
/// The same from what it reads: whether the CPU has the instructions, and the cap's name
/// and value (value null: no cap).
std::string bf16_unavailable(bool cpu_has_bf16, const std::string& cap_name, const char* cap_value);

}  // namespace follow::a2c
