#include "core/field.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/scenario.hpp"

namespace swarm::core {

namespace {

constexpr const char* kFormats =
    "a PGM image (P2 or P5) or a table of numbers (CSV, or separated by blanks), grid.size rows of grid.size values";

[[noreturn]] void refuse(const std::string& key, const std::string& path, const std::string& why) {
  throw ScenarioError(key + " '" + path + "': " + why + "; allowed: " + kFormats);
}

std::string read_all(const std::string& path, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(key + " '" + path + "': cannot read it: " + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ScenarioError(key + " '" + path + "': read error");
  return bytes;
}

// PGM header fields: blanks and '#' comments between them.
class HeaderReader {
 public:
  explicit HeaderReader(const std::string& bytes) : bytes_(bytes) {}
  bool number(long long& out) {
    skip();
    const std::size_t start = at_;
    while (at_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    if (at_ == start || at_ - start > 9) return false;
    out = std::stoll(bytes_.substr(start, at_ - start));
    return true;
  }
  std::size_t at() const { return at_; }

 private:
  void skip() {
    while (at_ < bytes_.size()) {
      if (bytes_[at_] == '#') {
        while (at_ < bytes_.size() && bytes_[at_] != '\n') ++at_;
      } else if (std::isspace(static_cast<unsigned char>(bytes_[at_]))) {
        ++at_;
      } else {
        break;
      }
    }
  }
  const std::string& bytes_;
  std::size_t at_ = 2;  // after the magic number
};

FieldFile read_pgm(const std::string& bytes, int size, const std::string& path, const std::string& key) {
  const bool binary = bytes[1] == '5';
  HeaderReader header(bytes);
  long long width = 0, height = 0, maxval = 0;
  if (!header.number(width) || !header.number(height) || !header.number(maxval))
    refuse(key, path, "a PGM header without its width, height and maxval");
  if (width != size || height != size)
    refuse(key, path, "the image is " + std::to_string(width) + "x" + std::to_string(height) + " but grid.size is " +
                          std::to_string(size) + " (one pixel a cell)");
  if (maxval < 1 || maxval > 65535) refuse(key, path, "maxval " + std::to_string(maxval) + " is not in 1 .. 65535");
  FieldFile file;
  file.image = true;
  file.maxval = static_cast<double>(maxval);
  const auto cells = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  file.values.reserve(cells);
  if (binary) {
    const std::size_t width_bytes = maxval > 255 ? 2 : 1;
    const std::size_t start = header.at() + 1;  // one blank after maxval
    if (start > bytes.size() || bytes.size() - start < cells * width_bytes)
      refuse(key, path, "the P5 image ends before its " + std::to_string(cells) + " pixels");
    for (std::size_t i = 0; i < cells; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + start + i * width_bytes);
      file.values.push_back(width_bytes == 2 ? p[0] * 256.0 + p[1] : p[0]);
    }
    return file;
  }
  for (std::size_t i = 0; i < cells; ++i) {
    long long value = 0;
    if (!header.number(value)) refuse(key, path, "the P2 image has fewer than its " + std::to_string(cells) + " pixels");
    if (value > maxval) refuse(key, path, "pixel " + std::to_string(i) + " is " + std::to_string(value) + ", above maxval");
    file.values.push_back(static_cast<double>(value));
  }
  return file;
}

FieldFile read_table(const std::string& bytes, int size, const std::string& path, const std::string& key) {
  FieldFile file;
  std::istringstream lines(bytes);
  std::string line;
  int row = 0, line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream fields(line);
    std::string text;
    int column = 0;
    while (fields >> text) {
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(text.c_str(), &end);
      if (*end != '\0' || errno != 0 || !std::isfinite(value))
        refuse(key, path, "line " + std::to_string(line_number) + ": '" + text + "' is not a finite number");
      file.values.push_back(value);
      ++column;
    }
    if (column == 0) continue;  // a blank line
    if (column != size)
      refuse(key, path, "line " + std::to_string(line_number) + " has " + std::to_string(column) +
                            " values but grid.size is " + std::to_string(size));
    ++row;
  }
  if (row != size)
    refuse(key, path, std::to_string(row) + " rows but grid.size is " + std::to_string(size));
  return file;
}

// Cell coordinate `v` (a point's x or y) to the index of its cell, clamped.
int cell_index(double v, int size) {
  const long long i = std::llround(v);
  return static_cast<int>(std::clamp<long long>(i, 0, size - 1));
}

}  // namespace

FieldFile read_field_file(const std::string& path, int size, const std::string& key) {
  return parse_field_file(read_all(path, key), size, path, key);
}

FieldFile parse_field_file(const std::string& bytes, int size, const std::string& path, const std::string& key) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5')) return read_pgm(bytes, size, path, key);
  if (bytes.size() >= 2 && bytes[0] == 'P' && std::isdigit(static_cast<unsigned char>(bytes[1])))
    refuse(key, path, std::string("a P") + bytes[1] + " image (only grey PGM, P2 or P5, is read; save it as PGM)");
  if (bytes.find('\0') != std::string::npos)
    refuse(key, path, "a binary file that is not a PGM image (PNG and others: convert to PGM, e.g. with "
                      "'convert in.png -colorspace gray out.pgm')");
  return read_table(bytes, size, path, key);
}

std::vector<std::uint8_t> blocked_from_map(const FieldFile& file, int size, const std::string& path) {
  std::vector<std::uint8_t> blocked(file.values.size(), 0);
  for (std::size_t i = 0; i < file.values.size(); ++i) {
    const double v = file.values[i];
    if (file.image) {
      blocked[i] = v < file.maxval / 2 ? 1 : 0;  // dark: blocked
    } else if (v == 0 || v == 1) {
      blocked[i] = v == 1 ? 1 : 0;
    } else {
      const auto side = static_cast<std::size_t>(size);
      std::ostringstream value;
      value << v;
      throw ScenarioError("zones.map '" + path + "': " + value.str() + " at row " + std::to_string(i / side + 1) +
                          ", column " + std::to_string(i % side + 1) +
                          "; allowed in a table: 1 (blocked) or 0 (open); in an image: dark pixels are blocked");
    }
  }
  return blocked;
}

std::vector<double> heights_from_terrain(const FieldFile& file, double scale) {
  std::vector<double> heights = file.values;
  if (file.image)
    for (double& h : heights) h *= scale;
  return heights;
}

std::vector<std::uint8_t> terrain_shadow(const std::vector<double>& heights, int size, double station_x,
                                         double station_y, double antenna, double altitude) {
  const auto ground = [&](double x, double y) {
    return heights[static_cast<std::size_t>(cell_index(y, size)) * static_cast<std::size_t>(size) +
                   static_cast<std::size_t>(cell_index(x, size))];
  };
  const double top = ground(station_x, station_y) + antenna;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double uav = heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)] + altitude;
      const double dx = x - station_x, dy = y - station_y;
      const int samples = static_cast<int>(std::ceil(4 * std::hypot(dx, dy)));
      for (int i = 1; i < samples; ++i) {
        const double along = static_cast<double>(i) / samples;
        if (ground(station_x + along * dx, station_y + along * dy) > top + along * (uav - top)) {
          blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)] = 1;
          break;
        }
      }
    }
  return blocked;
}

std::string encode_field(const std::vector<std::uint8_t>& blocked, int size) {
  static const char digits[] = "0123456789abcdef";
  std::string text = std::to_string(size) + "x" + std::to_string(size) + ":";
  for (std::size_t i = 0; i < blocked.size(); i += 4) {
    int nibble = 0;
    for (std::size_t j = 0; j < 4; ++j)
      if (i + j < blocked.size() && blocked[i + j]) nibble |= 8 >> j;
    text += digits[nibble];
  }
  return text;
}

std::vector<std::uint8_t> decode_field(const std::string& text, int size, const std::string& where) {
  const std::string allowed = "; allowed: SIZExSIZE: then a hex digit for every 4 cells (what swarm-sim publishes; "
                              "give a file with zones.map or zones.terrain instead)";
  const std::string head = std::to_string(size) + "x" + std::to_string(size) + ":";
  if (text.rfind(head, 0) != 0) throw ScenarioError(where + ": zones.field is not for a grid of size " + std::to_string(size) + allowed);
  const auto cells = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  const std::string hex = text.substr(head.size());
  if (hex.size() != (cells + 3) / 4)
    throw ScenarioError(where + ": zones.field has " + std::to_string(hex.size()) + " hex digits, " +
                        std::to_string((cells + 3) / 4) + " expected" + allowed);
  std::vector<std::uint8_t> blocked(cells, 0);
  for (std::size_t i = 0; i < hex.size(); ++i) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(hex[i])));
    const char* digit = std::strchr("0123456789abcdef", c);
    if (c == '\0' || !digit) throw ScenarioError(where + ": zones.field: '" + std::string(1, hex[i]) + "' is not a hex digit" + allowed);
    const int nibble = static_cast<int>(digit - "0123456789abcdef");
    for (std::size_t j = 0; j < 4 && 4 * i + j < cells; ++j) blocked[4 * i + j] = (nibble & (8 >> j)) ? 1 : 0;
  }
  return blocked;
}

}  // namespace swarm::core
