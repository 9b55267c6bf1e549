#pragma once
// A training's metrics.csv (a header, then a row per update whose second
// column is the env steps so far), kept consistent across resumes.
#include <string>

namespace swarm::policies {

// Drops the rows past `env_steps`: a training resumed from a checkpoint at
// env_steps redoes the updates after it, and their rows from the interrupted
// run would otherwise stay, leaving the steps out of order. Rewrites the file
// through a temporary, so an interruption leaves it whole. Returns how many
// rows it dropped; a file that does not exist is left so.
int drop_metrics_after(const std::string& csv_path, long long env_steps);

}  // namespace swarm::policies
