// safetensors: round trips, and clear errors naming the file and the tensor for a
// missing or truncated file, a bad header, other dtypes and wrong shapes.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "cooperrisk/prediction/safetensors.hpp"

namespace cooperrisk::prediction {
namespace {

namespace fs = std::filesystem;

class SafetensorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cooperrisk_safetensors_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  static std::string bytes_of(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  static void write_bytes(const std::string& p, const std::string& b) {
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(b.data(), static_cast<long>(b.size()));
  }
  // A file with a hand-written JSON header and `data_bytes` zero bytes of data.
  static std::string raw_file(const std::string& header, std::size_t data_bytes) {
    std::string b(8, '\0');
    const std::uint64_t n = header.size();
    std::memcpy(b.data(), &n, 8);
    return b + header + std::string(data_bytes, '\0');
  }

  template <class F>
  static std::string error_of(F&& f) {
    try {
      f();
    } catch (const SafetensorsError& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

std::map<std::string, Tensor, std::less<>> sample_tensors() {
  return {{"a.weight", {{2, 3}, {1, 2, 3, 4, 5, 6}}},
          {"a.bias", {{3}, {-1.5F, 0.0F, 1e-30F}}},
          {"empty", {{0, 4}, {}}},
          {"scalar", {{}, {42.0F}}}};
}

TEST_F(SafetensorsTest, RoundTripsTensorsAndMetadata) {
  const auto tensors = sample_tensors();
  write_safetensors(path("w.safetensors"), tensors, {{"model", "lstm"}, {"hidden", "64"}});
  const TensorFile f = read_safetensors(path("w.safetensors"));
  ASSERT_EQ(f.tensors().size(), tensors.size());
  for (const auto& [name, t] : tensors) {
    const Tensor& r = f.require(name, t.shape);
    EXPECT_EQ(r.values, t.values) << name;
  }
  EXPECT_EQ(f.require_metadata("model"), "lstm");
  EXPECT_EQ(f.require_metadata("hidden"), "64");
  // Data start 8-byte aligned; the header length is the first 8 bytes.
  const std::string b = bytes_of(path("w.safetensors"));
  std::uint64_t n = 0;
  std::memcpy(&n, b.data(), 8);
  EXPECT_EQ((8 + n) % 8, 0U);
  EXPECT_EQ(b.size(), 8 + n + (6 + 3 + 0 + 1) * 4);
}

TEST_F(SafetensorsTest, ReadsAHandWrittenFile) {
  // Layout written by another implementation: little-endian floats 1.0, 2.0 at offset 0.
  std::string b = raw_file(
      R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"__metadata__":{"k":"v"}})", 0);
  const float v[2] = {1.0F, 2.0F};
  b.append(reinterpret_cast<const char*>(v), 8);
  write_bytes(path("h.safetensors"), b);
  const TensorFile f = read_safetensors(path("h.safetensors"));
  EXPECT_EQ(f.require("x", {2}).values, (std::vector<float>{1.0F, 2.0F}));
  EXPECT_EQ(f.require_metadata("k"), "v");
}

TEST_F(SafetensorsTest, MissingFileNamesIt) {
  const std::string p = path("none.safetensors");
  EXPECT_EQ(error_of([&] { (void)read_safetensors(p); }), p + ": no such file");
}

TEST_F(SafetensorsTest, TruncatedFilesNameTheFile) {
  write_safetensors(path("w.safetensors"), sample_tensors());
  const std::string full = bytes_of(path("w.safetensors"));
  // Cut inside the data: the last tensor's offsets reach past the end.
  write_bytes(path("t1"), full.substr(0, full.size() - 2));
  EXPECT_NE(error_of([&] { (void)read_safetensors(path("t1")); }).find("file truncated?"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { (void)read_safetensors(path("t1")); }).rfind(path("t1") + ": ", 0), 0U);
  // Cut inside the header.
  write_bytes(path("t2"), full.substr(0, 20));
  EXPECT_NE(
      error_of([&] { (void)read_safetensors(path("t2")); }).find("truncated or not safetensors"),
      std::string::npos);
  // Shorter than the length field.
  write_bytes(path("t3"), full.substr(0, 5));
  EXPECT_EQ(
      error_of([&] { (void)read_safetensors(path("t3")); }),
      path("t3") + ": truncated: 5 bytes, a safetensors file starts with an 8-byte header length");
}

TEST_F(SafetensorsTest, BadHeadersAreReported) {
  write_bytes(path("j"), raw_file("{not json", 0));
  EXPECT_NE(error_of([&] { (void)read_safetensors(path("j")); }).find("header is not JSON"),
            std::string::npos);
  // Found by fuzz_safetensors: a number beyond double is nlohmann's out_of_range, which
  // escaped the reader as a foreign exception.
  write_bytes(path("n"), raw_file(R"({"w":7777000000000000000000066e6666666})", 0));
  EXPECT_NE(error_of([&] { (void)read_safetensors(path("n")); }).find("header is not JSON"),
            std::string::npos);
  write_bytes(path("d"), raw_file(R"({"w":{"dtype":"F16","shape":[2],"data_offsets":[0,4]}})", 4));
  EXPECT_EQ(error_of([&] { (void)read_safetensors(path("d")); }),
            path("d") + ": tensor \"w\" has dtype \"F16\", expected \"F32\"");
  write_bytes(path("s"), raw_file(R"({"w":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", 8));
  EXPECT_EQ(error_of([&] { (void)read_safetensors(path("s")); }),
            path("s") + ": tensor \"w\": 8 bytes for shape [3], expected 12");
}

TEST_F(SafetensorsTest, RequireNamesTheTensorAndBothShapes) {
  write_safetensors(path("w.safetensors"), sample_tensors());
  const TensorFile f = read_safetensors(path("w.safetensors"));
  EXPECT_EQ(error_of([&] {
              (void)f.require("a.weight", {3, 2});
            }),
            path("w.safetensors") + ": tensor \"a.weight\" has shape [2, 3], expected [3, 2]");
  EXPECT_EQ(error_of([&] {
              (void)f.require("b.weight", {2, 3});
            }),
            path("w.safetensors") + ": no tensor \"b.weight\"");
  EXPECT_EQ(error_of([&] { (void)f.require_metadata("model"); }),
            path("w.safetensors") + ": no metadata \"model\"");
}

TEST_F(SafetensorsTest, WriterRejectsInconsistentTensors) {
  EXPECT_NE(error_of([&] {
              write_safetensors(path("x"), {{"w", {{2, 2}, {1, 2, 3}}}});
            }).find("tensor \"w\": 3 values for shape [2, 2]"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(path("x")));
}

}  // namespace
}  // namespace cooperrisk::prediction
