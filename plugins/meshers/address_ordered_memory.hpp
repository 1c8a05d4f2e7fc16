#pragma once
// Deterministic meshes from CGAL. CGAL's Delaunay-based meshers order
// equal-priority work by the address of a cell or vertex handle, so the same
// points meshed in two processes whose heaps differ (one log line longer, a
// buffer freed by another thread a moment later) gave different meshes: the
// default run's mesh.ply had 4613 or 4756 vertices from byte-identical
// model.ply files. Inside an AddressOrderedMemory scope every allocation
// through CGAL_ALLOCATOR (the storage of triangulations and their handles)
// comes from one fresh reservation in the order it is made, so handle
// addresses, and with them CGAL's choices, follow the computation alone.
//
// Include this before any CGAL header in every file of this library: the
// macro must be the same in all of them (one definition of each CGAL type).
#ifdef CGAL_MEMORY_H
#error "address_ordered_memory.hpp must come before every CGAL header"
#endif

#include <cstddef>
#include <memory>

namespace aom::meshers {

/// One contiguous, lazily committed reservation handed out front to back.
/// Freed memory is not reused: it all goes when the scope ends, which is why
/// every object allocated inside must also be destroyed inside.
class AddressOrderedMemory {
 public:
  /// Reserves `capacity` bytes of address space (pages are committed when
  /// touched) and makes it the calling thread's until destruction.
  explicit AddressOrderedMemory(std::size_t capacity = std::size_t(8) << 30);
  ~AddressOrderedMemory();
  AddressOrderedMemory(const AddressOrderedMemory&) = delete;
  AddressOrderedMemory& operator=(const AddressOrderedMemory&) = delete;

  /// The calling thread's innermost scope, or null.
  static AddressOrderedMemory* current();
  void* allocate(std::size_t bytes, std::size_t alignment);
  bool owns(const void* p) const;
  std::size_t used() const { return used_; }

 private:
  char* base_ = nullptr;
  std::size_t capacity_ = 0, used_ = 0;
  AddressOrderedMemory* previous_ = nullptr;
};

/// CGAL_ALLOCATOR: the current AddressOrderedMemory, std::allocator outside one.
template <class T>
class AddressOrderedAllocator {
 public:
  using value_type = T;
  AddressOrderedAllocator() noexcept = default;
  template <class U>
  AddressOrderedAllocator(const AddressOrderedAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = AddressOrderedAllocator<U>;
  };

  T* allocate(std::size_t n) {
    if (AddressOrderedMemory* memory = AddressOrderedMemory::current())
      return static_cast<T*>(memory->allocate(n * sizeof(T), alignof(T)));
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const AddressOrderedMemory* memory = AddressOrderedMemory::current();
    if (memory != nullptr && memory->owns(p)) return;  // released with the scope
    std::allocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const AddressOrderedAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const AddressOrderedAllocator<U>&) const noexcept { return false; }
};

}  // namespace aom::meshers

#define CGAL_ALLOCATOR(T) aom::meshers::AddressOrderedAllocator<T>
