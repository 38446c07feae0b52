// Pictures of a pr2arm search (mra.render_png/1) with cairo: two orthographic views side by side,
// top (x right, y up) and side (x right, z up), of the scene's shapes, the robot's static body
// (base, torso, head, the other arm) in grey, the expanded states' tip positions in their queue's
// colour, the arm (its link origins) at a few waypoints from blue (start) to red (goal), the
// end-effector's trace along the path, the goal position and a scale bar; below them the strip
// of grid pictures too (picture/legend.hpp): the title, and a legend of those colours.
#include "arm_domain.hpp"

#include <mra/sdk/ext/render_png.hpp>
#include <picture/legend.hpp>
#include <picture/png_file.hpp>
#include <picture/title.hpp>

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

namespace mra::arm {
namespace {

struct View {
  int axis_x = 0, axis_y = 1;  // world axes drawn right and up
  double left = 0, top = 0, scale = 1, lo_x = 0, lo_y = 0, height = 0;
  Eigen::Vector2d to_px(const Eigen::Vector3d& p) const {
    return {left + (p[axis_x] - lo_x) * scale, top + height - (p[axis_y] - lo_y) * scale};
  }
};

// The convex hull (Andrew's monotone chain) of projected points: a convex body's outline.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Points on the surface whose hull is the shape's outline in any parallel projection.
std::vector<Eigen::Vector3d> outline_points(const Shape& shape) {
  std::vector<Eigen::Vector3d> pts;
  if (shape.kind == Shape::Kind::sphere) {
    for (int i = 0; i < 24; ++i)
      for (int a = 0; a < 3; ++a) {
        const double t = 2 * kPi * i / 24;
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[a] = std::cos(t) * shape.radius;
        d[(a + 1) % 3] = std::sin(t) * shape.radius;
        pts.push_back(shape.pose.translation() + d);
      }
  } else if (shape.kind == Shape::Kind::cylinder) {
    for (int i = 0; i < 32; ++i) {
      const double t = 2 * kPi * i / 32;
      for (double z : {-shape.length / 2, shape.length / 2})
        pts.push_back(shape.pose *
                      Eigen::Vector3d(shape.radius * std::cos(t), shape.radius * std::sin(t), z));
    }
  } else {
    for (int c = 0; c < 8; ++c)
      pts.push_back(shape.pose * Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * shape.size.x(),
                                                 (c & 2 ? 0.5 : -0.5) * shape.size.y(),
                                                 (c & 4 ? 0.5 : -0.5) * shape.size.z()));
  }
  return pts;
}

// The outline of a set of projected points, each grown by `radius` pixels (a sphere's disc).
std::vector<Eigen::Vector2d> grown_hull(const std::vector<Eigen::Vector2d>& pts, double radius) {
  if (radius <= 0) return hull(pts);
  std::vector<Eigen::Vector2d> grown;
  for (const Eigen::Vector2d& p : pts)
    for (int i = 0; i < 16; ++i) {
      const double t = 2 * kPi * i / 16;
      grown.push_back(p + radius * Eigen::Vector2d(std::cos(t), std::sin(t)));
    }
  return hull(grown);
}

void fill_outline(cairo_t* cr, const std::vector<Eigen::Vector2d>& outline) {
  if (outline.empty()) return;
  cairo_move_to(cr, outline[0].x(), outline[0].y());
  for (const Eigen::Vector2d& p : outline) cairo_line_to(cr, p.x(), p.y());
  cairo_close_path(cr);
}

// The longest of 1, 2 and 5 times a power of ten metres that fits in `most` metres.
double scale_bar_length(double most) {
  const double decade = std::pow(10.0, std::floor(std::log10(most)));
  for (const double step : {5.0, 2.0, 1.0})
    if (step * decade <= most) return step * decade;
  return decade;
}

using mra::picture::Colour;

constexpr std::array<Colour, 6> kQueueColours{{{0.10, 0.10, 0.10},
                                               {0.00, 0.60, 0.30},
                                               {0.90, 0.55, 0.00},
                                               {0.55, 0.20, 0.75},
                                               {0.00, 0.55, 0.80},
                                               {0.80, 0.20, 0.40}}};
// The arm along the path runs from kStartPose to kGoalPose.
constexpr Colour kStartPose{0, 0.2, 1}, kGoalPose{1, 0.2, 0};
constexpr Colour kTrace{0.1, 0.6, 0.1}, kGoalPosition{0.85, 0, 0};

void queue_colour(cairo_t* cr, uint32_t queue, double alpha) {
  const Colour& c = kQueueColours[queue % kQueueColours.size()];
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// What the marks mean: the queues the search had (as many as there are colours), then the arm
// at the start and at the goal, the tip's path and the goal position.
std::vector<mra::picture::LegendEntry> legend(uint32_t queue_count) {
  std::vector<mra::picture::LegendEntry> entries;
  const uint32_t queues =
      std::max<uint32_t>(1, std::min<uint32_t>(queue_count, kQueueColours.size()));
  for (uint32_t q = 0; q < queues; ++q)
    entries.push_back({kQueueColours[q], mra::picture::queue_name(q, queues) + " (tip)"});
  entries.push_back({kStartPose, "arm at start", mra::picture::Mark::kLine});
  entries.push_back({kGoalPose, "arm at goal", mra::picture::Mark::kLine});
  entries.push_back({kTrace, "tip path", mra::picture::Mark::kLine});
  entries.push_back({kGoalPosition, "goal position", mra::picture::Mark::kCross});
  return entries;
}

}  // namespace

void ArmDomain::render_png(const mra_render_request& request) const {
  if (request.struct_size < mra::sdk::kRenderRequestBaseSize)
    throw mra::sdk::Error("render: request struct_size " + std::to_string(request.struct_size) +
                          " is too small");
  if (!request.path) throw mra::sdk::Error("render: no file name");
  const std::size_t n = lattice_.dof();
  // The path in radians: the lattice states, or a continuous planner's points (joint angles).
  const mra::sdk::RenderPoints points = mra::sdk::render_points(request);
  std::vector<double> path_q;
  uint32_t path_count = 0;
  if (points.count > 0 && points.dimension == n) {
    path_q.assign(points.points, points.points + std::size_t{points.count} * n);
    path_count = points.count;
  } else if (request.path_count > 0 && request.path_states) {
    path_q.resize(std::size_t{request.path_count} * n);
    for (uint32_t i = 0; i < request.path_count; ++i)
      lattice_.to_radians(request.path_states + i * n, path_q.data() + i * n);
    path_count = request.path_count;
  }
  const int side = settings_.picture_size, margin = 24, label = 22;
  const VoxelGrid& grid = workspace_->grid();
  const Eigen::Vector3d lo = grid.origin(),
                        hi = lo +
                             grid.voxel_size() * Eigen::Vector3d(grid.nx(), grid.ny(), grid.nz());
  std::array<View, 2> views;
  for (int v = 0; v < 2; ++v) {
    View& view = views[v];
    view.axis_x = 0;
    view.axis_y = v == 0 ? 1 : 2;
    const double w = hi[view.axis_x] - lo[view.axis_x], h = hi[view.axis_y] - lo[view.axis_y];
    view.scale = side / std::max(w, h);
    view.lo_x = lo[view.axis_x];
    view.lo_y = lo[view.axis_y];
    view.left = margin + v * (side + margin);
    view.top = margin + label;
    view.height = h * view.scale;
  }
  const int width = 2 * side + 3 * margin;
  const int views_height =
      static_cast<int>(std::max(views[0].height, views[1].height)) + 2 * margin + label;
  const std::string title = mra::picture::title(request);
  const mra::picture::Strip strip(title, legend(request.queue_count), width);
  const int height = views_height + static_cast<int>(std::ceil(strip.height()));
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()),
                                                             &cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // What the views share: the tips of the expanded states, and along the path the arm and the
  // tip's trace (each straight joint segment sampled, so a 27 degree step draws as an arc).
  std::vector<double> q(n);
  std::vector<Eigen::Vector3d> expanded_tips;
  for (uint32_t i = 0; i < request.expanded_count; ++i) {
    lattice_.to_radians(request.expanded_states + i * n, q.data());
    expanded_tips.push_back(arm_->tip_pose(q.data()).translation());
  }
  std::vector<Eigen::Vector3d> trace;
  for (uint32_t i = 0; i < path_count; ++i) {
    const double* a = path_q.data() + i * n;
    const double* b = i + 1 < path_count ? a + n : a;
    const int samples = i + 1 < path_count ? 8 : 1;
    for (int k = 0; k < samples; ++k) {
      // The short way round a wrapping joint, as the motion check moves.
      interpolate_joints(arm_->joints(), a, b, static_cast<double>(k) / samples, q.data());
      trace.push_back(arm_->tip_pose(q.data()).translation());
    }
  }
  std::vector<std::vector<Eigen::Vector3d>> arms;
  const uint32_t poses = std::min<uint32_t>(path_count, 5);
  for (uint32_t k = 0; k < poses; ++k) {
    const uint32_t i = poses == 1 ? 0 : k * (path_count - 1) / (poses - 1);
    std::copy(path_q.begin() + i * n, path_q.begin() + (i + 1) * n, q.begin());
    std::vector<Eigen::Vector3d> origins;
    arm_->link_origins(q.data(), origins);
    origins.push_back(arm_->tip_pose(q.data()).translation());
    arms.push_back(std::move(origins));
  }

  const std::vector<CollisionChecker::Outline> body = checker_->body_outlines();

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  for (int v = 0; v < 2; ++v) {
    const View& view = views[v];
    cairo_save(cr);
    cairo_rectangle(cr, view.left, view.top, side, view.height);
    cairo_clip_preserve(cr);
    cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    for (const Shape& input : scene_.shapes) {
      std::vector<Eigen::Vector2d> pts;
      for (const Eigen::Vector3d& p : outline_points(as_primitive(input)))
        pts.push_back(view.to_px(p));
      const std::vector<Eigen::Vector2d> outline = hull(pts);
      if (outline.empty()) continue;
      fill_outline(cr, outline);
      cairo_set_source_rgba(cr, 0.45, 0.35, 0.25, 0.35);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.35, 0.25, 0.15, 0.9);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
    }
    // Element by element, so the body's concave parts (the other arm's bend) stay open.
    cairo_set_source_rgba(cr, 0.45, 0.45, 0.5, 0.45);
    for (const CollisionChecker::Outline& element : body) {
      std::vector<Eigen::Vector2d> pts;
      for (const Eigen::Vector3d& p : element.points) pts.push_back(view.to_px(p));
      fill_outline(cr, grown_hull(pts, element.radius * view.scale));
      cairo_fill(cr);
    }
    for (uint32_t i = 0; i < expanded_tips.size(); ++i) {
      const Eigen::Vector2d p = view.to_px(expanded_tips[i]);
      queue_colour(cr, request.expanded_queue ? request.expanded_queue[i] : 0, 0.35);
      cairo_rectangle(cr, p.x() - 1, p.y() - 1, 2, 2);
      cairo_fill(cr);
    }
    for (std::size_t k = 0; k < arms.size(); ++k) {
      const double t = arms.size() == 1 ? 0.0 : static_cast<double>(k) / (arms.size() - 1);
      cairo_set_source_rgba(cr, kStartPose.r + t * (kGoalPose.r - kStartPose.r), kStartPose.g,
                            kStartPose.b + t * (kGoalPose.b - kStartPose.b), 0.85);
      cairo_set_line_width(cr, 3);
      for (std::size_t i = 0; i < arms[k].size(); ++i) {
        const Eigen::Vector2d p = view.to_px(arms[k][i]);
        i ? cairo_line_to(cr, p.x(), p.y()) : cairo_move_to(cr, p.x(), p.y());
      }
      cairo_stroke(cr);
      for (const Eigen::Vector3d& joint : arms[k]) {
        const Eigen::Vector2d p = view.to_px(joint);
        cairo_arc(cr, p.x(), p.y(), 3, 0, 2 * kPi);
        cairo_fill(cr);
      }
    }
    if (!trace.empty()) {
      cairo_set_source_rgb(cr, kTrace.r, kTrace.g, kTrace.b);
      cairo_set_line_width(cr, 2);
      for (std::size_t i = 0; i < trace.size(); ++i) {
        const Eigen::Vector2d p = view.to_px(trace[i]);
        i ? cairo_line_to(cr, p.x(), p.y()) : cairo_move_to(cr, p.x(), p.y());
      }
      cairo_stroke(cr);
    }
    if (has_goal_) {
      const Eigen::Vector2d g = view.to_px(goal_.pose.translation());
      cairo_set_source_rgb(cr, kGoalPosition.r, kGoalPosition.g, kGoalPosition.b);
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, g.x() - 7, g.y() - 7);
      cairo_line_to(cr, g.x() + 7, g.y() + 7);
      cairo_move_to(cr, g.x() + 7, g.y() - 7);
      cairo_line_to(cr, g.x() - 7, g.y() + 7);
      cairo_stroke(cr);
    }
    // A scale bar in the lower left corner, at most a quarter of the view wide.
    const double bar = scale_bar_length(0.25 * side / view.scale);
    const double bar_x = view.left + 12, bar_y = view.top + view.height - 12;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, bar_x, bar_y - 4);
    cairo_line_to(cr, bar_x, bar_y);
    cairo_line_to(cr, bar_x + bar * view.scale, bar_y);
    cairo_line_to(cr, bar_x + bar * view.scale, bar_y - 4);
    cairo_stroke(cr);
    char bar_text[32];
    std::snprintf(bar_text, sizeof bar_text, "%g m", bar);
    cairo_move_to(cr, bar_x + 4, bar_y - 6);
    cairo_show_text(cr, bar_text);
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, view.left, margin + 14);
    const std::string title =
        scene_.name + (v == 0 ? ": top view (x right, y up)" : ": side view (x right, z up)");
    cairo_show_text(cr, title.c_str());
  }
  strip.draw(cr, views_height);
  cairo_surface_flush(surface.get());
  const std::string failed = mra::picture::write_png(surface.get(), request.path, title);
  if (!failed.empty())
    throw mra::sdk::Error(std::string("render: cannot write '") + request.path + "': " + failed,
                          nullptr, MRA_ERROR_IO);
}

}  // namespace mra::arm
