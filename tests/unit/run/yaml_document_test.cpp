// The strict YAML reading every configuration file gets (config/yaml_document): one document,
// plain unique keys, UTF-8 scalars, a bounded node count, regular files only. Each refusal names
// the key path (or the document), whatever yaml-cpp itself would have accepted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/scene_config.hpp"
#include "config/yaml_document.hpp"

namespace {

using labmm::firmware::config::ConfigError;
using labmm::firmware::config::is_utf8;
using labmm::firmware::config::load_yaml_document;
using labmm::firmware::config::read_config_file;

std::string error_of(const std::string& yaml) {
  try {
    load_yaml_document(yaml, "scenario", "scenario");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// A document whose aliases fan out to 10^levels nodes (a "billion laughs").
std::string alias_bomb(int levels) {
  std::ostringstream y;
  y << "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= levels; ++i) {
    y << "l" << i << ": &l" << i << " [";
    for (int k = 0; k < 10; ++k) y << (k ? ", " : "") << "*l" << (i - 1);
    y << "]\n";
  }
  return y.str();
}

TEST(YamlDocument, RefusesWhatYamlCppAcceptsNamingTheKey) {
  struct Case {
    std::string yaml;
    std::string message_starts;
  };
  const std::vector<Case> cases = {
      {"object: {mass_kg: 0.5, mass_kg: 0.9}\n", "scenario.object.mass_kg: duplicate key"},
      {"name: a\nname: b\n", "scenario.name: duplicate key"},
      {"motion:\n  waypoints:\n    - {t_s: 0, t_s: 1}\n",
       "scenario.motion.waypoints[0].t_s: duplicate key"},
      {"name: a\n---\nname: b\n", "scenario: 2 YAML documents"},
      {"object:\n  ? [a, b]\n  : 1\n", "scenario.object: a key must be a plain string"},
      {"{a: 1}: 2\n", "scenario: a key must be a plain string"},
      {"name: b\xE9k\n", "scenario.name: not valid UTF-8"},
      {"distractors: [{texture: \"p\xC3\x28.png\"}]\n",
       "scenario.distractors[0].texture: not valid UTF-8"},
      {"object: {na\xFFme: 1}\n", "scenario.object: a key is not valid UTF-8"},
      {"object: {mass_kg: [\n", "scenario: not valid YAML"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.yaml);
    EXPECT_EQ(e.rfind(c.message_starts, 0), 0u) << c.yaml << " -> " << e;
  }
  EXPECT_NE(error_of(alias_bomb(5)).find("more than 100000 nodes"), std::string::npos);
}

TEST(YamlDocument, AcceptsWhatAConfigurationHolds) {
  EXPECT_EQ(error_of("name: \"Bücher – 本\"\nobject: {mass_kg: 0.5}\nlist: [1, 2, 1]\n"),
            "(no error)");
  EXPECT_EQ(error_of(""), "(no error)");
  EXPECT_EQ(error_of("a: {x: 1}\nb: {x: 1}\n"), "(no error)");  // equal keys in other maps
  EXPECT_EQ(error_of(alias_bomb(3)), "(no error)");             // 10^4 nodes: a big file
}

TEST(YamlDocument, Utf8ValidationFollowsTheStandard) {
  for (const char* good :
       {"", "ascii", "\xC3\xA9", "\xE6\x97\xA5", "\xF0\x9F\x98\x80", "\xF4\x8F\xBF\xBF"}) {
    EXPECT_TRUE(is_utf8(good)) << good;
  }
  for (const char* bad : {"\xE9", "\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80",
                          "\xE6\x97", "\x80", "\xF8\x88\x80\x80\x80"}) {
    EXPECT_FALSE(is_utf8(bad)) << bad;
  }
}

// Planning scene files (`plan --scene`, `grasp --scene`) are read the same way.
TEST(YamlDocument, SceneFilesAreReadStrictlyToo) {
  using labmm::firmware::config::load_scene_file;
  using labmm::firmware::config::parse_scene_yaml;
  using labmm::firmware::config::SceneError;
  const std::string box = "{name: t, type: box, center: [0, 0, 0], size: [1, 1, 1]}";
  const struct {
    std::string yaml;
    std::string says;
  } cases[] = {
      {"objects: []\nobjects: [" + box + "]\n", "scene.objects: duplicate key"},
      {"objects: []\n---\nobjects: []\n", "scene: 2 YAML documents"},
      {"objects: [{name: [a], type: box, center: [0, 0, 0], size: [1, 1, 1]}]",
       "key 'name' must be a string"},
      {"objects: [{name: t, type: {a: 1}, center: [0, 0, 0], size: [1, 1, 1]}]",
       "key 'type' must be a string"},
      {"objects: [3]", "is required"},
  };
  for (const auto& c : cases) {
    try {
      parse_scene_yaml(c.yaml);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_scene_yaml("objects: [" + box + "]").objects.size(), 1u);
  try {
    load_scene_file("/tmp");
    ADD_FAILURE() << "a directory read as a scene";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--scene: '/tmp' is not a regular file", 0), 0u)
        << e.what();
  }
}

TEST(YamlDocument, OnlyRegularFilesAreRead) {
  char tmpl[] = "/tmp/labmm_yaml_document_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::filesystem::path dir = tmpl;
  std::ofstream(dir / "ok.yaml") << "name: x\n";
  EXPECT_EQ(read_config_file((dir / "ok.yaml").string(), "--scenario"), "name: x\n");
  const auto error = [](const std::string& path) {
    try {
      read_config_file(path, "--scenario");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(
      error(dir.string()).rfind("--scenario: '" + dir.string() + "' is not a regular file", 0), 0u);
  EXPECT_EQ(error((dir / "absent.yaml").string()).rfind("--scenario: cannot read", 0), 0u);
  EXPECT_EQ(error("/dev/null").rfind("--scenario: '/dev/null' is not a regular file", 0), 0u);
  {
    std::ofstream big(dir / "big.yaml");
    big << std::string(5u << 20, '#');
  }
  EXPECT_NE(error((dir / "big.yaml").string()).find("at most"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
