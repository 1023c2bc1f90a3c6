#include "overrides.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <optional>
#include <string_view>

#include "suggest.hpp"

namespace smcpc::config::detail {
namespace {

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) {
      return segments;
    }
    start = dot + 1;
  }
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
}

// "agents" -> "agent": what one element of the list is called in messages.
std::string element_noun(const NodePath& path) {
  if (path.empty() || all_digits(path.back())) {
    return "element";
  }
  std::string noun = path.back();
  if (noun.size() > 1 && noun.back() == 's') {
    noun.pop_back();
  }
  return noun;
}

std::string display_of(const NodePath& path) {
  std::string text;
  for (const std::string& segment : path) {
    text += text.empty() ? segment : "." + segment;
  }
  return text.empty() ? "the top level" : text;
}

// The element of `list` named `segment`, else the one at that index.
std::optional<std::size_t> find_element(const YAML::Node& list, const std::string& segment) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node element = list[i];
    if (element.IsMap() && element["name"] && element["name"].IsScalar() &&
        element["name"].Scalar() == segment) {
      return i;
    }
  }
  if (all_digits(segment) && segment.size() < 10 && std::stoul(segment) < list.size()) {
    return std::stoul(segment);
  }
  return std::nullopt;
}

std::string missing_element(const YAML::Node& list, const NodePath& list_path,
                            const std::string& segment) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node element = list[i];
    if (element.IsMap() && element["name"] && element["name"].IsScalar()) {
      names.push_back(element["name"].Scalar());
    }
  }
  const std::vector<std::string_view> views(names.begin(), names.end());
  std::string message = "no " + element_noun(list_path) + " named '" + segment + "' in " +
                        display_of(list_path) + did_you_mean(segment, views);
  if (!views.empty()) {
    message += "; there are: " + join(views);
  }
  if (list.size() > 0) {
    message += " (or an index 0.." + std::to_string(list.size() - 1) + ")";
  }
  return message;
}

// Resolves `segments` against the document without changing it: names of list
// elements become indices. Reports and returns nothing if the path is unusable.
std::optional<NodePath> resolve(const YAML::Node& root, const std::vector<std::string>& segments,
                                std::string& problem) {
  NodePath path;
  YAML::Node current(root);
  bool exists = true;
  for (const std::string& segment : segments) {
    if (!exists) {
      path.push_back(segment);
      continue;
    }
    const YAML::Node& parent = current;
    if (parent.IsSequence()) {
      const std::optional<std::size_t> index = find_element(parent, segment);
      if (!index) {
        problem = missing_element(parent, path, segment);
        return std::nullopt;
      }
      path.push_back(std::to_string(*index));
      current.reset(parent[*index]);
    } else if (parent.IsMap()) {
      path.push_back(segment);
      const YAML::Node child = parent[segment];
      if (child) {
        current.reset(child);
      } else {
        exists = false;
      }
    } else if (parent.IsNull()) {
      path.push_back(segment);
      exists = false;
    } else {
      problem = "cannot set '" + segment + "' inside " + display_of(path) +
                ", which holds the value '" + parent.Scalar() + "', not a map or a list";
      return std::nullopt;
    }
  }
  return path;
}

}  // namespace

OverrideMap apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides,
                            Diagnostics& diagnostics) {
  OverrideMap origins;
  for (const std::string& argument : overrides) {
    const std::string source = "--set " + argument;
    const auto report = [&](const std::string& message) {
      diagnostics.error({source, 1, 1}, message);
    };
    const std::size_t equals = argument.find('=');
    if (equals == std::string::npos) {
      report("malformed override '" + argument + "': expected key.path=value");
      continue;
    }
    const std::string key = argument.substr(0, equals);
    const std::vector<std::string> segments = split(key);
    if (std::any_of(segments.begin(), segments.end(),
                    [](const std::string& s) { return s.empty(); })) {
      report("malformed override '" + argument +
             "': expected key.path=value with a non-empty key and no empty path segment");
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(argument.substr(equals + 1));
    } catch (const YAML::Exception& e) {
      report("the value of override '" + argument + "' is not valid YAML: " + e.msg);
      continue;
    }
    std::string problem;
    const std::optional<NodePath> path = resolve(root, segments, problem);
    if (!path) {
      report(problem);
      continue;
    }
    // Walk again, now creating the missing maps; each is the override's doing.
    YAML::Node current(root);
    NodePath walked;
    for (std::size_t i = 0; i + 1 < path->size(); ++i) {
      const std::string& segment = (*path)[i];
      walked.push_back(segment);
      if (current.IsSequence()) {
        const YAML::Node next = current[std::stoul(segment)];
        current.reset(next);
        continue;
      }
      if (!current[segment] || current[segment].IsNull()) {
        current[segment] = YAML::Node(YAML::NodeType::Map);
        origins.record(walked, source);
      }
      const YAML::Node next = current[segment];
      current.reset(next);
    }
    if (current.IsSequence()) {
      current[std::stoul(path->back())] = value;
    } else {
      current[path->back()] = value;
    }
    origins.record(*path, source);
  }
  return origins;
}

}  // namespace smcpc::config::detail
