#include "address_ordered_memory.hpp"

#include <sys/mman.h>

#include <new>
#include <string>

#include <aom/errors.hpp>

namespace aom::meshers {
namespace {
thread_local AddressOrderedMemory* innermost = nullptr;
}  // namespace

AddressOrderedMemory::AddressOrderedMemory(std::size_t capacity) : capacity_(capacity) {
  void* reserved = mmap(nullptr, capacity, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (reserved == MAP_FAILED)
    throw Error("meshers: cannot reserve " + std::to_string(capacity >> 20) +
                " MB of address space for CGAL's triangulations (is `ulimit -v` set?); lift the limit");
  base_ = static_cast<char*>(reserved);
  previous_ = innermost;
  innermost = this;
}

AddressOrderedMemory::~AddressOrderedMemory() {
  innermost = previous_;
  munmap(base_, capacity_);
}

AddressOrderedMemory* AddressOrderedMemory::current() { return innermost; }

void* AddressOrderedMemory::allocate(std::size_t bytes, std::size_t alignment) {
  const std::size_t start = (used_ + alignment - 1) / alignment * alignment;
  if (start + bytes > capacity_ || start + bytes < start) throw std::bad_alloc();  // CGAL's own failure path
  used_ = start + bytes;
  return base_ + start;
}

bool AddressOrderedMemory::owns(const void* p) const {
  const char* c = static_cast<const char*>(p);
  return c >= base_ && c < base_ + capacity_;
}

}  // namespace aom::meshers
