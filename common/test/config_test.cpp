#include <gtest/gtest.h>

#include <fstream>

#include "common/config/yaml_config.hpp"

using qs::config::ConfigError;
using qs::config::MapReader;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs_config_test_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(YamlConfig, MalformedYamlNamesFileAndLine) {
  const auto path = write_tmp("bad.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  const auto msg = error_of([&] { qs::config::load_file(path); });
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(YamlConfig, UnreadableFileIsNamed) {
  const auto msg = error_of([] { qs::config::load_file("/nonexistent/x.yaml"); });
  EXPECT_EQ(msg, "/nonexistent/x.yaml: cannot be read");
}

TEST(YamlConfig, UnknownKeyAndRangeErrorsNameKeyValueAndLine) {
  const auto path = write_tmp("keys.yaml", "field:\n  length: -2\n  colour: green\n");
  auto root = qs::config::load_file(path);
  MapReader top(root, path);
  MapReader field = top.map("field");
  auto msg = error_of([&] { field.allow_only({"length", "width"}); });
  EXPECT_EQ(msg, path + ":3: unknown key 'field.colour' (known: length, width)");
  msg = error_of([&] { field.number_in("length", 2.8, 0.5, 20.0); });
  EXPECT_EQ(msg, path + ":2: key 'field.length' = '-2': must lie in [0.5, 20]");
  msg = error_of([&] { field.number("colour"); });
  EXPECT_NE(msg.find("must be a number"), std::string::npos);
  EXPECT_DOUBLE_EQ(field.number("width", 1.8), 1.8);
}
