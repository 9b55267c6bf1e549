#pragma once
// Pictures of one step, after the paper's Figure 2: the scene (blocked zones,
// active and verified targets, UAVs with their coverage), the target mass m_T
// and the undetermined mass m_U of the ground station's map.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/env.hpp"

namespace swarm::cli {

// Creates the folder pictures go into (and its parents); throws
// std::runtime_error naming it when it cannot.
void make_directory(const std::string& dir);

// Writes a PNG; throws std::runtime_error when it cannot be written.
void render_step(const sim::Env& env, const std::string& path);

// The same picture in memory: rows top to bottom, three bytes (R, G, B) a pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};
RgbImage render_step_rgb(const sim::Env& env);

// The paper's Figure 2 composed: rows scene / m_T / m_U, a column per chosen
// step, the zones, UAVs and targets marked on the belief rows too. Columns
// are drawn as the episode reaches their steps; finish() draws the episode's
// last step into the columns of steps it never reached, marked so.
class FigureSheet {
 public:
  // `bayes`: the map holds a target probability p (its row says so) and no m_U.
  FigureSheet(std::vector<int> steps, std::string title, bool bayes = false);
  ~FigureSheet();
  FigureSheet(const FigureSheet&) = delete;
  FigureSheet& operator=(const FigureSheet&) = delete;

  // Draws the env's step into its column if it is one of the chosen steps.
  void observe(const sim::Env& env);
  // The episode is over and `env` holds its last step.
  void finish(const sim::Env& env);
  // Writes the PNG; throws std::runtime_error when it cannot.
  void write(const std::string& path);

 private:
  struct Canvas;
  void draw_column(std::size_t column, const sim::Env& env, const std::string& note);

  std::vector<int> steps_;
  std::vector<bool> drawn_;
  std::string title_;
  std::unique_ptr<Canvas> canvas_;
};

}  // namespace swarm::cli
