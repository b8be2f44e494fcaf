#pragma once
// read_yaml's error for a YAML document read into a default T, for tests of config bounds.

#include <gtest/gtest.h>

#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::testing {

// read_yaml's error for the document (read as file "cfg.yaml"), or a failure when it reads fine.
template <class T>
std::string yaml_error(const std::string& text) {
  T config;
  try {
    core::read_yaml(YAML::Load(text), config, "cfg.yaml");
  } catch (const core::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

}  // namespace ctxmap::testing
