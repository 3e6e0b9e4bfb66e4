#pragma once
// Scratch memory for converting a plain message into its C struct for a write:
// arrays of nested C structs (a sequence of detections, tracks, ...) live here until
// dds_write has serialized the sample, then the arena is rewound for the next write.

#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

namespace cooperrisk::bus::cyclone {

/// A bump allocator for trivially destructible objects. Not thread-safe: one per
/// thread (see writer.cpp). Memory is reused across reset() calls.
class ScratchArena {
 public:
  /// `n` value-initialized objects of T, valid until reset().
  template <class T>
    requires std::is_trivially_destructible_v<T> && std::is_trivially_default_constructible_v<T>
  T* allocate(std::size_t n) {
    if (n == 0) return nullptr;
    T* p = static_cast<T*>(allocate_bytes(n * sizeof(T), alignof(T)));
    std::uninitialized_value_construct_n(p, n);
    return p;
  }

  /// Forgets every allocation; keeps (and, after growth, merges) the memory.
  void reset() noexcept;

  /// Bytes reserved from the heap (for tests and statistics).
  [[nodiscard]] std::size_t capacity() const noexcept;

 private:
  struct Block {
    std::unique_ptr<std::byte[]> data;
    std::size_t size = 0;
  };
  void* allocate_bytes(std::size_t bytes, std::size_t alignment);

  std::vector<Block> blocks_;
  std::size_t used_ = 0;  // bytes used in blocks_.back()
};

}  // namespace cooperrisk::bus::cyclone
