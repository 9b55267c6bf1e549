// Blocked fields from files (zones.map, zones.terrain; docs/model.md §1).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>

#include "core/field.hpp"
#include "core/scenario.hpp"
#include "sim/world.hpp"

using swarm::core::ScenarioError;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A folder of its own for each test, removed after it.
struct Folder {
  fs::path path;
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("swarm_fields_" + name + "_" + std::to_string(getpid()))) {
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return (path / name).string();
  }
};

std::string error_of(const std::string& path, int size, const std::string& key = "zones.map") {
  try {
    swarm::core::read_field_file(path, size, key);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

// A 5 x 5 flat field (0 m) with a wall 10 m high on column x = 2.
std::vector<double> wall() {
  std::vector<double> heights(25, 0.0);
  for (int y = 0; y < 5; ++y) heights[static_cast<std::size_t>(y * 5 + 2)] = 10.0;
  return heights;
}

std::vector<int> blocked_columns(const std::vector<std::uint8_t>& blocked) {
  std::vector<int> count(5, 0);
  for (int cell = 0; cell < 25; ++cell) count[static_cast<std::size_t>(cell % 5)] += blocked[static_cast<std::size_t>(cell)];
  return count;
}

int count(const std::vector<std::uint8_t>& cells) { return std::accumulate(cells.begin(), cells.end(), 0); }

}  // namespace

TEST_CASE("A wall hides what is behind it from a low antenna", "[fields]") {
  // Station at (0, 2), its antenna 5 m up; UAVs 5 m above the ground. To a
  // cell of column 3 or 4 the line runs at 5 m over the wall's 10 m: blocked.
  // To the wall's own cells it climbs to 15 m and clears it where the line's
  // points lie in the wall's cells (x >= 1.5: at least 12.5 m); columns 0, 1
  // see the antenna over flat ground.
  const auto low = swarm::core::terrain_shadow(wall(), 5, 0, 2, 5, 5);
  CHECK(blocked_columns(low) == std::vector<int>{0, 0, 0, 5, 5});
  // From 20 m up the line to column 4 crosses the wall's cells (x in
  // [1.5, 2.5), 3/8 to 5/8 of the way) at 10.6 to 14.4 m: clear. To column 3
  // it comes down to 7.5 m by x = 2.5 (5/6 of the way): the cells just behind
  // the wall are in its shadow, those further away are not.
  const auto high = swarm::core::terrain_shadow(wall(), 5, 0, 2, 20, 5);
  CHECK(blocked_columns(high) == std::vector<int>{0, 0, 0, 5, 0});
  // Flying at 30 m every line clears a 10 m wall.
  CHECK(count(swarm::core::terrain_shadow(wall(), 5, 0, 2, 5, 30)) == 0);
  // The ground is level with the line, not above it: nothing is blocked.
  CHECK(count(swarm::core::terrain_shadow(std::vector<double>(25, 7.0), 5, -3, -3, 0, 0)) == 0);
}

TEST_CASE("A station outside the grid stands on the nearest edge cell's ground", "[fields]") {
  // Station 3 cells west of (0, 2): its ground is that of (0, 2), 0 m.
  const auto shadow = swarm::core::terrain_shadow(wall(), 5, -3, 2, 5, 5);
  CHECK(blocked_columns(shadow) == std::vector<int>{0, 0, 0, 5, 5});
  // Ground raised 40 m under the whole grid lifts the antenna with it: the
  // same shadow.
  std::vector<double> raised = wall();
  for (double& h : raised) h += 40.0;
  CHECK(swarm::core::terrain_shadow(raised, 5, -3, 2, 5, 5) == shadow);
}

TEST_CASE("Maps of blocked cells read from tables and PGM images", "[fields]") {
  Folder folder("maps");
  const std::string table = folder.write("map.csv", "0,1,0\n0 0 1\r\n\n1;0;0\n");
  const auto from_table =
      swarm::core::blocked_from_map(swarm::core::read_field_file(table, 3, "zones.map"), 3, table);
  CHECK(from_table == std::vector<std::uint8_t>{0, 1, 0, 0, 0, 1, 1, 0, 0});
  // Dark pixels (below half maxval) are blocked; a comment in the header.
  const std::string ascii = folder.write("map.pgm", "P2\n# drawn by hand\n3 3\n255\n0 255 128\n127 200 255\n255 255 0\n");
  const auto from_ascii =
      swarm::core::blocked_from_map(swarm::core::read_field_file(ascii, 3, "zones.map"), 3, ascii);
  CHECK(from_ascii == std::vector<std::uint8_t>{1, 0, 0, 1, 0, 0, 0, 0, 1});
  const std::string binary = folder.write("map_binary.pgm", std::string("P5 3 3 255\n") + std::string("\x00\xff\x80\x7f\xc8\xff\xff\xff\x00", 9));
  CHECK(swarm::core::blocked_from_map(swarm::core::read_field_file(binary, 3, "zones.map"), 3, binary) == from_ascii);
  // 16-bit pixels, most significant byte first.
  const std::string wide = folder.write("map16.pgm", std::string("P5 1 1 1000\n") + std::string("\x01\xf3", 2));
  CHECK(swarm::core::read_field_file(wide, 1, "zones.map").values == std::vector<double>{499});
}

TEST_CASE("A field file that does not fit is refused with what was wrong", "[fields][errors]") {
  Folder folder("bad");
  CHECK_THAT(error_of(folder.write("short.csv", "0,1\n1,0\n"), 3), Contains("line 1 has 2 values but grid.size is 3"));
  CHECK_THAT(error_of(folder.write("rows.csv", "0,1\n1,0\n0,0\n"), 2), Contains("3 rows but grid.size is 2"));
  CHECK_THAT(error_of(folder.write("word.csv", "0,x\n1,0\n"), 2), Contains("line 1: 'x' is not a finite number"));
  CHECK_THAT(error_of(folder.write("big.pgm", "P2 4 4 255\n"), 3),
             Contains("the image is 4x4 but grid.size is 3 (one pixel a cell)"));
  CHECK_THAT(error_of(folder.write("cut.pgm", "P2 2 2 255\n0 0 0\n"), 2), Contains("fewer than its 4 pixels"));
  CHECK_THAT(error_of(folder.write("cut5.pgm", "P5 2 2 255\n\x01\x02"), 2), Contains("ends before its 4 pixels"));
  CHECK_THAT(error_of(folder.write("colour.ppm", "P6 2 2 255\n"), 2), Contains("a P6 image (only grey PGM"));
  CHECK_THAT(error_of(folder.write("image.png", std::string("\x89PNG\r\n\x1a\n\0\0", 10)), 2),
             Contains("convert to PGM"));
  CHECK_THAT(error_of((folder.path / "absent.csv").string(), 2), Contains("absent.csv': cannot read it"));
  CHECK_THAT(error_of(folder.write("allowed.csv", "0\n"), 2),
             Contains("allowed: a PGM image (P2 or P5) or a table of numbers"));
  const std::string two = folder.write("two.csv", "0,2\n1,0\n");
  CHECK_THROWS_WITH(swarm::core::blocked_from_map(swarm::core::read_field_file(two, 2, "zones.map"), 2, two),
                    Contains("zones.map '" + two + "': 2 at row 1, column 2; allowed in a table: 1 (blocked) or 0"));
}

TEST_CASE("A field goes inline and back unchanged", "[fields]") {
  const std::vector<std::uint8_t> cells{1, 0, 0, 1, 1, 1, 0, 0, 1};
  const std::string text = swarm::core::encode_field(cells, 3);
  CHECK(text == "3x3:9c8");  // 1001 1100 1(000)
  CHECK(swarm::core::decode_field(text, 3, "x") == cells);
  CHECK_THROWS_WITH(swarm::core::decode_field(text, 4, "x.yaml:3"), Contains("x.yaml:3: zones.field is not for a grid of size 4"));
  CHECK_THROWS_WITH(swarm::core::decode_field("3x3:9c", 3, "x"), Contains("2 hex digits, 3 expected"));
  CHECK_THROWS_WITH(swarm::core::decode_field("3x3:9g8", 3, "x"), Contains("'g' is not a hex digit"));
}

TEST_CASE("zones.map is read against the scenario's folder and published inline", "[fields][scenario]") {
  Folder folder("scenario");
  fs::create_directories(folder.path / "maps");
  folder.write("maps/blocked.csv", "1,1,0,0\n0,0,0,0\n0,0,0,0\n0,0,0,1\n");
  const std::string yaml = folder.write("s.yaml", "grid: {size: 4}\ntargets: {count: 2, mission: 1}\nuavs: {count: 1}\n"
                                                  "zones: {count: 0, map: maps/blocked.csv}\n");
  const auto s = swarm::core::load_scenario_file(yaml);
  CHECK(s.zone_files.map == (folder.path / "maps/blocked.csv").string());
  CHECK(s.field == std::vector<std::uint8_t>{1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1});
  // The published form carries the cells: read where the file is not.
  const std::string published = swarm::core::to_yaml(s);
  CHECK_THAT(published, Contains("field: 4x4:c001"));
  fs::remove(folder.path / "maps/blocked.csv");
  const auto back = swarm::core::parse_scenario(published, "the published scenario");
  CHECK(back.field == s.field);
  CHECK(swarm::core::to_yaml(back) == published);
  // The episode's world: the field, and no disc (zones.count 0); UAVs start on open cells.
  swarm::sim::World world;
  swarm::sim::generate_world(back, 3, world);
  CHECK(world.blocked == s.field);
  CHECK_FALSE(world.blocked[static_cast<std::size_t>(world.grid.flat(world.starts[0]))]);
  // Without a file: no field, and the defaults' world unchanged.
  CHECK(swarm::core::Scenario{}.field.empty());
  CHECK_THAT(swarm::core::to_yaml(swarm::core::Scenario{}), Contains("  map: none\n") && Contains("  field: none\n"));
  // A heightmap on a grid too large to trace is refused before it is read.
  folder.write("huge.yaml", "grid: {size: 2000}\nuavs: {count: 1}\nzones: {terrain: h.csv}\n");
  CHECK_THROWS_WITH(swarm::core::load_scenario_file((folder.path / "huge.yaml").string()),
                    Contains("zones.terrain on a grid of 2000 cells a side") && Contains("grid.size <= 1024"));
  // A missing file names the key and the path.
  folder.write("missing.yaml", "grid: {size: 4}\nzones: {map: nowhere.csv}\n");
  CHECK_THROWS_WITH(swarm::core::load_scenario_file((folder.path / "missing.yaml").string()),
                    Contains("zones.map '" + (folder.path / "nowhere.csv").string() + "': cannot read it"));
}

TEST_CASE("A field adds to the episode's discs", "[fields][world]") {
  auto s = swarm::core::parse_scenario("grid: {size: 10}\nzones: {count: 2, radius: 1}\n", "x.yaml");
  swarm::sim::World discs;
  swarm::sim::generate_world(s, 7, discs);
  s.field.assign(100, 0);
  s.field[0] = s.field[99] = 1;
  swarm::sim::World both;
  swarm::sim::generate_world(s, 7, both);
  CHECK(both.zone_centres == discs.zone_centres);  // the same draws
  for (std::size_t i = 0; i < 100; ++i) CHECK(both.blocked[i] == (discs.blocked[i] | s.field[i]));
}

TEST_CASE("The shipped fields block what scripts/make_fields.py says", "[fields][scenario]") {
  // The counts the script's own line-of-sight check finds (city 31.1%, valley 40.1%).
  const auto city = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/city.yaml");
  CHECK(count(city.field) == 777);
  const auto valley = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/valley.yaml");
  CHECK(count(valley.field) == 1003);
  // The station's own cell is open in both.
  CHECK_FALSE(valley.field[static_cast<std::size_t>(44 * 50 + 24)]);
  CHECK_FALSE(city.field[static_cast<std::size_t>(24 * 50 + 24)]);
}
