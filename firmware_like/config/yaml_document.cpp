#include "config/yaml_document.hpp"

#include <sys/stat.h>

#include <fstream>
#include <set>
#include <sstream>

namespace labmm::firmware::config {

namespace {

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string named(const std::string& path) {
  return path.empty() ? "(the document)" : path;
}

// Walks the tree once, depth first, counting nodes against kMaxYamlNodes.
class Checker {
 public:
  void walk(const YAML::Node& n, const std::string& path) {
    if (++nodes_ > kMaxYamlNodes) {
      throw ConfigError(named(path) + ": the document has more than " +
                        std::to_string(kMaxYamlNodes) + " nodes");
    }
    if (n.IsScalar()) {
      if (!is_utf8(n.Scalar())) throw ConfigError(named(path) + ": not valid UTF-8");
      return;
    }
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const YAML::Node& item : n) walk(item, path + "[" + std::to_string(i++) + "]");
      return;
    }
    if (!n.IsMap()) return;
    std::set<std::string> keys;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        throw ConfigError(named(path) + ": a key must be a plain string, not a list or a map");
      }
      const std::string& key = kv.first.Scalar();
      if (!is_utf8(key)) throw ConfigError(named(path) + ": a key is not valid UTF-8");
      if (!keys.insert(key).second) throw ConfigError(child(path, key) + ": duplicate key");
      walk(kv.second, child(path, key));
    }
  }

 private:
  std::size_t nodes_ = 0;
};

}  // namespace

bool is_utf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    const std::uint32_t min = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

YAML::Node load_yaml_document(const std::string& text, const std::string& root_path,
                              const std::string& name) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": not valid YAML: " + e.msg + " (line " +
                      std::to_string(e.mark.line + 1) + ")");
  }
  if (docs.size() > 1) {
    throw ConfigError(name + ": " + std::to_string(docs.size()) +
                      " YAML documents; a configuration file holds exactly one (remove `---`)");
  }
  YAML::Node doc = docs.empty() ? YAML::Node() : docs.front();
  Checker().walk(doc, root_path);
  return doc;
}

std::string read_config_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw ConfigError(what + ": cannot read '" + path + "' (no such file)");
  }
  if (!S_ISREG(st.st_mode)) {
    throw ConfigError(what + ": '" + path + "' is not a regular file" +
                      (S_ISDIR(st.st_mode) ? " (a directory)" : ""));
  }
  if (st.st_size > static_cast<off_t>(kMaxConfigFileBytes)) {
    throw ConfigError(what + ": '" + path + "' is " + std::to_string(st.st_size) +
                      " bytes (a configuration file is at most " +
                      std::to_string(kMaxConfigFileBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(what + ": cannot read '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(what + ": cannot read '" + path + "'");
  return ss.str();
}

}  // namespace labmm::firmware::config
