// libFuzzer: the safetensors reader of the learned predictors' weights. A malformed file
// must throw SafetensorsError (naming the file), never crash or read out of bounds.
#include <cstddef>
#include <cstdint>

#include "cooperrisk/prediction/safetensors.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = cooperrisk::fuzz::write_input(data, size, "weights.safetensors");
  try {
    const cooperrisk::prediction::TensorFile file = cooperrisk::prediction::read_safetensors(path);
    for (const auto& [name, tensor] : file.tensors()) (void)name, (void)tensor;
    (void)file.metadata().size();
  } catch (const cooperrisk::prediction::SafetensorsError&) {
    // the documented outcome for a bad file; any other exception is a finding
  }
  return 0;
}
