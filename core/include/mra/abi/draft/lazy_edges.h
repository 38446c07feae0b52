/*
 * mra DRAFT domain extension "mra.lazy_edges/1-draft": lazy edge evaluation (as SMPL's and SBPL's
 * lazy searches). A domain that offers it and answers is_lazy with 1 checks the successors
 * expand returns as states only (the state itself valid: in bounds, collision-free), not the
 * motion that reaches them; the search then calls edge_valid for an edge before it expands the
 * state the edge reached and before it returns a path through it, and an invalid edge is never
 * returned. A draft may change in any minor (docs/abi-versions.md, "Drafts").
 *
 * A domain that offers it returns an mra_lazy_edges_extension from
 * get_extension(self, MRA_EXTENSION_LAZY_EDGES_DRAFT). A host or planner that does not know the
 * extension never asks for it; a domain then must check its edges in expand, so a domain offers
 * lazy edges only where it is configured to (the arm's collision.lazy).
 */
#ifndef MRA_ABI_DRAFT_LAZY_EDGES_H
#define MRA_ABI_DRAFT_LAZY_EDGES_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_LAZY_EDGES_DRAFT "mra.lazy_edges/1-draft"

typedef struct mra_lazy_edges_extension {
  uint32_t struct_size;
  /* *lazy = 1 when expand leaves the edge checks of the current problem to edge_valid, 0 when
   * it checks them itself. Asked once per search, after set_problem. [instance-thread] */
  mra_status (*is_lazy)(const mra_domain* self, uint32_t* lazy);
  /* *valid = 1 when the motion from `from` to `to` is valid, 0 when not. `to` is a successor
   * that expand returned for `from` (at some resolution). Deterministic. [instance-thread] */
  mra_status (*edge_valid)(const mra_domain* self, const int32_t* from, const int32_t* to,
                           uint32_t* valid);
} mra_lazy_edges_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_DRAFT_LAZY_EDGES_H */
