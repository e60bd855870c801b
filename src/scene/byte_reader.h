// Numbers out of a binary file (STL, PLY), each read checked against the end of the bytes:
// a short file is a failed read at a known offset, never a read past the end.
#pragma once

#include <bit>
#include <cstddef>
#include <cstring>
#include <string_view>
#include <utility>

namespace rt {

enum class ByteOrder { Little, Big };

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes, std::size_t offset = 0)
      : bytes_(bytes), offset_(offset) {}

  std::size_t offset() const { return offset_; }
  std::size_t left() const { return offset_ < bytes_.size() ? bytes_.size() - offset_ : 0; }
  // The bytes not read yet, for a caller that decodes whole records itself.
  std::string_view rest() const { return bytes_.substr(bytes_.size() - left()); }

  // Moves past n bytes; false (and nothing moved) when fewer are left.
  bool skip(std::size_t n) {
    if (n > left()) return false;
    offset_ += n;
    return true;
  }

  // The next sizeof(T) bytes as a T stored in `order`; false when fewer are left.
  template <class T>
  bool read(ByteOrder order, T& out) {
    if (sizeof(T) > left()) return false;
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + offset_, sizeof(T));
    const bool native =
        (order == ByteOrder::Little) == (std::endian::native == std::endian::little);
    if (!native) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    std::memcpy(&out, raw, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

}  // namespace rt
