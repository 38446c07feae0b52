#include <mra/search/indexed_heap.hpp>
#include <mra/search/monotone_queue.hpp>
#include <mra/search/state_table.hpp>
#include <mra/search/zeroed_array.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

using mra::search::IndexedHeap;
using mra::search::MonotoneQueue;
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
      // Equal (key, tie) pairs may come out in either order; the popped one must be minimal.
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

namespace {

// Runs random pushes, decreases and pops on a MonotoneQueue against an ordered set. Pushed keys
// are the last popped key plus a random step; with `below` > 0, one push in `below` goes under
// the last popped key instead (an inconsistent heuristic). Keys are multiples of 1/8 so that
// equal keys are frequent, and each id's tie value is fixed, as the engine's h is.
uint64_t run_against_reference(uint64_t seed, int below) {
  std::mt19937_64 rng(seed);
  MonotoneQueue queue;
  std::map<uint32_t, std::pair<double, double>> keys;  // id -> (key, tie)
  std::set<std::tuple<double, double, uint32_t>> reference;
  double last = 0.0;
  for (int step = 0; step < 30000; ++step) {
    const uint32_t id = uint32_t(rng() % 2000);
    if (rng() % 5 < 3) {
      double key = last + double(rng() % 200) / 8.0;
      if (below > 0 && rng() % below == 0) key = std::max(0.0, last - double(rng() % 40) / 8.0);
      const double tie = double(id % 7);
      auto it = keys.find(id);
      if (it == keys.end()) {
        queue.push_or_decrease(id, key, tie);
        keys[id] = {key, tie};
        reference.insert({key, tie, id});
      } else if (key < it->second.first) {
        reference.erase({it->second.first, it->second.second, id});
        queue.push_or_decrease(id, key, tie);
        it->second = {key, tie};
        reference.insert({key, tie, id});
      } else {
        queue.push_or_decrease(id, key, tie);  // not lower: ignored
      }
    } else if (!reference.empty()) {
      const auto best = *reference.begin();
      REQUIRE(queue.min_key() == std::get<0>(best));
      REQUIRE(queue.top_tie() == std::get<1>(best));
      const uint32_t popped = queue.pop();
      auto it = keys.find(popped);
      REQUIRE(it != keys.end());
      // Entries equal in key and tie may come out in any order; the popped one must be minimal.
      REQUIRE(it->second == std::make_pair(std::get<0>(best), std::get<1>(best)));
      reference.erase({it->second.first, it->second.second, popped});
      last = it->second.first;
      keys.erase(it);
      REQUIRE_FALSE(queue.contains(popped));
    }
    REQUIRE(queue.size() == reference.size());
    REQUIRE(queue.empty() == reference.empty());
  }
  // Drain: the rest comes out in order too.
  while (!reference.empty()) {
    const auto best = *reference.begin();
    REQUIRE(queue.min_key() == std::get<0>(best));
    const uint32_t popped = queue.pop();
    REQUIRE(keys.at(popped) == std::make_pair(std::get<0>(best), std::get<1>(best)));
    reference.erase({std::get<0>(best), std::get<1>(best), popped});
    keys.erase(popped);
  }
  REQUIRE(queue.empty());
  REQUIRE(queue.min_key() == std::numeric_limits<double>::infinity());
  return queue.side_pushes();
}

}  // namespace

TEST_CASE("MonotoneQueue pops in (key, tie) order under monotone pushes, decreases and pops") {
  for (uint64_t seed : {1, 2, 3}) REQUIRE(run_against_reference(seed, 0) == 0);
}

TEST_CASE("MonotoneQueue stays in order when keys fall below the last minimum") {
  for (int below : {2, 10, 100}) {
    INFO("one push in " << below << " below the last popped key");
    // The falling keys went beside the buckets, and the order held (checked inside).
    REQUIRE(run_against_reference(uint64_t(below), below) > 0);
  }
}

TEST_CASE("MonotoneQueue takes negative and odd keys beside its buckets, and clear forgets all") {
  MonotoneQueue queue;
  queue.push_or_decrease(5, 3.0, 1.0);
  queue.push_or_decrease(6, -2.0, 0.0);
  queue.push_or_decrease(7, 0.0, 2.0);
  queue.push_or_decrease(8, -0.0, 1.0);
  queue.push_or_decrease(9, std::numeric_limits<double>::infinity(), 0.0);
  queue.push_or_decrease(5, 1.0, 1.0);  // a decrease
  queue.push_or_decrease(7, 4.0, 2.0);  // not lower: ignored
  REQUIRE(queue.size() == 5);
  std::vector<uint32_t> order;
  while (!queue.empty()) order.push_back(queue.pop());
  // -0.0 == 0.0: the tie decides between 8 and 7.
  REQUIRE(order == std::vector<uint32_t>{6, 8, 7, 5, 9});
  REQUIRE(queue.side_pushes() >= 2);
  for (uint32_t id = 0; id < 100; ++id) queue.push_or_decrease(id, double(id % 10), 0.0);
  queue.pop();
  queue.clear();
  REQUIRE(queue.empty());
  for (uint32_t id = 0; id < 100; ++id) REQUIRE_FALSE(queue.contains(id));
  queue.push_or_decrease(3, 7.0, 0.0);  // below the keys popped before clear: not beside
  REQUIRE(queue.min_key() == 7.0);
  REQUIRE(queue.pop() == 3);
  queue.reset();
  REQUIRE(queue.empty());
  REQUIRE(queue.side_pushes() == 0);
}

TEST_CASE("MonotoneQueue orders keys one ulp apart by key first, without the side heap") {
  MonotoneQueue queue;
  queue.push_or_decrease(1, 5000.0, 0.0);
  queue.push_or_decrease(2, 5000.0, 1.0);
  REQUIRE(queue.pop() == 1);
  // g + h of a successor rounded just below its parent's: the same band, so bucket 0.
  const double below = std::nextafter(5000.0, 0.0);
  queue.push_or_decrease(3, below, 5.0);
  queue.push_or_decrease(4, std::nextafter(5000.0, 1e9), 0.0);
  REQUIRE(queue.min_key() == below);
  REQUIRE(queue.pop() == 3);
  REQUIRE(queue.pop() == 2);
  REQUIRE(queue.pop() == 4);
  REQUIRE(queue.side_pushes() == 0);
  // A key a whole unit below is another band: beside the buckets, and still first.
  queue.push_or_decrease(5, 5001.0, 0.0);
  queue.push_or_decrease(6, 4999.0, 0.0);
  REQUIRE(queue.side_pushes() == 1);
  REQUIRE(queue.pop() == 6);
  REQUIRE(queue.pop() == 5);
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
