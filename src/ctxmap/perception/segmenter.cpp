#include "ctxmap/perception/segmenter.hpp"

#include <functional>
#include <map>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/graph_segmenter.hpp"
#include "ctxmap/perception/oracle_segmenter.hpp"
#include "ctxmap/perception/sam_segmenter.hpp"

namespace ctxmap::perception {

Segmenter::~Segmenter() = default;

std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config) {
  // The bounds declared with the fields (segmenter.hpp), for a config built in code.
  core::validate(config, "segmenter");
  // A table rather than an if-chain so a new backend is one line here plus one v.choice option.
  using Factory = std::function<std::unique_ptr<Segmenter>(const SegmenterConfig&)>;
  static const std::map<std::string, Factory> factories = {
      {"graph", [](const SegmenterConfig& c) { return std::make_unique<GraphSegmenter>(c); }},
      {"oracle", [](const SegmenterConfig& c) { return std::make_unique<OracleSegmenter>(c); }},
      {"sam", [](const SegmenterConfig& c) { return std::make_unique<SamSegmenter>(c); }},
  };
  const auto it = factories.find(config.backend);
  if (it == factories.end())
    throw core::Error("unknown segmenter backend '" + config.backend + "'",
                      {.file = "", .line = 0, .field = "segmenter.backend"});
  return it->second(config);
}

}  // namespace ctxmap::perception
