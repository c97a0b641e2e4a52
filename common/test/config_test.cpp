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

TEST(YamlConfig, DuplicateKeyNamesFileLineAndKey) {
  const auto path = write_tmp("dup.yaml", "name: a\nseed: 3\nname: b\n");
  EXPECT_EQ(error_of([&] { qs::config::load_file(path); }),
            path + ":3: duplicate key 'name' (first at line 1)");
}

TEST(YamlConfig, DuplicateKeyInANestedMapOrAListIsFound) {
  const auto nested =
      write_tmp("dup_nested.yaml", "teams:\n  red:\n    program: stand\n    program: fixed\n");
  EXPECT_EQ(error_of([&] { qs::config::load_file(nested); }),
            nested + ":4: duplicate key 'program' (first at line 3)");
  const auto listed = write_tmp("dup_list.yaml", "rules:\n  - {role: a, role: b}\n");
  EXPECT_NE(
      error_of([&] { qs::config::load_file(listed); }).find(listed + ":2: duplicate key 'role'"),
      std::string::npos);
  // the same key in two different maps is no duplicate
  const auto fine = write_tmp("dup_none.yaml", "red:\n  program: a\nblue:\n  program: b\n");
  EXPECT_EQ(error_of([&] { qs::config::load_file(fine); }), "");
}

TEST(YamlConfig, DirectoryBinaryAndHugeFilesAreRefusedWithOneLine) {
  EXPECT_EQ(error_of([] { qs::config::load_file("/tmp"); }),
            "/tmp: is a directory, not a YAML file");
  const auto binary = write_tmp("binary.yaml", std::string("a: 1\n\0\x01\x02", 8));
  EXPECT_EQ(error_of([&] { qs::config::load_file(binary); }),
            binary + ": binary data, not a YAML file");
  const auto huge = write_tmp("huge.yaml", "a: " + std::string(2 << 20, 'x') + "\n");
  EXPECT_NE(
      error_of([&] { qs::config::load_file(huge); }).find("too large for a configuration file"),
      std::string::npos);
}
