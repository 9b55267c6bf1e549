#include "policies/metrics_csv.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace swarm::policies {

namespace {

// The row's second column as a number; rows that have none are kept.
bool steps_of(const std::string& row, long long& steps) {
  const auto first = row.find(',');
  if (first == std::string::npos) return false;
  try {
    std::size_t used = 0;
    steps = std::stoll(row.substr(first + 1), &used);
    return used > 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int drop_metrics_after(const std::string& csv_path, long long env_steps) {
  namespace fs = std::filesystem;
  if (!fs::exists(csv_path)) return 0;
  std::ifstream in(csv_path);
  std::vector<std::string> kept;
  int dropped = 0;
  bool header = true;
  for (std::string row; std::getline(in, row);) {
    long long steps = 0;
    if (!header && steps_of(row, steps) && steps > env_steps) {
      ++dropped;
      continue;
    }
    header = false;
    kept.push_back(row);
  }
  if (dropped == 0) return 0;
  const std::string temporary = csv_path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    for (const auto& row : kept) out << row << "\n";
    if (!out) throw std::runtime_error("cannot write " + temporary);
  }
  fs::rename(temporary, csv_path);
  return dropped;
}

}  // namespace swarm::policies
