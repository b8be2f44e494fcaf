#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::pipeline {

PipelineConfig load_config(const std::string& path) {
  PipelineConfig config;
  const YAML::Node root = core::load_yaml_file(path);
  if (root.IsNull()) return config;  // an empty file means all defaults
  core::read_yaml(root, config, path);
  // Range checks need the node to name the line; types and unknown keys are checked by read_yaml.
  const YAML::Node sim = root["simulate"];
  auto at = [&](const char* key) { return sim && sim[key] ? sim[key] : root; };
  if (config.simulate.jpeg_quality < 1 || config.simulate.jpeg_quality > 100)
    core::YamlReader::fail(at("jpeg_quality"), path, "simulate.jpeg_quality", "must be in 1..100");
  if (config.simulate.threads < 0)
    core::YamlReader::fail(at("threads"), path, "simulate.threads", "must be 0 (all) or more");
  return config;
}

std::string config_defaults_yaml() {
  return "# ctxmap pipeline configuration: every key with its default.\n" +
         core::describe_defaults(PipelineConfig{});
}

}  // namespace ctxmap::pipeline
