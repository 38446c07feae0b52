#include <mra/search/bucket_heap.hpp>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/state_table.hpp>
#include <mra/search/zeroed_array.hpp>

#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

using mra::search::BasicBucketHeap;
using mra::search::IndexedHeap;
using mra::search::OwnedPositions;
using mra::search::StateTable;
using mra::search::ZeroedArray;

TEST_CASE("IndexedHeap agrees with an ordered set under random pushes, decreases and pops") {
  std::mt19937_64 rng(42);
  IndexedHeap heap;
  std::map<uint32_t, std::pair<double, double>> keys;  // id -> (key, tie)
  std::set<std::tuple<double, double, uint32_t>> reference;
  for (int step = 0; step < 20000; ++step) {
    uint32_t id = uint32_t(rng() % 3000);
    if (rng() % 3 != 0) {
      double key = double(rng() % 500), tie = double(rng() % 7);
      auto it = keys.find(id);
      if (it == keys.end()) {
        heap.push_or_decrease(id, key, tie);
        keys[id] = {key, tie};
        reference.insert({key, tie, id});
      } else if (std::make_pair(key, tie) < it->second) {
        reference.erase({it->second.first, it->second.second, id});
        heap.push_or_decrease(id, key, tie);
        it->second = {key, tie};
        reference.insert({key, tie, id});
      } else {
        heap.push_or_decrease(id, key, tie);  // a larger key is ignored
      }
    } else if (!reference.empty()) {
      auto best = *reference.begin();
      REQUIRE(heap.min_key() == std::get<0>(best));
      uint32_t popped = heap.pop();
      // The order is total: equal (key, tie) pairs come out by state index, as in the set.
      REQUIRE(popped == std::get<2>(best));
      auto it = keys.find(popped);
      REQUIRE(it != keys.end());
      REQUIRE(it->second == std::make_pair(std::get<0>(best), std::get<1>(best)));
      reference.erase({it->second.first, it->second.second, popped});
      keys.erase(it);
      REQUIRE_FALSE(heap.contains(popped));
    }
    REQUIRE(heap.size() == reference.size());
  }
  heap.clear();
  REQUIRE(heap.empty());
  for (const auto& [id, key] : keys) REQUIRE_FALSE(heap.contains(id));
}

TEST_CASE("IndexedHeap erase by state removes that entry and keeps the order of the rest") {
  std::mt19937_64 rng(7);
  IndexedHeap heap;
  std::map<uint32_t, std::pair<double, double>> keys;  // id -> (key, tie)
  std::set<std::tuple<double, double, uint32_t>> reference;
  uint64_t erased_inside = 0;  // erased entries that were neither the top nor the last
  for (int step = 0; step < 30000; ++step) {
    const uint32_t id = uint32_t(rng() % 2000);
    const uint64_t op = rng() % 4;
    auto it = keys.find(id);
    if (op < 2 && it == keys.end()) {
      const double key = double(rng() % 300), tie = double(rng() % 5);
      heap.push_or_decrease(id, key, tie);
      keys[id] = {key, tie};
      reference.insert({key, tie, id});
    } else if (op == 2 && it != keys.end()) {
      if (heap.top() != id) ++erased_inside;
      heap.erase(id);
      REQUIRE_FALSE(heap.contains(id));
      reference.erase({it->second.first, it->second.second, id});
      keys.erase(it);
    } else if (op == 3 && !reference.empty()) {
      const auto best = *reference.begin();
      REQUIRE(heap.top() == std::get<2>(best));
      REQUIRE(heap.pop() == std::get<2>(best));
      keys.erase(std::get<2>(best));
      reference.erase(reference.begin());
    }
    REQUIRE(heap.size() == reference.size());
    if (!reference.empty()) REQUIRE(heap.top() == std::get<2>(*reference.begin()));
  }
  for (const auto& [id, key] : keys) REQUIRE(heap.contains(id));
  // Drain: every remaining entry in the set's order (positions and heap order intact).
  while (!reference.empty()) {
    REQUIRE(heap.pop() == std::get<2>(*reference.begin()));
    reference.erase(reference.begin());
  }
  REQUIRE(heap.empty());
  REQUIRE(erased_inside > 1000);
}

// Keys that rise as a search's do (a floor that moves up, offers at and above it), with some
// below the floor (other queues' offers, decreases), at widths from one heap (0) to buckets far
// finer than the keys' spacing (past the bucket cap: those keys stay in the heap).
TEST_CASE("BucketHeap pops as an ordered set at every width under rising and falling keys") {
  for (const double width : {0.0, 1e-9, 0.01, 0.25, 1.0, 7.0, 1e6}) {
    INFO("width " << width);
    std::mt19937_64 rng(11);
    BasicBucketHeap<OwnedPositions> heap;
    heap.set_bucket_width(width);
    std::map<uint32_t, std::pair<double, double>> keys;  // id -> (key, tie)
    std::set<std::tuple<double, double, uint32_t>> reference;
    double floor = 0;
    int pops = 0, passes = 0;
    const auto remove = [&](uint32_t id) {
      reference.erase({keys[id].first, keys[id].second, id});
      keys.erase(id);
    };
    for (int step = 0; step < 40000; ++step) {
      const uint32_t id = uint32_t(rng() % 2500);
      const uint64_t op = rng() % 10;
      auto it = keys.find(id);
      if (op < 5) {
        // An offer: mostly at or above the floor, a quarter of them below it.
        const double offset = double(rng() % 4000) / 64.0;
        const double key = std::max(0.0, rng() % 4 == 0 ? floor - offset / 8 : floor + offset);
        const double tie = double(id % 5);  // a state's h, the engine's tie value, is fixed
        heap.push_or_decrease(id, key, tie);
        if (it == keys.end()) {
          keys[id] = {key, tie};
          reference.insert({key, tie, id});
        } else if (key < it->second.first) {  // a larger or equal key is ignored
          reference.erase({it->second.first, it->second.second, id});
          it->second = {key, tie};
          reference.insert({key, tie, id});
        }
      } else if (op < 6 && it != keys.end()) {
        heap.erase(id);
        remove(id);
        REQUIRE_FALSE(heap.contains(id));
      } else if (op < 9 && !reference.empty()) {
        const auto best = *reference.begin();
        REQUIRE(heap.min_key() == std::get<0>(best));
        REQUIRE(heap.top_tie() == std::get<1>(best));
        REQUIRE(heap.top() == std::get<2>(best));
        REQUIRE(heap.pop() == std::get<2>(best));
        floor = std::max(floor, std::get<0>(best));
        remove(std::get<2>(best));
        ++pops;
      } else if (op == 9 && step % 97 == 0) {
        // A pass over the entries by position (an anytime search's), then the search goes on.
        heap.gather();
        std::set<uint32_t> seen;
        for (size_t i = 0; i < heap.size(); ++i) seen.insert(heap.id_at(i));
        REQUIRE(seen.size() == keys.size());
        for (const auto& [entry, key] : keys) REQUIRE(seen.count(entry) == 1);
        ++passes;
      }
      REQUIRE(heap.size() == reference.size());
      REQUIRE(heap.empty() == reference.empty());
    }
    for (const auto& [id, key] : keys) REQUIRE(heap.contains(id));
    // New keys for every entry (ARA*'s reorder), then a drain in the set's new order.
    std::set<std::tuple<double, double, uint32_t>> rekeyed;
    for (const auto& [id, key] : keys) rekeyed.insert({double(id % 13), key.second, id});
    heap.rekey([](uint32_t id) { return double(id % 13); });
    for (const auto& [key, tie, id] : rekeyed) REQUIRE(heap.pop() == id);
    REQUIRE(heap.empty());
    REQUIRE(pops > 5000);
    REQUIRE(passes > 0);
  }
}

TEST_CASE("StateTable gives dense first-seen indices and finds every state again") {
  StateTable table(3);
  std::mt19937_64 rng(7);
  std::map<std::vector<int32_t>, uint32_t> reference;
  for (int i = 0; i < 50000; ++i) {
    std::vector<int32_t> s = {int32_t(rng() % 100), int32_t(rng() % 100) - 50, int32_t(rng() % 5)};
    bool inserted;
    uint32_t index = table.find_or_insert(s.data(), inserted);
    auto it = reference.find(s);
    if (it == reference.end()) {
      REQUIRE(inserted);
      REQUIRE(index == reference.size());
      reference[s] = index;
    } else {
      REQUIRE_FALSE(inserted);
      REQUIRE(index == it->second);
    }
  }
  REQUIRE(table.size() == reference.size());
  for (const auto& [s, index] : reference) {
    REQUIRE(table.find(s.data()) == index);
    REQUIRE(std::equal(s.begin(), s.end(), table.words(index)));
  }
  int32_t absent[3] = {1000, 0, 0};
  REQUIRE(table.find(absent) == StateTable::kNone);
  table.clear();
  REQUIRE(table.size() == 0);
  REQUIRE(table.find(reference.begin()->first.data()) == StateTable::kNone);
}

TEST_CASE(
    "ZeroedArray keeps its values across growth, starts new elements at zero, copies and moves") {
  ZeroedArray<uint64_t> values;
  REQUIRE(values.empty());
  REQUIRE(values.capacity() == 0);
  // Past several doublings and past the huge-page threshold (8 MiB): mremap must keep the data.
  const size_t count = (size_t{9} << 20) / sizeof(uint64_t);
  for (size_t i = 0; i < count; ++i) values.push_back(i * 2654435761u);
  REQUIRE(values.size() == count);
  REQUIRE(values.capacity() >= count);
  bool kept = true;
  for (size_t i = 0; i < count; ++i) kept = kept && values[i] == i * 2654435761u;
  REQUIRE(kept);
  values.grow_to(count + 100000);
  bool zero = true;
  for (size_t i = count; i < count + 100000; ++i) zero = zero && values[i] == 0;
  REQUIRE(zero);
  const uint64_t more[3] = {7, 8, 9};
  values.append(more, 3);
  REQUIRE(values.back() == 9);

  ZeroedArray<uint64_t> copy(values);
  REQUIRE(copy.size() == values.size());
  REQUIRE(copy[12345] == values[12345]);
  copy[12345] = 1;
  REQUIRE(values[12345] == 12345 * uint64_t{2654435761u});  // a deep copy
  ZeroedArray<uint64_t> moved(std::move(copy));
  REQUIRE(moved[12345] == 1);
  REQUIRE(copy.empty());
  values.release();
  REQUIRE(values.size() == 0);
  REQUIRE(values.capacity() == 0);
  values.push_back(5);
  REQUIRE(values[0] == 5);
}

TEST_CASE("ZeroedArray reset past 64 MiB keeps the first 64 MiB mapped, zeroed where written") {
  // A worker keeps no more than 64 MiB of a huge trial's table, but keeps that much warm: the
  // next trial's small search would otherwise fault in every page it touches inside its clock.
  ZeroedArray<uint64_t> values;
  const size_t count = (size_t{80} << 20) / sizeof(uint64_t);
  values.grow_to(count);
  for (size_t i = 0; i < count; i += 509) values[i] = i + 1;
  REQUIRE(values.mapped_bytes() > (size_t{64} << 20));
  values.reset();
  REQUIRE(values.size() == 0);
  REQUIRE(values.capacity() == 0);
  CHECK(values.mapped_bytes() == (size_t{64} << 20));
  values.grow_to(count);  // the head reused, the tail mapped again
  bool zero = true;
  for (size_t i = 0; i < count; i += 509) zero = zero && values[i] == 0;
  CHECK(zero);
  values.push_back(3);
  CHECK(values.back() == 3);
}

#if defined(__SANITIZE_ADDRESS__)
TEST_CASE("ZeroedArray under ASan: the bytes past size() are poisoned, its elements are not") {
  // AddressSanitizer does not track mmap'd memory by itself; the array tells it (sanitize build).
  const auto poisoned = [](const void* p) { return __asan_address_is_poisoned(p) != 0; };
  ZeroedArray<uint32_t> values;
  for (uint32_t i = 0; i < 5000; ++i) values.push_back(i);
  CHECK_FALSE(poisoned(&values[4999]));
  CHECK(poisoned(values.data() + 5000));  // spare capacity
  values.pop_back();
  CHECK(poisoned(values.data() + 4999));
  values.grow_to(6000);
  CHECK_FALSE(poisoned(&values[5999]));
  CHECK(values[5999] == 0);
  values.reset();  // pages kept, nothing addressable
  CHECK(poisoned(values.data()));
  values.push_back(1);
  CHECK_FALSE(poisoned(values.data()));
  CHECK(poisoned(values.data() + 1));
  ZeroedArray<uint32_t> copy(values);
  CHECK_FALSE(poisoned(copy.data()));
  CHECK(poisoned(copy.data() + 1));
}
#endif

namespace {
long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}
// Minor page faults while `count` elements are pushed into `values`.
template <class T>
long faults_filling(ZeroedArray<T>& values, size_t count) {
  const long before = minor_faults();
  for (size_t i = 0; i < count; ++i) values.push_back(T(i + 1));
  return minor_faults() - before;
}
}  // namespace

TEST_CASE("ZeroedArray prefault touches the pages ahead, changing neither size nor capacity",
          "[prefault]") {
  constexpr size_t kCount = 64 * 1024;  // 512 KiB of uint64_t: 128 pages
  ZeroedArray<uint64_t> fresh;
  // Faults are counted by the kernel per thread; a fresh mapping faults on its first touch of
  // each page, which is what the comparison shows.
  CHECK(faults_filling(fresh, kCount) >= 64);

  ZeroedArray<uint64_t> warm;
  warm.prefault(kCount);
  CHECK(warm.size() == 0);
  CHECK(warm.capacity() == 0);
  CHECK(faults_filling(warm, kCount) <= 2);
  for (size_t i = 0; i < kCount; ++i) REQUIRE(warm[i] == i + 1);
  // The pages stay through a reset (the next search's), zeroed.
  warm.reset();
  warm.grow_to(kCount);
  for (size_t i = 0; i < kCount; ++i) REQUIRE(warm[i] == 0);
}
