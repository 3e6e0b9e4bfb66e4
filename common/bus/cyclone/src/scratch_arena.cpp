#include "scratch_arena.hpp"

#include <algorithm>

namespace cooperrisk::bus::cyclone {
namespace {
constexpr std::size_t kMinBlockBytes = 4096;
}  // namespace

void* ScratchArena::allocate_bytes(std::size_t bytes, std::size_t alignment) {
  if (!blocks_.empty()) {
    const std::size_t offset = (used_ + alignment - 1) / alignment * alignment;
    if (offset + bytes <= blocks_.back().size) {
      used_ = offset + bytes;
      return blocks_.back().data.get() + offset;
    }
  }
  // new[] of std::byte is aligned for any fundamental type, so offset 0 is aligned.
  const std::size_t last = blocks_.empty() ? 0 : blocks_.back().size;
  const std::size_t size = std::max({bytes, 2 * last, kMinBlockBytes});
  blocks_.push_back({std::make_unique<std::byte[]>(size), size});
  used_ = bytes;
  return blocks_.back().data.get();
}

void ScratchArena::reset() noexcept {
  if (blocks_.size() > 1) {
    // The last write needed several blocks: next time use one block that fits it.
    // Allocation failure here just keeps the old blocks.
    std::size_t total = 0;
    for (const auto& b : blocks_) total += b.size;
    try {
      Block merged{std::make_unique<std::byte[]>(total), total};
      blocks_.clear();
      blocks_.push_back(std::move(merged));
    } catch (...) {
      blocks_.resize(1);
    }
  }
  used_ = 0;
}

std::size_t ScratchArena::capacity() const noexcept {
  std::size_t total = 0;
  for (const auto& b : blocks_) total += b.size;
  return total;
}

}  // namespace cooperrisk::bus::cyclone
