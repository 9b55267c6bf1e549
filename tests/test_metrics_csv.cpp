// metrics.csv across a resume (policies/metrics_csv.hpp).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "policies/metrics_csv.hpp"

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("a resumed training's metrics keep the rows up to its checkpoint only", "[train]") {
  const auto dir = std::filesystem::temp_directory_path() / "swarm_metrics_csv_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "metrics.csv").string();
  {
    std::ofstream out(path);
    out << "update,env_steps,episodes\n1,1024,0\n2,2048,1\n3,3072,2\n4,4096,3\n";
  }
  // The interrupted run had saved its checkpoint at 2,048 steps.
  CHECK(swarm::policies::drop_metrics_after(path, 2048) == 2);
  CHECK(read(path) == "update,env_steps,episodes\n1,1024,0\n2,2048,1\n");
  CHECK(swarm::policies::drop_metrics_after(path, 2048) == 0);  // nothing past it now
  CHECK(read(path) == "update,env_steps,episodes\n1,1024,0\n2,2048,1\n");
  CHECK(swarm::policies::drop_metrics_after(path, 0) == 2);  // a checkpoint before any update: the header stays
  CHECK(read(path) == "update,env_steps,episodes\n");
  CHECK(swarm::policies::drop_metrics_after((dir / "absent.csv").string(), 0) == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "absent.csv"));
  std::filesystem::remove_all(dir);
}
