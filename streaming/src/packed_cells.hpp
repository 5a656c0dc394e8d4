#pragma once
// The eviction rebuild's archive of cells (cell_archive.hpp) packed to the bit: each cell's four
// vertex numbers, its four neighbours' positions and its 16 state bits, each number in as many
// bits as the largest needs. The archive sits beside the whole old triangulation, where a
// stream's memory peaks (StreamStats::RebuildHeap); packed it takes 21 bytes a cell on the 1M
// triceratops scan's band (200k vertices, 1M cells) instead of 36.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace convect::streaming {

class PackedCells {
 public:
  PackedCells() = default;
  /// Room for `count` cells whose vertex numbers are below `vertices` and neighbour positions
  /// below `count`; every field starts at 0.
  PackedCells(std::size_t count, std::uint32_t vertices)
      : count_(count), vertices_(vertices), vertex_bits_(bits_for(vertices)), cell_bits_(bits_for(count)),
        record_bits_(4 * vertex_bits_ + 4 * cell_bits_ + 16), words_((count * record_bits_ + 63) / 64 + 1, 0) {}

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  std::uint32_t vertex(std::size_t cell, int i) const { return get(at(cell) + i * vertex_bits_, vertex_bits_); }
  void set_vertex(std::size_t cell, int i, std::uint32_t n) { set(at(cell) + i * vertex_bits_, vertex_bits_, n); }
  std::uint32_t neighbour(std::size_t cell, int i) const { return get(neighbours(cell) + i * cell_bits_, cell_bits_); }
  void set_neighbour(std::size_t cell, int i, std::uint32_t n) { set(neighbours(cell) + i * cell_bits_, cell_bits_, n); }
  std::uint16_t bits(std::size_t cell) const { return static_cast<std::uint16_t>(get(state(cell), 16)); }
  void set_bits(std::size_t cell, std::uint16_t b) { set(state(cell), 16, b); }

  /// The bits a number below `n` needs (at least 1).
  static unsigned bits_for(std::uint64_t n) {
    unsigned b = 1;
    while (b < 32 && (std::uint64_t{1} << b) < n) ++b;
    return b;
  }

 private:
  std::uint64_t at(std::size_t cell) const { return std::uint64_t(cell) * record_bits_; }
  std::uint64_t neighbours(std::size_t cell) const { return at(cell) + 4 * vertex_bits_; }
  std::uint64_t state(std::size_t cell) const { return neighbours(cell) + 4 * cell_bits_; }

  /// A field of `width` bits (at most 32) at bit `pos`, over two words at most.
  std::uint32_t get(std::uint64_t pos, unsigned width) const {
    const std::size_t w = pos / 64;
    const unsigned off = pos % 64;
    std::uint64_t v = words_[w] >> off;
    if (off + width > 64) v |= words_[w + 1] << (64 - off);
    return static_cast<std::uint32_t>(v & mask(width));
  }
  void set(std::uint64_t pos, unsigned width, std::uint32_t value) {
    const std::size_t w = pos / 64;
    const unsigned off = pos % 64;
    const std::uint64_t v = value & mask(width);
    words_[w] = (words_[w] & ~(mask(width) << off)) | (v << off);
    if (off + width > 64) {
      const unsigned low = 64 - off;  // bits in the first word
      words_[w + 1] = (words_[w + 1] & ~(mask(width) >> low)) | (v >> low);
    }
  }
  static std::uint64_t mask(unsigned width) { return (std::uint64_t{1} << width) - 1; }

  std::size_t count_ = 0;
  std::uint32_t vertices_ = 0;
  unsigned vertex_bits_ = 1, cell_bits_ = 1, record_bits_ = 0;
  std::vector<std::uint64_t> words_;
};

}  // namespace convect::streaming
