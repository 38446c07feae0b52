// The SDK's side of mra.render_png/1 (abi/ext/render_png.h). A class T offers it by having
//   void render_png(const mra_render_request& request) const;
#pragma once

#include <mra/abi/ext/render_png.h>

#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

namespace mra::sdk {

// A request's continuous path (the appended path_points), or none: a lattice path, or a request
// from a host older than those fields.
struct RenderPoints {
  const double* points = nullptr;
  uint32_t count = 0;
  uint32_t dimension = 0;
};
inline RenderPoints render_points(const mra_render_request& request) {
  if (request.struct_size < offsetof(mra_render_request, point_dimension) + sizeof(uint32_t) ||
      !request.path_points || request.point_count == 0 || request.point_dimension == 0)
    return {};
  return {request.path_points, request.point_count, request.point_dimension};
}

// The planner's label (ABI 3.2), or nullptr: a request from an older host, or a host without
// one. A picture then names the planner after its file (LABEL-problemN.png, LABEL file-safe).
inline const char* render_label(const mra_render_request& request) {
  if (request.struct_size < offsetof(mra_render_request, label) + sizeof(const char*) ||
      !request.label || !*request.label)
    return nullptr;
  return request.label;
}

// The size of the request before the appended fields: what a plugin may require of any host.
constexpr uint32_t kRenderRequestBaseSize = offsetof(mra_render_request, path_points);

}  // namespace mra::sdk

namespace mra::sdk::ext {

template <class T, class = void>
struct has_render_png : std::false_type {};
template <class T>
struct has_render_png<T, std::void_t<decltype(std::declval<const T&>().render_png(
                             std::declval<const mra_render_request&>()))>> : std::true_type {};

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct RenderPngBinding {
  static const void* find(const char* id) {
    if constexpr (has_render_png<T>::value) {
      static const mra_render_png_extension table = {sizeof(mra_render_png_extension), &render};
      if (std::strcmp(id, MRA_EXTENSION_RENDER_PNG) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status render(const mra_domain* self, const mra_render_request* request) {
    return Access::call(self, request != nullptr, "render", [&](const T& d) {
      if constexpr (has_render_png<T>::value) d.render_png(*request);
    });
  }
};

}  // namespace mra::sdk::ext
