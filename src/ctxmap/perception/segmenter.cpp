#include "ctxmap/perception/segmenter.hpp"

#include <functional>
#include <map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/graph_segmenter.hpp"
#include "ctxmap/perception/oracle_segmenter.hpp"

namespace ctxmap::perception {

Segmenter::~Segmenter() = default;

namespace {

void validate(const SegmenterConfig& c) {
  const auto bad = [](const std::string& field, const std::string& what) {
    throw core::Error(what, {.file = "", .line = 0, .field = "segmenter." + field});
  };
  if (!(c.graph_sigma >= 0)) bad("graph_sigma", "must be >= 0");
  if (!(c.graph_k > 0)) bad("graph_k", "must be > 0");
  if (c.graph_min_size < 1) bad("graph_min_size", "must be >= 1");
  if (!(c.merge_color_distance >= 0)) bad("merge_color_distance", "must be >= 0");
  if (!(c.max_area_fraction > 0 && c.max_area_fraction <= 1))
    bad("max_area_fraction", "must be in (0, 1]");
  if (!(c.max_border_fraction >= 0 && c.max_border_fraction <= 1))
    bad("max_border_fraction", "must be in [0, 1]");
  if (c.min_area < 1) bad("min_area", "must be >= 1");
  if (c.close_radius < 0) bad("close_radius", "must be >= 0");
}

}  // namespace

std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config) {
  validate(config);
  // A table rather than an if-chain so a new backend is one line here plus one v.choice option.
  using Factory = std::function<std::unique_ptr<Segmenter>(const SegmenterConfig&)>;
  static const std::map<std::string, Factory> factories = {
      {"graph", [](const SegmenterConfig& c) { return std::make_unique<GraphSegmenter>(c); }},
      {"oracle", [](const SegmenterConfig& c) { return std::make_unique<OracleSegmenter>(c); }},
  };
  const auto it = factories.find(config.backend);
  if (it == factories.end())
    throw core::Error("unknown segmenter backend '" + config.backend + "'",
                      {.file = "", .line = 0, .field = "segmenter.backend"});
  return it->second(config);
}

}  // namespace ctxmap::perception
