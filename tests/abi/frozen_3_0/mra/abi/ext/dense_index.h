/*
 * mra ABI 3.0 domain extension "mra.dense_index/1": every state inside one box of integers.
 *
 * A domain whose states are (or can be read as) points of a box, word i in
 * [lower[i], lower[i] + extent[i]), returns an mra_dense_index_extension from
 * get_extension(self, MRA_EXTENSION_DENSE_INDEX). The host then numbers states itself, by a
 * closed form it reads once per search, and keeps its per-state lookup in arrays instead of a
 * hash table: no hash, no probing, no comparison of state words.
 *
 * The closed form (what the box promises): states are equal iff their words are equal, and
 *   id(s) = sum_i (s[i] - lower[i]) * stride_i,  stride_0 = 1,  stride_i = stride_(i-1) *
 * extent[i-1] is a bijection from the box onto [0, N), N = product of extent[i]. The host may lay
 * ids out in memory in any order it likes (it tiles them), so the domain promises nothing about
 * locality, only the box. A grid of W x H cells is lower = {0, 0}, extent = {W, H}.
 *
 * The host checks every state it numbers against the box: a state outside it (a domain that
 * declared too small a box) ends the trial as an error naming the state, never a write outside
 * the host's arrays. A box with an extent of 0, or whose N the host cannot hold, is ignored
 * (the host falls back to its hash table). Memory: the host commits memory only for the parts
 * of the box a search touches, and reports it.
 *
 * Extensions version themselves by their id: an incompatible change takes a new id.
 */
#ifndef MRA_ABI_EXT_DENSE_INDEX_H
#define MRA_ABI_EXT_DENSE_INDEX_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_DENSE_INDEX "mra.dense_index/1"

typedef struct mra_dense_index_extension {
  uint32_t struct_size;
  /* Writes the box holding every state of the current problem (every start, successor and
   * goal the domain may produce until the next set_problem) into the caller's arrays of
   * state_words entries each. [instance-thread] */
  mra_status (*get_box)(const mra_domain* self, int32_t* lower, uint32_t* extent);
} mra_dense_index_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_DENSE_INDEX_H */
