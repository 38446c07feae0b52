/*
 * mra ABI 3.2 domain extension "mra.render_png/1": pictures of a search (3.2 appended the
 * planner's label to the request).
 *
 * A domain that can draw its space returns an mra_render_png_extension from
 * get_extension(self, MRA_EXTENSION_RENDER_PNG). Extensions version themselves by their id:
 * an incompatible change takes a new id ("mra.render_png/2").
 */
#ifndef MRA_ABI_EXT_RENDER_PNG_H
#define MRA_ABI_EXT_RENDER_PNG_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_RENDER_PNG "mra.render_png/1"

/* What a picture shows. All arrays are owned by the host and valid for the call. */
typedef struct mra_render_request {
  uint32_t struct_size;
  const char* path;               /* PNG file to write */
  const int32_t* expanded_states; /* expanded_count * state_words words, in expansion order */
  const uint32_t* expanded_queue; /* the queue (0 = anchor) that expanded each state */
  uint32_t expanded_count;
  uint32_t queue_count;
  const int32_t* path_states; /* path_count * state_words words, start first; may be empty */
  uint32_t path_count;
  /* Appended: a plugin reads these only when struct_size covers them (an older host's request
   * ends at path_count). A continuous planner's path (RRT-Connect, RRT*, QDTree): point_count
   * points of point_dimension values each, in the coordinates of the domain's
   * mra.continuous_space/1, start first. NULL and 0 for a lattice path, which comes in
   * path_states. */
  const double* path_points;
  uint32_t point_count;
  uint32_t point_dimension;

  /* ---- ABI 3.2 (present when struct_size covers it; a 3.0 or 3.1 host's request ends above) ---
   * The label of the planner whose search this is, as the experiment file spells it (UTF-8, any
   * characters; the file name in `path` carries a file-safe form of it). NULL when the host has
   * none. A plugin given an older request falls back to the file name. */
  const char* label;
} mra_render_request;

typedef struct mra_render_png_extension {
  uint32_t struct_size;
  /* Writes a picture of the current problem's search. On failure the message is the
   * instance's last_error. [instance-thread] */
  mra_status (*render)(const mra_domain* self, const mra_render_request* request);
} mra_render_png_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_RENDER_PNG_H */
