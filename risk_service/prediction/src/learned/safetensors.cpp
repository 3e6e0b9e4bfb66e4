#include "cooperrisk/prediction/safetensors.hpp"

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace cooperrisk::prediction {
namespace {

// The format is little-endian; so is every machine this project targets (x86-64,
// aarch64). A big-endian port would byte-swap here.
static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes little-endian");

// A header larger than this is not a weights file of ours (and protects the allocation).
constexpr std::uint64_t kMaxHeaderBytes = 100'000'000;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw SafetensorsError(path + ": " + what);
}

std::string read_whole(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open for reading");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) fail(path, "read error");
  return std::move(bytes).str();
}

std::uint64_t element_count(const std::vector<std::int64_t>& shape) {
  std::uint64_t n = 1;
  for (const std::int64_t d : shape) n *= static_cast<std::uint64_t>(d);
  return n;
}

Tensor parse_tensor(const std::string& path, const std::string& name, const nlohmann::json& entry,
                    const std::string& bytes, std::size_t data_start) {
  const auto where = "tensor \"" + name + "\"";
  if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") ||
      !entry.contains("data_offsets")) {
    fail(path, where + ": expected an object with dtype, shape and data_offsets");
  }
  const auto& dtype = entry["dtype"];
  if (!dtype.is_string() || dtype.get<std::string>() != "F32") {
    fail(path, where + " has dtype " + dtype.dump() + ", expected \"F32\"");
  }
  Tensor t;
  const auto& shape = entry["shape"];
  if (!shape.is_array()) fail(path, where + ": shape is not an array");
  for (const auto& d : shape) {
    if (!d.is_number_integer() || d.get<std::int64_t>() < 0) {
      fail(path, where + ": shape entry " + d.dump() + " is not a non-negative integer");
    }
    t.shape.push_back(d.get<std::int64_t>());
  }
  const auto& offsets = entry["data_offsets"];
  if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
      !offsets[1].is_number_unsigned()) {
    fail(path, where + ": data_offsets must be two non-negative integers");
  }
  const auto begin = offsets[0].get<std::uint64_t>();
  const auto end = offsets[1].get<std::uint64_t>();
  const std::uint64_t available = bytes.size() - data_start;
  if (begin > end || end > available) {
    fail(path, where + ": data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
                   "] outside the " + std::to_string(available) + " data bytes (file truncated?)");
  }
  const std::uint64_t count = element_count(t.shape);
  if (end - begin != count * sizeof(float)) {
    fail(path, where + ": " + std::to_string(end - begin) + " bytes for shape " +
                   shape_string(t.shape) + ", expected " + std::to_string(count * sizeof(float)));
  }
  t.values.resize(count);
  if (count > 0) std::memcpy(t.values.data(), bytes.data() + data_start + begin, end - begin);
  return t;
}

}  // namespace

std::string shape_string(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    s += (i == 0 ? "" : ", ") + std::to_string(shape[i]);
  }
  return s + "]";
}

const Tensor& TensorFile::require(std::string_view name,
                                  const std::vector<std::int64_t>& shape) const {
  const auto it = tensors_.find(name);
  if (it == tensors_.end()) fail(path_, "no tensor \"" + std::string(name) + "\"");
  if (it->second.shape != shape) {
    fail(path_, "tensor \"" + std::string(name) + "\" has shape " + shape_string(it->second.shape) +
                    ", expected " + shape_string(shape));
  }
  return it->second;
}

const std::string& TensorFile::require_metadata(std::string_view key) const {
  const auto it = metadata_.find(key);
  if (it == metadata_.end()) fail(path_, "no metadata \"" + std::string(key) + "\"");
  return it->second;
}

int TensorFile::require_metadata_int(std::string_view key) const {
  const std::string& text = require_metadata(key);
  try {
    std::size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  fail(path_, "metadata \"" + std::string(key) + "\" = \"" + text + "\", expected an integer");
}

TensorFile read_safetensors(const std::string& path) {
  const std::string bytes = read_whole(path);
  if (bytes.size() < 8) {
    fail(path, "truncated: " + std::to_string(bytes.size()) +
                   " bytes, a safetensors file starts with an 8-byte header length");
  }
  std::uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data(), 8);
  if (header_size > kMaxHeaderBytes || header_size > bytes.size() - 8) {
    fail(path, "truncated or not safetensors: header length " + std::to_string(header_size) +
                   " but " + std::to_string(bytes.size() - 8) + " bytes follow");
  }
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8,
                                   bytes.begin() + 8 + static_cast<std::ptrdiff_t>(header_size));
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double (found by fuzz_safetensors)
    fail(path, std::string("header is not JSON: ") + e.what());
  }
  if (!header.is_object()) fail(path, "header is not a JSON object");
  const std::size_t data_start = 8 + static_cast<std::size_t>(header_size);
  std::map<std::string, Tensor, std::less<>> tensors;
  std::map<std::string, std::string, std::less<>> metadata;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) fail(path, "__metadata__ is not an object");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) fail(path, "__metadata__." + key + " is not a string");
        metadata.emplace(key, value.get<std::string>());
      }
      continue;
    }
    tensors.emplace(name, parse_tensor(path, name, entry, bytes, data_start));
  }
  return {path, std::move(tensors), std::move(metadata)};
}

void write_safetensors(const std::string& path,
                       const std::map<std::string, Tensor, std::less<>>& tensors,
                       const std::map<std::string, std::string, std::less<>>& metadata) {
  nlohmann::json header = nlohmann::json::object();
  std::uint64_t offset = 0;
  for (const auto& [name, t] : tensors) {
    if (element_count(t.shape) != t.values.size()) {
      fail(path, "tensor \"" + name + "\": " + std::to_string(t.values.size()) +
                     " values for shape " + shape_string(t.shape));
    }
    const std::uint64_t size = t.values.size() * sizeof(float);
    header[name] = {
        {"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + size}}};
    offset += size;
  }
  if (!metadata.empty()) header["__metadata__"] = metadata;
  std::string text = header.dump();
  // Pad with spaces so the data start 8-byte aligned (as the reference writer does).
  while ((8 + text.size()) % 8 != 0) text += ' ';
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot open " + tmp + " for writing");
    const std::uint64_t n = text.size();
    out.write(reinterpret_cast<const char*>(&n), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const auto& [name, t] : tensors) {
      out.write(reinterpret_cast<const char*>(t.values.data()),
                static_cast<std::streamsize>(t.values.size() * sizeof(float)));
    }
    if (!out.flush()) fail(path, "write error");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path, "cannot rename " + tmp + ": " + ec.message());
}

}  // namespace cooperrisk::prediction
