// The domain concept of the search engine: what MultiResolutionSearch<Domain> calls.
//
// A model provides
//   uint32_t state_words() const;      // int32 words per state
//   uint32_t max_successors() const;   // bound on one expand call's successors
//   void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
//       // appends successors with cost, h, space mask and flags; may throw on failure
//   void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;
//       // h receives heuristic_count values
// and optionally
//   uint32_t heuristic_count() const;  // default 1; heuristic 0 is the admissible anchor's
//   bool dense_box(int32_t* lower, uint32_t* extent) const;
//       // the box holding every state of the current problem (abi/ext/dense_index.h), state_words
//       // values each; false when the domain offers none. The engine then numbers states by it.
//   std::string state_to_text(const int32_t* state) const;
//   std::vector<std::string> heuristic_names() const;   // or a const reference to one
//   std::vector<std::string> resolution_names() const;  // likewise
//   std::string name() const;  // how messages name the domain: "domain 'grid2d' (/path/grid2d.so)"
//       // the last four only for messages (the engine's checks of heuristic 0 and space masks);
//       // without them a state reads as its words and a heuristic by its index.
//   bool lazy_edges() const;  // true: expand checked its successors as states only, and
//   bool edge_valid(const int32_t* from, const int32_t* to) const;  // checks their edges
//       // (the draft mra.lazy_edges/1-draft); the engine then verifies the edge to a state
//       // before it expands the state or returns a path through it (search.hpp, "Lazy edges")
//
// Two kinds of model exist: a domain class compiled in (the same class a plugin binds with the
// SDK, see mra/sdk/domain.hpp), and mra::loader::AbiDomain, which forwards to a loaded plugin's
// C vtable. Keeping one concept for both is what lets the benchmark measure the ABI's cost.
#pragma once

#include <mra/abi/domain.h>

#include <cstdint>
#include <type_traits>
#include <utility>

namespace mra::search {

template <class D, class = void>
struct is_domain : std::false_type {};

template <class D>
struct is_domain<D, std::void_t<decltype(std::declval<const D&>().state_words()),
                                decltype(std::declval<const D&>().max_successors()),
                                decltype(std::declval<const D&>().expand(
                                    std::declval<const int32_t*>(), uint32_t{},
                                    std::declval<mra_successor_batch&>())),
                                decltype(std::declval<const D&>().evaluate(
                                    std::declval<const int32_t*>(), std::declval<double*>(),
                                    std::declval<uint32_t*>(), std::declval<uint32_t*>()))>>
    : std::true_type {};

template <class D, class = void>
struct has_heuristic_count : std::false_type {};
template <class D>
struct has_heuristic_count<D, std::void_t<decltype(std::declval<const D&>().heuristic_count())>>
    : std::true_type {};

template <class D, class = void>
struct has_dense_box : std::false_type {};
template <class D>
struct has_dense_box<D, std::void_t<decltype(std::declval<const D&>().dense_box(
                            std::declval<int32_t*>(), std::declval<uint32_t*>()))>>
    : std::true_type {};

template <class D, class = void>
struct has_state_to_text : std::false_type {};
template <class D>
struct has_state_to_text<D, std::void_t<decltype(std::declval<const D&>().state_to_text(
                                std::declval<const int32_t*>()))>> : std::true_type {};

template <class D, class = void>
struct has_heuristic_names : std::false_type {};
template <class D>
struct has_heuristic_names<D, std::void_t<decltype(std::declval<const D&>().heuristic_names())>>
    : std::true_type {};

template <class D, class = void>
struct has_resolution_names : std::false_type {};
template <class D>
struct has_resolution_names<D, std::void_t<decltype(std::declval<const D&>().resolution_names())>>
    : std::true_type {};

template <class D, class = void>
struct has_domain_name : std::false_type {};
template <class D>
struct has_domain_name<D, std::void_t<decltype(std::declval<const D&>().name())>> : std::true_type {
};

template <class D, class = void>
struct has_lazy_edges : std::false_type {};
template <class D>
struct has_lazy_edges<
    D, std::void_t<decltype(std::declval<const D&>().lazy_edges()),
                   decltype(std::declval<const D&>().edge_valid(std::declval<const int32_t*>(),
                                                                std::declval<const int32_t*>()))>>
    : std::true_type {};

// Whether the domain defers its edge checks to edge_valid (for the current problem).
template <class D>
bool lazy_edges_of(const D& domain) {
  if constexpr (has_lazy_edges<D>::value)
    return domain.lazy_edges();
  else
    return (void)domain, false;
}

// Whether the edge from `from` to `to` is free; only a lazy domain is asked (the engine calls
// this only when lazy_edges_of is true).
template <class D>
bool edge_valid_of(const D& domain, const int32_t* from, const int32_t* to) {
  if constexpr (has_lazy_edges<D>::value)
    return domain.edge_valid(from, to);
  else
    return (void)domain, (void)from, (void)to, true;
}

// The number of heuristics a domain offers: its heuristic_count(), or 1.
template <class D>
uint32_t heuristic_count_of(const D& domain) {
  if constexpr (has_heuristic_count<D>::value)
    return domain.heuristic_count();
  else
    return (void)domain, 1u;
}

}  // namespace mra::search
