// The slam and map config sections: every bound is checked where the file is read (file, line and
// key in the error) and by core::validate for a config built in code.
#include "ctxmap/slam/slam_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"

namespace ctxmap::slam {
namespace {

template <class T>
core::Error read_error(const std::string& yaml) {
  T config;
  try {
    core::read_yaml(YAML::Load(yaml), config, "c.yaml");
  } catch (const core::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << yaml;
  return core::Error("none");
}

TEST(SlamConfig, BadValuesNameFileLineAndKey) {
  const struct {
    std::string yaml, field, what;
  } cases[] = {
      {"seed: 3\nparticles: 0\n", "particles", "must be >= 1"},
      {"resolution: 0\n", "resolution", "must be > 0"},
      {"coarse_factor: 0\n", "coarse_factor", "must be >= 1"},
      {"sigma: -1\n", "sigma", "must be > 0"},
      {"min_range: 5\nmax_range: 4\n", "max_range", "must be > min_range"},
      {"iterations: 0\n", "iterations", "must be >= 1"},
      {"min_score: 1.5\n", "min_score", "in [0, 1]"},
      {"srr: -0.1\n", "srr", "must be >= 0"},
      {"resample_threshold: 2\n", "resample_threshold", "in [0, 1]"},
      {"threads: -1\n", "threads", "must be >= 0"},
      {"particles: many\n", "particles", "expected an integer"},
  };
  for (const auto& c : cases) {
    const core::Error e = read_error<SlamConfig>(c.yaml);
    EXPECT_EQ(e.location().file, "c.yaml");
    EXPECT_EQ(e.location().line,
              c.yaml.starts_with("seed") || c.yaml.starts_with("min_range") ? 2 : 1)
        << c.yaml;
    EXPECT_EQ(e.location().field, c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(core::validate(SlamConfig{}));
}

TEST(OccupancyGridConfig, ZeroResolutionIsAnErrorNotAFallback) {
  core::Error e = read_error<OccupancyGridConfig>("resolution: 0\n");
  EXPECT_EQ(e.location().field, "resolution");
  EXPECT_EQ(e.location().line, 1);
  e = read_error<OccupancyGridConfig>("log_odds_miss: 0.2\n");
  EXPECT_EQ(e.location().field, "log_odds_miss");
  e = read_error<OccupancyGridConfig>("free_threshold: 0.8\n");
  EXPECT_EQ(e.location().field, "occupied_threshold");
  e = read_error<OccupancyGridConfig>("margin: -1\n");
  EXPECT_EQ(e.location().field, "margin");
  OccupancyGridConfig c;
  c.resolution = 0.0;
  try {
    core::validate(c, "map");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& err) {
    EXPECT_EQ(err.location().field, "map.resolution");
  }
  EXPECT_NO_THROW(core::validate(OccupancyGridConfig{}));
}

}  // namespace
}  // namespace ctxmap::slam
