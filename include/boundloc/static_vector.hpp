// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// StaticVector<T, N>: up to N values of T stored inline (no heap), the capacity in the
/// type, the size at run time. Full is a normal outcome: push_back() returns false and
/// changes nothing. Functions take the values as std::span (span()), capacity erased.
#include <array>
#include <cstddef>
#include <span>
#include <utility>

#include "boundloc/assert.hpp"

namespace boundloc {

/// Inline storage for up to N values of T. Copyable when T is; a static instance is
/// zero-filled storage when T's defaults are zeros. Elements past size() keep their last
/// value (clear() and resize() to fewer do not destroy), so T should be a plain value.
template <class T, std::size_t N>
class StaticVector {
 public:
  using value_type = T;                        ///< the element type
  using size_type = std::size_t;               ///< sizes and indices
  using iterator = T*;                         ///< contiguous iterator
  using const_iterator = const T*;             ///< contiguous iterator, read-only
  static constexpr std::size_t kCapacity = N;  ///< the capacity, as a constant

  constexpr StaticVector() noexcept = default;

  /// Values in use.
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  /// N.
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  /// True when no value is in use.
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0; }
  /// True when size() == capacity().
  [[nodiscard]] constexpr bool full() const noexcept { return size_ >= N; }

  /// Value i; i < size() (asserted).
  [[nodiscard]] constexpr T& operator[](std::size_t i) noexcept {
    BOUNDLOC_ASSERT(i < size_);
    return items_[i];
  }
  /// Value i; i < size() (asserted).
  [[nodiscard]] constexpr const T& operator[](std::size_t i) const noexcept {
    BOUNDLOC_ASSERT(i < size_);
    return items_[i];
  }
  /// The first value; not empty (asserted).
  [[nodiscard]] constexpr T& front() noexcept { return (*this)[0]; }
  /// The first value; not empty (asserted).
  [[nodiscard]] constexpr const T& front() const noexcept { return (*this)[0]; }
  /// The last value; not empty (asserted).
  [[nodiscard]] constexpr T& back() noexcept { return (*this)[size_ - 1]; }
  /// The last value; not empty (asserted).
  [[nodiscard]] constexpr const T& back() const noexcept { return (*this)[size_ - 1]; }

  /// The storage (capacity() values, the first size() in use).
  [[nodiscard]] constexpr T* data() noexcept { return items_.data(); }
  /// The storage (capacity() values, the first size() in use).
  [[nodiscard]] constexpr const T* data() const noexcept { return items_.data(); }
  [[nodiscard]] constexpr T* begin() noexcept { return items_.data(); }                    ///< first value
  [[nodiscard]] constexpr const T* begin() const noexcept { return items_.data(); }        ///< first value
  [[nodiscard]] constexpr T* end() noexcept { return items_.data() + size_; }              ///< past the last
  [[nodiscard]] constexpr const T* end() const noexcept { return items_.data() + size_; }  ///< past the last

  /// The values in use.
  [[nodiscard]] constexpr std::span<T> span() noexcept { return {items_.data(), size_}; }
  /// The values in use.
  [[nodiscard]] constexpr std::span<const T> span() const noexcept { return {items_.data(), size_}; }
  /// The values in use, as a span (implicit: a view).
  constexpr operator std::span<T>() noexcept { return span(); }  // NOLINT(google-explicit-constructor)
  /// The values in use, as a span (implicit: a view).
  constexpr operator std::span<const T>() const noexcept { return span(); }  // NOLINT(google-explicit-constructor)

  /// Appends v; false (nothing changed) when full.
  [[nodiscard]] constexpr bool push_back(const T& v) noexcept {
    if (full()) return false;
    items_[size_++] = v;
    return true;
  }
  /// Appends T{args...} and returns it; nullptr (nothing changed) when full.
  template <class... Args>
  [[nodiscard]] constexpr T* emplace_back(Args&&... args) noexcept {
    if (full()) return nullptr;
    items_[size_] = T{std::forward<Args>(args)...};
    return &items_[size_++];
  }
  /// Removes the last value; not empty (asserted).
  constexpr void pop_back() noexcept {
    BOUNDLOC_ASSERT(size_ > 0);
    --size_;
  }
  /// No value in use.
  constexpr void clear() noexcept { size_ = 0; }
  /// n values in use, new ones set to T{}; false (nothing changed) when n > capacity().
  [[nodiscard]] constexpr bool resize(std::size_t n) noexcept {
    if (n > N) return false;
    for (std::size_t i = size_; i < n; ++i) items_[i] = T{};
    size_ = n;
    return true;
  }

  /// Same size and equal values in use.
  [[nodiscard]] friend constexpr bool operator==(const StaticVector& a, const StaticVector& b) noexcept {
    if (a.size_ != b.size_) return false;
    for (std::size_t i = 0; i < a.size_; ++i)
      if (!(a.items_[i] == b.items_[i])) return false;
    return true;
  }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace boundloc
