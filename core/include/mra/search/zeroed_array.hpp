// A growable array of trivially copyable values whose new elements start as all-zero bytes,
// for the engine's per-state tables and heaps.
//
// Why not std::vector: a search grows its tables from small to millions of entries, and every
// doubling of a vector copies the whole table into fresh memory (memmove) and zero-fills or
// writes the new part, page-faulting on every new page twice over (the profile of MRA* on the
// 10000x10000 paper problems: 10% memmove, 10% page faults). Here the memory is anonymous pages
// (mmap), which the kernel hands out already zeroed, and growth is mremap, which moves page-table
// entries instead of bytes. A table whose "absent" value is zero (positions stored plus one)
// needs no fill at all.
//
// Fresh pages are not free either: on this machine (a paravirtualised VM) a first-touch fault
// costs microseconds, and a small search that faulted in every page of its tables ran 10-100x
// slower than one reusing warm memory. reset() therefore keeps the pages and zeroes only the
// part the last search wrote, while the capacity that memory_bytes reports starts again from
// one page and grows as before: a search's reported memory and its results are the same
// whatever ran before (its time gains from warm pages, as with malloc's reuse). release()
// returns the pages.
//
// AddressSanitizer does not track mmap'd memory, so under it (scripts/sanitize.sh) the mapping's
// bytes past size() are poisoned: an access past the end is reported, spare capacity included
// (std::vector's spare capacity is not checked by libstdc++ without annotations).
#pragma once

#include <sys/mman.h>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
#define MRA_ZEROED_ARRAY_POISON 1
#endif

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace mra::search {

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable<T>::value, "ZeroedArray holds plain values");

 public:
  ZeroedArray() = default;
  ZeroedArray(const ZeroedArray& other) { *this = other; }
  ZeroedArray(ZeroedArray&& other) noexcept { swap(other); }
  ZeroedArray& operator=(const ZeroedArray& other) {
    if (this == &other) return *this;
    release();
    if (other.size_ > 0) {
      reserve(other.size_);
      resized(0, other.size_);
      std::memcpy(static_cast<void*>(data_), other.data_, other.size_ * sizeof(T));
      size_ = written_ = other.size_;
    }
    return *this;
  }
  ZeroedArray& operator=(ZeroedArray&& other) noexcept {
    if (this != &other) {
      release();
      swap(other);
    }
    return *this;
  }
  ~ZeroedArray() { release(); }

  void swap(ZeroedArray& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
    std::swap(mapped_bytes_, other.mapped_bytes_);
    std::swap(written_, other.written_);
    std::swap(prefaulted_, other.prefaulted_);
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return capacity_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  T& back() { return data_[size_ - 1]; }

  void push_back(const T& value) {
    if (size_ == capacity_) reserve(size_ + 1);
    resized(size_, size_ + 1);
    data_[size_++] = value;
    if (size_ > written_) written_ = size_;
  }
  // Appends `count` values.
  void append(const T* values, size_t count) {
    if (size_ + count > capacity_) reserve(size_ + count);
    resized(size_, size_ + count);
    std::memcpy(static_cast<void*>(data_ + size_), values, count * sizeof(T));
    size_ += count;
    if (size_ > written_) written_ = size_;
  }
  void pop_back() {
    resized(size_, size_ - 1);
    --size_;
  }
  // Grows to `count` elements; the new ones are zero only if never written before (the array
  // has not shrunk over them since its last release).
  void grow_to(size_t count) {
    if (count > capacity_) reserve(count);
    if (count > size_) {
      resized(size_, count);
      size_ = count;
    }
    if (size_ > written_) written_ = size_;
  }
  // Forgets the elements but keeps the pages (and their contents: see grow_to).
  void clear() {
    resized(size_, 0);
    size_ = 0;
  }

  // Forgets the elements and zeroes what was written since the last reset (time proportional to
  // that, not to the mapping), keeping the pages; the reported capacity starts again from zero.
  // A mapping past kKeptBytes (a large search's) gives its pages past kKeptBytes back to the
  // kernel: a worker that ran one huge trial must not hold its memory, against its address-space
  // limit, through every later trial. It keeps the first kKeptBytes, warm: returning them all
  // made the next trial fault in every page it touched inside its clock (an anytime planner
  // after a long trial ran its first, small iteration up to 2x slower than the same search on
  // warm pages).
  void reset() {
    if (mapped_bytes_ > kKeptBytes) keep_head();
    resized(size_, written_);
    if (written_ > 0) std::memset(static_cast<void*>(data_), 0, written_ * sizeof(T));
    resized(written_, 0);
    size_ = capacity_ = written_ = 0;
  }

  // Maps and touches the pages for `count` elements before they are needed, changing nothing
  // else: size and reported capacity stay as they are. On this machine a page's first touch
  // costs about 10 us (a page-table fault in a paravirtualised guest; MADV_POPULATE_WRITE does
  // not avoid it), so a search whose pages are fresh runs up to 10x slower than one on pages
  // a search before it touched; prefaulting outside the clock puts them on an equal footing. A
  // mapping grown past this later faults its new pages as before.
  void prefault(size_t count) {
    if (count * sizeof(T) <= mapped_bytes_ && prefaulted_ >= count) return;
    const size_t capacity = capacity_;
    if (count > capacity_) reserve(count);
    capacity_ = capacity;
    unpoison_mapping();
    // A write per page: a read would map the shared zero page, and the first write fault again.
    volatile char* bytes = reinterpret_cast<volatile char*>(data_);
    for (size_t at = 0; at < mapped_bytes_; at += kPage) bytes[at] = bytes[at];
#ifdef MRA_ZEROED_ARRAY_POISON
    ASAN_POISON_MEMORY_REGION(reinterpret_cast<char*>(data_) + size_ * sizeof(T),
                              mapped_bytes_ - size_ * sizeof(T));
#endif
    prefaulted_ = mapped_bytes_ / sizeof(T);
  }

  // The bytes mapped (warm or not), for tests.
  size_t mapped_bytes() const { return mapped_bytes_; }

  // Returns the pages to the kernel.
  void release() {
    unpoison_mapping();
    if (data_ != nullptr) munmap(static_cast<void*>(data_), mapped_bytes_);
    data_ = nullptr;
    size_ = capacity_ = mapped_bytes_ = written_ = prefaulted_ = 0;
  }

 private:
  static constexpr size_t kPage = 4096;
  static constexpr size_t kHugeFrom = size_t{8} << 20;
  static constexpr size_t kKeptBytes = size_t{64} << 20;

  // Geometric growth, whole pages, from one page after every reset: the capacity counted in
  // memory_bytes is this search's; the mapping grows only past the largest one so far.
  void reserve(size_t count) {
    size_t bytes = capacity_ * sizeof(T) * 2;
    if (bytes < kPage) bytes = kPage;
    while (bytes < count * sizeof(T)) bytes *= 2;
    bytes = (bytes + kPage - 1) / kPage * kPage;
    if (bytes > mapped_bytes_) {
      void* p;
      unpoison_mapping();  // the old addresses may be mapped again by anyone
      if (data_ == nullptr)
        p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      else
        p = mremap(static_cast<void*>(data_), mapped_bytes_, bytes, MREMAP_MAYMOVE);
      if (p == MAP_FAILED) throw std::bad_alloc();
      // Large tables ask for transparent huge pages: one fault per 2 MiB instead of per 4 KiB.
      // Small ones do not, so a small search is not charged for zeroing 2 MiB pages.
      if (bytes >= kHugeFrom) madvise(p, bytes, MADV_HUGEPAGE);
      data_ = static_cast<T*>(p);
      mapped_bytes_ = bytes;
#ifdef MRA_ZEROED_ARRAY_POISON
      ASAN_UNPOISON_MEMORY_REGION(data_, size_ * sizeof(T));
      ASAN_POISON_MEMORY_REGION(reinterpret_cast<char*>(data_) + size_ * sizeof(T),
                                mapped_bytes_ - size_ * sizeof(T));
#endif
    }
    capacity_ = bytes / sizeof(T);
  }

  // Unmaps the mapping past kKeptBytes; the elements below stay as they are, the size at most
  // what was written of the head.
  void keep_head() {
    unpoison_mapping();
    munmap(reinterpret_cast<char*>(data_) + kKeptBytes, mapped_bytes_ - kKeptBytes);
    mapped_bytes_ = kKeptBytes;
    const size_t kept = kKeptBytes / sizeof(T);
    if (written_ > kept) written_ = kept;
    if (prefaulted_ > kept) prefaulted_ = kept;
    size_ = written_;
    capacity_ = capacity_ < kept ? capacity_ : kept;
#ifdef MRA_ZEROED_ARRAY_POISON
    ASAN_POISON_MEMORY_REGION(reinterpret_cast<char*>(data_) + size_ * sizeof(T),
                              mapped_bytes_ - size_ * sizeof(T));
#endif
  }

  // The size goes from `before` to `after` elements: under ASan their bytes become addressable
  // or poisoned. Nothing otherwise.
  void resized([[maybe_unused]] size_t before, [[maybe_unused]] size_t after) {
#ifdef MRA_ZEROED_ARRAY_POISON
    char* base = reinterpret_cast<char*>(data_);
    if (after > before)
      ASAN_UNPOISON_MEMORY_REGION(base + before * sizeof(T), (after - before) * sizeof(T));
    else if (before > after)
      ASAN_POISON_MEMORY_REGION(base + after * sizeof(T), (before - after) * sizeof(T));
#endif
  }
  void unpoison_mapping() {
#ifdef MRA_ZEROED_ARRAY_POISON
    if (data_ != nullptr) ASAN_UNPOISON_MEMORY_REGION(data_, mapped_bytes_);
#endif
  }

  T* data_ = nullptr;
  size_t size_ = 0;
  size_t capacity_ = 0;
  size_t mapped_bytes_ = 0;
  size_t written_ = 0;     // elements written since the last reset: what reset() zeroes
  size_t prefaulted_ = 0;  // elements whose pages prefault() touched (0 once released)
};

}  // namespace mra::search
