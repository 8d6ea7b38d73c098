#pragma once
// Parameter files: SWIFT-style YAML with one level of sections ("SPH:", "TimeIntegration:", ...),
// read into flat "Section:key" entries. io/ only parses; the engine knows which keys exist.
#include <string>
#include <vector>

namespace sphtask::io {

struct ParameterEntry {
  std::string key;                  // "Section:name"
  std::vector<std::string> values;  // one for a scalar, several for a list [a, b, c]
  int line = 0;                     // 1-based line in the file, 0 for overrides
};

// Throws InputError ("file: line N: ...") for unreadable files, YAML syntax errors, values that are
// maps (nesting deeper than sections), and keys given twice.
std::vector<ParameterEntry> read_parameter_file(const std::string& path);
// The same from YAML text; `source` names it in messages.
std::vector<ParameterEntry> read_parameter_text(const std::string& text, const std::string& source);

// "Section:key=value" or "Section:key=[a, b]" from the command line; throws InputError if malformed.
ParameterEntry parse_override(const std::string& text);

}  // namespace sphtask::io
