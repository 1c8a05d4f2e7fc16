#pragma once
// Byte streams for a plugin's saved state (Plugin::saveState / restoreState,
// used by `aom run --resume`). Native byte order: a checkpoint is resumed on
// the machine type that wrote it. Header-only, no heavy includes.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "errors.hpp"

namespace aom {

class StateWriter {
 public:
  template <class T, std::enable_if_t<std::is_trivially_copyable_v<T>, int> = 0>
  void put(const T& value) {
    putBytes(&value, sizeof value);
  }
  void put(const std::string& text) {
    put(std::uint64_t(text.size()));
    putBytes(text.data(), text.size());
  }
  template <class T, std::enable_if_t<std::is_trivially_copyable_v<T>, int> = 0>
  void put(const std::vector<T>& values) {
    put(std::uint64_t(values.size()));
    putBytes(values.data(), values.size() * sizeof(T));
  }
  template <class Scalar, int Rows, int Cols, int Options>
  void put(const Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    static_assert(Rows > 0 && Cols > 0, "fixed-size matrices only");
    putBytes(m.data(), sizeof(Scalar) * Rows * Cols);
  }
  template <class Scalar, int Rows, int Cols, int Options, class Allocator>
  void put(const std::vector<Eigen::Matrix<Scalar, Rows, Cols, Options>, Allocator>& values) {
    put(std::uint64_t(values.size()));
    putBytes(values.data(), values.size() * sizeof(Scalar) * Rows * Cols);
  }
  void putBytes(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  /// Room for `bytes` in all, so that a large state is not copied as it grows.
  void reserve(std::size_t bytes) { bytes_.reserve(bytes); }
  std::size_t size() const { return bytes_.size(); }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads what a StateWriter wrote, in the same order. A short or over-long
/// stream throws Error naming `what` (the instance or file being restored).
class StateReader {
 public:
  StateReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  template <class T, std::enable_if_t<std::is_trivially_copyable_v<T>, int> = 0>
  void get(T& value) {
    getBytes(&value, sizeof value);
  }
  /// A bool is one byte, 0 or 1: any other value is damage, not a truth value
  /// (loading it as a bool would be undefined behaviour).
  void get(bool& value) {
    std::uint8_t byte = 0;
    getBytes(&byte, 1);
    if (byte > 1) corrupt();
    value = byte == 1;
  }
  void get(std::string& text) {
    text.resize(length(1));
    getBytes(text.data(), text.size());
  }
  template <class T, std::enable_if_t<std::is_trivially_copyable_v<T>, int> = 0>
  void get(std::vector<T>& values) {
    values.resize(length(sizeof(T)));
    getBytes(values.data(), values.size() * sizeof(T));
  }
  template <class Scalar, int Rows, int Cols, int Options>
  void get(Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    getBytes(m.data(), sizeof(Scalar) * Rows * Cols);
  }
  template <class Scalar, int Rows, int Cols, int Options, class Allocator>
  void get(std::vector<Eigen::Matrix<Scalar, Rows, Cols, Options>, Allocator>& values) {
    values.resize(length(sizeof(Scalar) * Rows * Cols));
    getBytes(values.data(), values.size() * sizeof(Scalar) * Rows * Cols);
  }
  template <class T>
  T read() {
    T value{};
    get(value);
    return value;
  }
  void getBytes(void* data, std::size_t size) {
    if (size > bytes_.size() - offset_) fail("ends early");
    if (size > 0) std::memcpy(data, bytes_.data() + offset_, size);
    offset_ += size;
  }
  bool atEnd() const { return offset_ == bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - offset_; }
  /// A count read back that cannot be right (more items than bytes left).
  [[noreturn]] void corrupt() const { fail("is damaged"); }
  /// Call after the last get: left-over bytes mean writer and reader disagree.
  void expectEnd() const {
    if (!atEnd()) fail("has " + std::to_string(bytes_.size() - offset_) + " bytes more than expected");
  }

 private:
  std::size_t length(std::size_t element_size) {
    const auto count = read<std::uint64_t>();
    if (element_size > 0 && count > (bytes_.size() - offset_) / element_size) fail("ends early");
    return std::size_t(count);
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error("the saved state of " + what_ + " " + problem +
                " (written by another version of the plugin?); start the run again without --resume");
  }

  const std::string& bytes_;
  std::string what_;
  std::size_t offset_ = 0;
};

}  // namespace aom
