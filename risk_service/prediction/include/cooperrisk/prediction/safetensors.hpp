#pragma once
// A reader and a writer of the safetensors format (the weights of the learned
// predictors; docs/models.md): an 8-byte little-endian header length N, N bytes of JSON
// {"<tensor>": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, ...,
// "__metadata__": {"<key>": "<string>"}}, then the tensor bytes (offsets relative to the
// end of the header, row-major, little-endian).
//
// Only F32 tensors are read and written (the learned predictors' weights); any other
// dtype is an error naming the file and the tensor. Every problem of a file (missing,
// shorter than its header says, a header that is not JSON, offsets outside the data or
// not matching shape x dtype) is reported as SafetensorsError whose message starts with
// the file name. Loading weights is start-up configuration, so this throws (STYLE.md).
//
// Threading: a TensorFile is an immutable value after read_safetensors().

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cooperrisk::prediction {

/// A problem with a safetensors file; what() starts with "<file>: ".
struct SafetensorsError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// One F32 tensor: its shape and its values, row-major.
struct Tensor {
  std::vector<std::int64_t> shape;
  std::vector<float> values;
};

/// "[2, 3]" for error messages.
[[nodiscard]] std::string shape_string(const std::vector<std::int64_t>& shape);

/// The tensors of one file, by name.
class TensorFile {
 public:
  TensorFile() = default;
  TensorFile(std::string path, std::map<std::string, Tensor, std::less<>> tensors,
             std::map<std::string, std::string, std::less<>> metadata)
      : path_(std::move(path)), tensors_(std::move(tensors)), metadata_(std::move(metadata)) {}

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::map<std::string, Tensor, std::less<>>& tensors() const {
    return tensors_;
  }
  [[nodiscard]] const std::map<std::string, std::string, std::less<>>& metadata() const {
    return metadata_;
  }
  /// The tensor `name` with exactly `shape`; SafetensorsError naming the file and the
  /// tensor when it is absent ("<file>: no tensor \"enc.weight\"") or has another shape
  /// ("<file>: tensor \"enc.weight\" has shape [64, 13], expected [64, 12]").
  [[nodiscard]] const Tensor& require(std::string_view name,
                                      const std::vector<std::int64_t>& shape) const;
  /// The metadata value of `key`; SafetensorsError naming the file when absent.
  [[nodiscard]] const std::string& require_metadata(std::string_view key) const;
  /// The metadata value of `key` as an integer; SafetensorsError naming the file, the key
  /// and the text when absent or not an integer.
  [[nodiscard]] int require_metadata_int(std::string_view key) const;

 private:
  std::string path_;
  std::map<std::string, Tensor, std::less<>> tensors_;
  std::map<std::string, std::string, std::less<>> metadata_;
};

/// Reads `path` whole. Throws SafetensorsError (file missing or unreadable, truncated,
/// header not JSON, a dtype other than F32, offsets inconsistent with shape or file).
[[nodiscard]] TensorFile read_safetensors(const std::string& path);

/// Writes `tensors` (values.size() must equal the product of shape) and `metadata` to
/// `path` (via a temporary file renamed into place). Throws SafetensorsError.
void write_safetensors(const std::string& path,
                       const std::map<std::string, Tensor, std::less<>>& tensors,
                       const std::map<std::string, std::string, std::less<>>& metadata = {});

}  // namespace cooperrisk::prediction
