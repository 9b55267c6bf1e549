#include "cli/render.hpp"

#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace swarm::cli {

namespace {

struct Rgb {
  double r, g, b;
};

// Viridis, sampled at five points and interpolated linearly.
Rgb viridis(double v) {
  static const Rgb kStops[] = {{0.267, 0.005, 0.329}, {0.231, 0.322, 0.545}, {0.129, 0.569, 0.549},
                               {0.369, 0.788, 0.384}, {0.992, 0.906, 0.145}};
  v = std::clamp(v, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(v));
  const double f = v - i;
  const Rgb a = kStops[i], b = kStops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

constexpr double kPanel = 420;   // side of a map panel, pixels
constexpr double kMargin = 40;
constexpr double kTitle = 56;
constexpr double kBar = 18;      // colour bar width
constexpr double kLegend = 120;  // room under the panels

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

void set(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void frame(cairo_t* cr, double x, double y) {
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x, y, kPanel, kPanel);
  cairo_stroke(cr);
}

// Limits drawing to a panel; cells are filled without antialiasing so that
// neighbouring cells meet without seams.
void clip_to_panel(cairo_t* cr, double x0, double y0) {
  cairo_save(cr);
  cairo_rectangle(cr, x0, y0, kPanel, kPanel);
  cairo_clip(cr);
}

// Moving targets' tracks so far (docs/model.md §1): a line through every cell
// each target has held since reset, under the marks of where they are now.
void draw_tracks(cairo_t* cr, const sim::Env& env, double x0, double y0, double cell) {
  const auto& sim = env.simulator();
  if (sim.target_moves().empty()) return;
  const auto& grid = env.world().grid;
  std::vector<core::Cell> at;
  for (const int start : sim.target_starts()) at.push_back(grid.cell(start));
  cairo_set_source_rgba(cr, 0.85, 0.1, 0.1, 0.45);
  cairo_set_line_width(cr, std::max(1.0, cell * 0.18));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const auto& move : sim.target_moves()) {
    const auto to = grid.cell(move.cell);
    auto& from = at[static_cast<std::size_t>(move.target)];
    cairo_move_to(cr, x0 + (from.x + 0.5) * cell, y0 + (from.y + 0.5) * cell);
    cairo_line_to(cr, x0 + (to.x + 0.5) * cell, y0 + (to.y + 0.5) * cell);
    from = to;
  }
  cairo_stroke(cr);
}

// Each UAV as a triangle: blue with a link, orange without; outlined.
void draw_uavs(cairo_t* cr, const sim::Env& env, double x0, double y0, double mark, Rgb outline, double width) {
  const double cell = kPanel / env.world().grid.size();
  for (int k = 0; k < env.uav_count(); ++k) {
    const auto p = env.position(k);
    const double cx = x0 + (p.x + 0.5) * cell, cy = y0 + (p.y + 0.5) * cell, s = mark * 1.6;
    cairo_move_to(cr, cx, cy - s);
    cairo_line_to(cr, cx + s, cy + s);
    cairo_line_to(cr, cx - s, cy + s);
    cairo_close_path(cr);
    if (env.linked(k)) cairo_set_source_rgb(cr, 0.1, 0.25, 0.8);
    else cairo_set_source_rgb(cr, 0.95, 0.55, 0.0);
    cairo_fill_preserve(cr);
    set(cr, outline);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
  }
}

void draw_scene(cairo_t* cr, const sim::Env& env, double x0, double y0) {
  clip_to_panel(cr, x0, y0);
  const auto& world = env.world();
  const int size = world.grid.size();
  const double cell = kPanel / size;
  cairo_set_source_rgb(cr, 0.96, 0.96, 0.93);
  cairo_rectangle(cr, x0, y0, kPanel, kPanel);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.62, 0.62, 0.66);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int i = 0; i < world.grid.cells(); ++i)
    if (world.blocked[i]) {
      const auto c = world.grid.cell(i);
      cairo_rectangle(cr, x0 + c.x * cell, y0 + c.y * cell, cell, cell);
    }
  cairo_fill(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  // Coverage zones as diamonds.
  const int r = env.scenario().sensor.radius;
  for (int k = 0; k < env.uav_count(); ++k) {
    const auto p = env.position(k);
    const double cx = x0 + (p.x + 0.5) * cell, cy = y0 + (p.y + 0.5) * cell, reach = (r + 0.5) * cell;
    cairo_move_to(cr, cx, cy - reach);
    cairo_line_to(cr, cx + reach, cy);
    cairo_line_to(cr, cx, cy + reach);
    cairo_line_to(cr, cx - reach, cy);
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 0.15, 0.35, 0.85, 0.12);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.15, 0.35, 0.85, 0.6);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  draw_tracks(cr, env, x0, y0, cell);
  const double mark = std::max(3.0, cell * 0.45);
  for (std::size_t h = 0; h < world.target_cells.size(); ++h) {
    const auto c = world.grid.cell(world.target_cells[h]);
    const double cx = x0 + (c.x + 0.5) * cell, cy = y0 + (c.y + 0.5) * cell;
    cairo_arc(cr, cx, cy, mark, 0, 2 * M_PI);
    if (world.target_active[h]) cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    else cairo_set_source_rgb(cr, 0.1, 0.65, 0.2);
    cairo_fill(cr);
  }
  draw_uavs(cr, env, x0, y0, mark, {0, 0, 0}, 0.8);
  cairo_restore(cr);
  frame(cr, x0, y0);
}

// The zones' outline, the targets and the UAVs over a belief map, so that the
// map reads against the scene.
void draw_marks(cairo_t* cr, const sim::Env& env, double x0, double y0) {
  const auto& world = env.world();
  const int size = world.grid.size();
  const double cell = kPanel / size;
  clip_to_panel(cr, x0, y0);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_set_line_width(cr, 1.2);
  const auto blocked = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < size && y < size && world.blocked[world.grid.flat({x, y})];
  };
  for (int i = 0; i < world.grid.cells(); ++i) {
    if (!world.blocked[i]) continue;
    const auto c = world.grid.cell(i);
    const double x = x0 + c.x * cell, y = y0 + c.y * cell;
    if (!blocked(c.x, c.y - 1)) cairo_move_to(cr, x, y), cairo_line_to(cr, x + cell, y);
    if (!blocked(c.x, c.y + 1)) cairo_move_to(cr, x, y + cell), cairo_line_to(cr, x + cell, y + cell);
    if (!blocked(c.x - 1, c.y)) cairo_move_to(cr, x, y), cairo_line_to(cr, x, y + cell);
    if (!blocked(c.x + 1, c.y)) cairo_move_to(cr, x + cell, y), cairo_line_to(cr, x + cell, y + cell);
  }
  cairo_stroke(cr);
  const double mark = std::max(2.5, cell * 0.4);
  for (std::size_t h = 0; h < world.target_cells.size(); ++h) {
    const auto c = world.grid.cell(world.target_cells[h]);
    cairo_arc(cr, x0 + (c.x + 0.5) * cell, y0 + (c.y + 0.5) * cell, mark, 0, 2 * M_PI);
    if (world.target_active[h]) cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    else cairo_set_source_rgb(cr, 0.1, 0.65, 0.2);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  }
  draw_uavs(cr, env, x0, y0, mark, {1, 1, 1}, 1.0);
  cairo_restore(cr);
}

void draw_heatmap(cairo_t* cr, const sim::Env& env, double x0, double y0, bool target_mass) {
  const auto& belief = env.belief();
  const int size = env.world().grid.size();
  const double cell = kPanel / size;
  clip_to_panel(cr, x0, y0);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int i = 0; i < belief.cells(); ++i) {
    const auto m = belief.at(i);
    set(cr, viridis(target_mass ? m.t : m.u));
    cairo_rectangle(cr, x0 + (i % size) * cell, y0 + (i / size) * cell, cell + 0.5, cell + 0.5);
    cairo_fill(cr);
  }
  cairo_restore(cr);
  draw_marks(cr, env, x0, y0);
  frame(cr, x0, y0);
}

// A vertical colour bar for the belief maps, with ticks 0 … 1.
void colour_bar(cairo_t* cr, double bx, double y0) {
  for (int j = 0; j < 200; ++j) {
    set(cr, viridis(1.0 - j / 199.0));
    cairo_rectangle(cr, bx, y0 + j * kPanel / 200.0, kBar, kPanel / 200.0 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (int tick = 0; tick <= 4; ++tick) {
    const double v = tick / 4.0, y = y0 + (1.0 - v) * kPanel;
    cairo_move_to(cr, bx + kBar, y);
    cairo_line_to(cr, bx + kBar + 4, y);
    cairo_stroke(cr);
    char label[8];
    std::snprintf(label, sizeof label, "%.2f", v);
    text(cr, bx + kBar + 6, y + 4, label, 11);
  }
}

void legend_item(cairo_t* cr, double x, double y, Rgb colour, const std::string& label, int shape) {
  set(cr, colour);
  if (shape == 0) cairo_rectangle(cr, x, y - 10, 14, 14);
  if (shape == 1) cairo_arc(cr, x + 7, y - 3, 6, 0, 2 * M_PI);
  if (shape == 3) cairo_rectangle(cr, x, y - 5, 14, 3);  // a line: a target's track
  if (shape == 2) {
    cairo_move_to(cr, x + 7, y - 11);
    cairo_line_to(cr, x + 14, y + 3);
    cairo_line_to(cr, x, y + 3);
    cairo_close_path(cr);
  }
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, x + 22, y + 2, label, 13);
}

// `tracks`: the targets move, and the scene draws their tracks.
void legend(cairo_t* cr, double x, double ly, bool tracks = false) {
  if (tracks) legend_item(cr, x + 440, ly, {0.92, 0.55, 0.55}, "target track", 3);
  legend_item(cr, x, ly, {0.62, 0.62, 0.66}, "signal-blocked zone", 0);
  legend_item(cr, x, ly + 24, {0.85, 0.1, 0.1}, "active target", 1);
  legend_item(cr, x, ly + 48, {0.1, 0.65, 0.2}, "verified target", 1);
  legend_item(cr, x + 220, ly, {0.1, 0.25, 0.8}, "UAV with link", 2);
  legend_item(cr, x + 220, ly + 24, {0.95, 0.55, 0.0}, "UAV without link", 2);
  legend_item(cr, x + 220, ly + 48, {0.55, 0.65, 0.92}, "sensor coverage", 0);
}

void write_png(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write image '" + path + "': " + cairo_status_to_string(status));
}

}  // namespace

void make_directory(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create directory '" + dir + "': " + error.message());
}

namespace {

// Draws one step's picture (render_step's) onto a new image surface.
Surface draw_step(const sim::Env& env) {
  const double panel_stride = kPanel + kMargin + kBar + 40;
  const int width = static_cast<int>(kMargin + 3 * panel_stride);
  const int height = static_cast<int>(kTitle + kPanel + kLegend);
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
  Context context(cairo_create(surface.get()), cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  const auto& m = env.metrics();
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, kMargin, 24,
       "t = " + std::to_string(env.time()) + "    verified " + std::to_string(m.verified) + "/" +
           std::to_string(env.scenario().mission) + " (of " + std::to_string(env.scenario().target_count) +
           " targets)    return " + std::to_string(static_cast<long long>(std::lround(m.episode_return))),
       16, true);
  const double y0 = kTitle;
  const char* titles[] = {"Scene", "Target mass m_T (ground station)", "Undetermined mass m_U (ground station)"};
  for (int p = 0; p < 3; ++p) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, kMargin + p * panel_stride, y0 - 8, titles[p], 14);
  }
  draw_scene(cr, env, kMargin, y0);
  draw_heatmap(cr, env, kMargin + panel_stride, y0, true);
  colour_bar(cr, kMargin + panel_stride + kPanel + 10, y0);
  draw_heatmap(cr, env, kMargin + 2 * panel_stride, y0, false);
  colour_bar(cr, kMargin + 2 * panel_stride + kPanel + 10, y0);
  legend(cr, kMargin, y0 + kPanel + 30, env.scenario().target_motion.moves());
  cairo_surface_flush(surface.get());
  return surface;
}

}  // namespace

void render_step(const sim::Env& env, const std::string& path) { write_png(draw_step(env).get(), path); }

RgbImage render_step_rgb(const sim::Env& env) {
  const Surface surface = draw_step(env);
  RgbImage image;
  image.width = cairo_image_surface_get_width(surface.get());
  image.height = cairo_image_surface_get_height(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  std::uint8_t* out = image.rgb.data();
  // CAIRO_FORMAT_RGB24: one native-endian 32-bit word a pixel, its top byte unused.
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t pixel = row[x];
      *out++ = static_cast<std::uint8_t>(pixel >> 16);
      *out++ = static_cast<std::uint8_t>(pixel >> 8);
      *out++ = static_cast<std::uint8_t>(pixel);
    }
  }
  return image;
}

namespace {
constexpr double kRowLabel = 40;  // room left of the rows for their names
constexpr double kGap = 16;
}  // namespace

struct FigureSheet::Canvas {
  Surface surface{nullptr, cairo_surface_destroy};
  Context context{nullptr, cairo_destroy};
};

FigureSheet::FigureSheet(std::vector<int> steps, std::string title, bool bayes)
    : steps_(std::move(steps)), drawn_(steps_.size(), false), title_(std::move(title)), canvas_(std::make_unique<Canvas>()) {
  const double columns = static_cast<double>(steps_.size());
  const int width = static_cast<int>(kMargin + kRowLabel + columns * (kPanel + kGap) + kBar + 50);
  const int height = static_cast<int>(kTitle + 30 + 3 * (kPanel + kGap) + kLegend);
  canvas_->surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  canvas_->context.reset(cairo_create(canvas_->surface.get()));
  cairo_t* cr = canvas_->context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, kMargin, 26, title_, 16, true);
  const char* rows[] = {"scene", bayes ? "p (ground station)" : "m_T (ground station)",
                        bayes ? "m_U: none (Bayes map)" : "m_U (ground station)"};
  for (int r = 0; r < 3; ++r) {
    cairo_save(cr);
    cairo_translate(cr, kMargin + 14, kTitle + 30 + r * (kPanel + kGap) + kPanel / 2 + 60);
    cairo_rotate(cr, -M_PI / 2);
    text(cr, 0, 0, rows[r], 15, true);
    cairo_restore(cr);
  }
  const double bx = kMargin + kRowLabel + columns * (kPanel + kGap);
  colour_bar(cr, bx, kTitle + 30 + (kPanel + kGap));
  colour_bar(cr, bx, kTitle + 30 + 2 * (kPanel + kGap));
  for (std::size_t c = 0; c < steps_.size(); ++c) {
    const double x0 = kMargin + kRowLabel + static_cast<double>(c) * (kPanel + kGap);
    text(cr, x0 + kPanel / 2 - 30, kTitle + 20, "t = " + std::to_string(steps_[c]), 15, true);
  }
  legend(cr, kMargin + kRowLabel, kTitle + 30 + 3 * (kPanel + kGap) + 24);
}

FigureSheet::~FigureSheet() = default;

void FigureSheet::observe(const sim::Env& env) {
  for (std::size_t c = 0; c < steps_.size(); ++c)
    if (steps_[c] == env.time() && !drawn_[c]) draw_column(c, env, "");
}

void FigureSheet::finish(const sim::Env& env) {
  for (std::size_t c = 0; c < steps_.size(); ++c)
    if (!drawn_[c]) draw_column(c, env, "the episode's last step");
}

void FigureSheet::draw_column(std::size_t c, const sim::Env& env, const std::string& note) {
  cairo_t* cr = canvas_->context.get();
  const double x0 = kMargin + kRowLabel + static_cast<double>(c) * (kPanel + kGap), y0 = kTitle + 30;
  draw_scene(cr, env, x0, y0);
  draw_heatmap(cr, env, x0, y0 + (kPanel + kGap), true);
  draw_heatmap(cr, env, x0, y0 + 2 * (kPanel + kGap), false);
  if (!note.empty()) {  // the header says which step the column shows
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, x0, kTitle, kPanel, 28);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x0 + kPanel / 2 - 110, kTitle + 20,
         "t = " + std::to_string(steps_[c]) + ": ended at t = " + std::to_string(env.time()), 15, true);
  }
  const auto& m = env.metrics();
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  text(cr, x0, y0 + 3 * (kPanel + kGap) - 4,
       "verified " + std::to_string(m.verified) + "/" + std::to_string(env.scenario().mission) + ", return " +
           std::to_string(static_cast<long long>(std::lround(m.episode_return))) + (note.empty() ? "" : "  (" + note + ")"),
       12);
  drawn_[c] = true;
}

void FigureSheet::write(const std::string& path) { write_png(canvas_->surface.get(), path); }

}  // namespace swarm::cli
