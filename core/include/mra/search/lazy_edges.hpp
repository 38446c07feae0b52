// What the engine keeps for lazy edge evaluation (search.hpp, "Lazy edges"): for each state whose
// back-pointer edge is not yet verified, every edge that reached it (its candidate parents, as
// SMPL's lazy ARA* keeps them), so that an edge found invalid at expansion gives way to the next
// best one; and the goal states reached, so that a goal whose edges all fail gives way to another.
//
// A candidate's value is g(parent) + c(parent, s) at the time the parent generated it, never
// recomputed: the parent's g then was that of a path whose every edge was verified, so the value
// is too (a parent's g may later fall by an edge not yet verified, which is not a proof).
// Memory grows with the edges generated into unverified states, in pages kept between searches
// (ZeroedArray).
#pragma once

#include <mra/search/zeroed_array.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>

namespace mra::search {

class LazyEdgeStore {
 public:
  struct Candidate {
    double value;  // g(parent) at generation + cost
    double cost;
    uint32_t parent;
    uint32_t next;  // the state's next candidate, as a pool index + 1; 0 ends the list
  };
  static constexpr uint32_t kVerified = 1u;  // the state's back-pointer edge was verified
  static constexpr uint32_t kGoal = 2u;      // the state is a goal (listed in goals())

  // Forgets every state's candidates and the goals, keeping the pages.
  void reset() {
    states_.reset();
    pool_.reset();
    goals_.reset();
  }

  // Makes room for state `id` (new states start with no candidate and unverified).
  void track(uint32_t id) {
    if (id >= states_.size()) states_.grow_to(size_t(id) + 1);
  }
  uint32_t& flags(uint32_t id) { return states_[id].flags; }

  void add(uint32_t id, uint32_t parent, double value, double cost) {
    pool_.push_back(Candidate{value, cost, parent, states_[id].head});
    states_[id].head = uint32_t(pool_.size());
  }
  // The state's back-pointer edge is verified: its other candidates can no longer be needed
  // (a later, better edge keeps this one as its fallback).
  void forget_candidates(uint32_t id) { states_[id].head = 0; }

  // Unlinks every candidate of `id` through `parent` (its edge proved invalid) and returns the
  // best of the others (least value, the newest on ties), or nullptr when none is left.
  const Candidate* drop(uint32_t id, uint32_t parent) {
    const Candidate* best = nullptr;
    uint32_t* link = &states_[id].head;
    while (*link != 0) {
      Candidate& c = pool_[*link - 1];
      if (c.parent == parent) {
        *link = c.next;
        continue;
      }
      if (best == nullptr || c.value < best->value) best = &c;
      link = &c.next;
    }
    return best;
  }

  void add_goal(uint32_t id) { goals_.push_back(id); }
  size_t goal_count() const { return goals_.size(); }
  uint32_t goal(size_t i) const { return goals_[i]; }

  size_t memory_bytes() const {
    return states_.capacity() * sizeof(Entry) + pool_.capacity() * sizeof(Candidate) +
           goals_.capacity() * sizeof(uint32_t);
  }

 private:
  struct Entry {
    uint32_t head;  // the first candidate, as a pool index + 1; 0 for none
    uint32_t flags;
  };
  ZeroedArray<Entry> states_;
  ZeroedArray<Candidate> pool_;
  ZeroedArray<uint32_t> goals_;
};

}  // namespace mra::search
