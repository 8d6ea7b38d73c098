#include "io/parameter_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <stdexcept>

#include "io/error.hpp"

namespace sphtask::io {

namespace {

std::vector<std::string> scalar_or_list(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) return {node.Scalar()};
  if (node.IsNull()) return {""};
  if (node.IsSequence()) {
    std::vector<std::string> out;
    for (const YAML::Node& item : node) {
      if (!item.IsScalar()) throw InputError(fmt::format("{}: list items must be plain values", where));
      out.push_back(item.Scalar());
    }
    return out;
  }
  throw InputError(fmt::format("{}: expected a value or a list, found a nested section", where));
}

}  // namespace

namespace {
std::vector<ParameterEntry> entries_of(const YAML::Node& root, const std::string& path);
}

std::vector<ParameterEntry> read_parameter_file(const std::string& path) {
  if (!std::ifstream(path)) throw InputError(fmt::format("{}: cannot open the parameter file", path));
  try {
    return entries_of(YAML::LoadFile(path), path);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: line {}: {}", path, e.mark.line + 1, e.msg));
  }
}

std::vector<ParameterEntry> read_parameter_text(const std::string& text, const std::string& source) {
  try {
    return entries_of(YAML::Load(text), source);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: line {}: {}", source, e.mark.line + 1, e.msg));
  }
}

namespace {
std::vector<ParameterEntry> entries_of(const YAML::Node& root, const std::string& path) {
  std::vector<ParameterEntry> out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected sections such as 'SPH:' at the top level", path));
  std::set<std::string> seen;
  for (const auto& section : root) {
    const std::string name = section.first.Scalar();
    const int line = section.first.Mark().line + 1;
    if (!section.second.IsMap())
      throw InputError(fmt::format("{}: line {}: '{}' must be a section of 'key: value' lines", path, line, name));
    for (const auto& item : section.second) {
      const std::string key = name + ":" + item.first.Scalar();
      const int item_line = item.first.Mark().line + 1;
      const std::string where = fmt::format("{}: line {}: {}", path, item_line, key);
      if (!seen.insert(key).second) throw InputError(fmt::format("{}: given twice", where));
      out.push_back({key, scalar_or_list(item.second, where), item_line});
    }
  }
  return out;
}
}  // namespace

ParameterEntry parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::size_t colon = text.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon > eq || colon == 0 || colon + 1 == eq)
    throw InputError(fmt::format("-P {}: expected Section:key=value", text));
  const std::string value = text.substr(eq + 1);
  try {
    return {text.substr(0, eq), scalar_or_list(YAML::Load(value.empty() ? "''" : value), "-P " + text), 0};
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("-P {}: {}", text, e.msg));
  }
}

std::string emit_parameters(const std::string& comment, const std::vector<EmittedParameter>& parameters) {
  YAML::Emitter out;
  out << YAML::Comment(comment) << YAML::BeginMap;
  std::string section;
  for (const EmittedParameter& p : parameters) {
    const std::size_t colon = p.key.find(':');
    if (p.key.substr(0, colon) != section) {
      if (!section.empty()) out << YAML::EndMap;
      section = p.key.substr(0, colon);
      out << YAML::Newline << YAML::Key << section << YAML::Value << YAML::BeginMap;
    }
    out << YAML::Key << p.key.substr(colon + 1) << YAML::Value;
    const std::vector<std::string>& v = p.value.items;
    switch (p.value.kind) {
      case ParameterValue::Kind::number: out << v.at(0); break;
      case ParameterValue::Kind::text: out << YAML::SingleQuoted << v.at(0); break;
      case ParameterValue::Kind::list:
        out << YAML::Flow << YAML::BeginSeq;
        for (const std::string& x : v) out << x;
        out << YAML::EndSeq;
        break;
    }
  }
  if (!section.empty()) out << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error("parameter file: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace sphtask::io
