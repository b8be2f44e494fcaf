#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::pipeline {

PipelineConfig load_config(const std::string& path) {
  PipelineConfig config;
  const YAML::Node root = core::load_yaml_file(path);
  if (root.IsNull()) return config;     // an empty file means all defaults
  core::read_yaml(root, config, path);  // types, unknown keys and every bound
  return config;
}

std::string config_defaults_yaml() {
  return "# ctxmap pipeline configuration: every key with its default.\n" +
         core::describe_defaults(PipelineConfig{});
}

}  // namespace ctxmap::pipeline
