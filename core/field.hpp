#pragma once
// Blocked fields from files (zones.map, zones.terrain; docs/model.md §1):
// a map of blocked cells drawn by hand, or the radio shadow of a heightmap
// on the line of sight from the ground station. Read once, when a scenario
// is loaded; the cells go to every process of a run inline (zones.field), so
// that no other host needs the file.
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::core {

// A grid's values read from a file, row by row from the top (y = 0, north),
// each row from the west (x = 0): a PGM image (P2 or P5, any maxval) or a
// CSV / whitespace table of numbers. `size` × `size` values, or a
// ScenarioError naming the file, what was wrong and what is allowed. PGM
// values come as grey levels 0 .. maxval, with maxval.
struct FieldFile {
  std::vector<double> values;
  double maxval = 0;  // PGM: its maxval; a table: 0
  bool image = false;
};
FieldFile read_field_file(const std::string& path, int size, const std::string& key);
// The same on a file's bytes (`path` only names it in errors).
FieldFile parse_field_file(const std::string& bytes, int size, const std::string& path, const std::string& key);

// zones.map: blocked where a table says 1 (0: open; nothing else allowed) or
// where an image is dark (a grey level below half its maxval).
std::vector<std::uint8_t> blocked_from_map(const FieldFile& file, int size, const std::string& path);

// zones.terrain: heights in metres (an image's grey levels times `scale`).
std::vector<double> heights_from_terrain(const FieldFile& file, double scale);

// Where the terrain hides a UAV from the station: a cell is blocked when the
// straight line from the antenna's top (`antenna` metres above the ground
// under the station, at cell coordinates (station_x, station_y), inside the
// grid or not) to a UAV `altitude` metres above the cell's ground passes
// below the ground somewhere between them. The line is sampled every quarter
// cell; the ground at a point is its cell's height (the cell that contains it,
// or the nearest edge cell outside the grid). Cells are flat-topped blocks,
// which is what a city's buildings are and a valley's slopes nearly are.
std::vector<std::uint8_t> terrain_shadow(const std::vector<double>& heights, int size, double station_x,
                                         double station_y, double antenna, double altitude);

// The inline form of a field: "SIZExSIZE:" then one hex digit for every four
// cells in flat order (a cell's bit is 8 >> (index % 4)), and back.
std::string encode_field(const std::vector<std::uint8_t>& blocked, int size);
std::vector<std::uint8_t> decode_field(const std::string& text, int size, const std::string& where);

}  // namespace swarm::core
