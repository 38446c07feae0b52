#include <mra/search/indexed_heap.hpp>
#include <mra/search/state_table.hpp>

#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <set>

using mra::search::IndexedHeap;
using mra::search::StateTable;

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
