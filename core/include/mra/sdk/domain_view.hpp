// A domain as a planner plugin sees it: the host's checked adapter (an mra_domain, see
// abi/planner.h) wrapped as a model of the search engine's domain concept
// (mra/search/domain_concept.hpp), so a planner runs MultiResolutionSearch<DomainView> exactly as
// the host's engine does. Header-only.
//
// Every failed call throws: mra::sdk::Error with the adapter's message, or std::bad_alloc (an
// OutOfMemory) when the domain's memory budget was exceeded, so that a planner ends the solve
// with the right status however it catches errors.
#pragma once

#include <mra/abi/domain.h>
#include <mra/abi/draft/lazy_edges.h>
#include <mra/abi/ext/dense_index.h>
#include <mra/sdk/config.hpp>

#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <utility>
#include <vector>

namespace mra::sdk {

class DomainView {
 public:
  // `domain` must outlive the view; it is the adapter the planner's create received.
  explicit DomainView(const mra_domain* domain) : domain_(domain) {
    if (!domain_ || !domain_->get_info) throw Error("the planner was given no domain");
    info_.struct_size = sizeof info_;
    check("get_info", domain_->get_info(domain_, &info_));
    for (uint32_t i = 0; i < info_.resolution_count; ++i)
      resolution_names_.emplace_back(info_.resolution_names[i]);
    for (uint32_t i = 0; i < info_.heuristic_count; ++i)
      heuristic_names_.emplace_back(info_.heuristic_names[i]);
    dense_ = static_cast<const mra_dense_index_extension*>(extension(MRA_EXTENSION_DENSE_INDEX));
    lazy_ = static_cast<const mra_lazy_edges_extension*>(extension(MRA_EXTENSION_LAZY_EDGES_DRAFT));
    if (lazy_ &&
        (lazy_->struct_size < offsetof(mra_lazy_edges_extension, edge_valid) + sizeof(void*) ||
         !lazy_->is_lazy || !lazy_->edge_valid))
      lazy_ = nullptr;
  }

  // ---- The engine's domain concept.
  uint32_t state_words() const { return info_.state_words; }
  uint32_t max_successors() const { return info_.max_successors; }
  uint32_t heuristic_count() const { return info_.heuristic_count; }
  uint32_t resolution_count() const { return info_.resolution_count; }
  const std::vector<std::string>& resolution_names() const { return resolution_names_; }
  const std::vector<std::string>& heuristic_names() const { return heuristic_names_; }
  void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const {
    const mra_status status = domain_->expand(domain_, state, resolution, &out);
    if (status != MRA_OK) fail("expand", status);
  }
  void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const {
    const mra_status status = domain_->evaluate(domain_, state, 1, h, space_mask, flags);
    if (status != MRA_OK) fail("evaluate", status);
  }
  bool dense_box(int32_t* lower, uint32_t* extent) const {
    if (!dense_) return false;
    const mra_status status = dense_->get_box(domain_, lower, extent);
    if (status == MRA_ERROR_UNSUPPORTED) return false;
    if (status != MRA_OK) fail("dense_index get_box", status);
    return true;
  }
  // The draft mra.lazy_edges/1-draft: asked once per search (false when not offered), and
  // each edge the engine verifies.
  bool lazy_edges() const {
    if (!lazy_) return false;
    uint32_t lazy = 0;
    const mra_status status = lazy_->is_lazy(domain_, &lazy);
    if (status != MRA_OK) fail("lazy_edges is_lazy", status);
    return lazy != 0;
  }
  bool edge_valid(const int32_t* from, const int32_t* to) const {
    uint32_t valid = 0;
    const mra_status status = lazy_->edge_valid(domain_, from, to, &valid);
    if (status != MRA_OK) fail("lazy_edges edge_valid", status);
    return valid != 0;
  }
  std::string state_to_text(const int32_t* state) const {
    char text[256];
    mra_message_buffer buffer{text, sizeof text};
    text[0] = '\0';
    check("state_to_text", domain_->state_to_text(domain_, state, buffer));
    return text;
  }
  std::string name() const { return "the domain"; }

  // ---- For planners.
  // The host's checked adapter of extension `id`, or null when the domain does not offer it.
  const void* extension(const char* id) const {
    return domain_->get_extension ? domain_->get_extension(domain_, id) : nullptr;
  }
  const mra_domain* raw() const { return domain_; }
  // Throws what a failed call on the adapter means.
  [[noreturn]] void fail(const char* call, mra_status status) const {
    char text[1024];
    text[0] = '\0';
    mra_error error{sizeof(mra_error), {text, sizeof text}, nullptr};
    if (domain_->last_error) domain_->last_error(domain_, &error);
    std::string message = text[0] ? text : std::string(call) + " failed";
    if (status == MRA_ERROR_OUT_OF_MEMORY) throw OutOfMemory(message);
    throw Error(message, nullptr, status);
  }
  void check(const char* call, mra_status status) const {
    if (status != MRA_OK) fail(call, status);
  }

 private:
  const mra_domain* domain_;
  mra_domain_info info_{};
  std::vector<std::string> resolution_names_, heuristic_names_;
  const mra_dense_index_extension* dense_ = nullptr;
  const mra_lazy_edges_extension* lazy_ = nullptr;  // NULL: not offered (or too short)
};

}  // namespace mra::sdk
