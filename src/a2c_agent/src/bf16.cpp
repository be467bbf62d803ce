#include "a2c_agent/bf16.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace follow::a2c {

std::string bf16_unavailable(bool cpu_has_bf16, const std::string& cap_name, const char* cap_value) {
  if (!cpu_has_bf16) return "this CPU has no bfloat16 instructions (avx512_bf16 or amx_bf16)";
  if (cap_value == nullptr || *cap_value == '\0') return "";
  std::string cap = cap_value;
  std::transform(cap.begin(), cap.end(), cap.begin(), [](unsigned char ch) { return std::toupper(ch); });
  // oneDNN's ISA names at or above avx512_core_bf16: the bf16, fp16 and AMX levels, AVX10, all.
  for (const char* at_or_above : {"BF16", "FP16", "AMX", "AVX10"})
    if (cap.find(at_or_above) != std::string::npos) return "";
  if (cap == "ALL") return "";
  return cap_name + "=" + cap_value + " caps oneDNN below its bfloat16 instructions";
}

std::string bf16_unavailable() {
#if defined(__x86_64__) && defined(__GNUC__)
  const bool cpu = __builtin_cpu_supports("avx512bf16") || __builtin_cpu_supports("amx-bf16");
#else
  const bool cpu = false;  // measured on x86 only; elsewhere the update stays 32-bit
#endif
  for (const char* name : {"ONEDNN_MAX_CPU_ISA", "DNNL_MAX_CPU_ISA"})
    if (const char* value = std::getenv(name); value != nullptr && *value != '\0')
      return bf16_unavailable(cpu, name, value);
  return bf16_unavailable(cpu, "", nullptr);
}

}  // namespace follow::a2c
