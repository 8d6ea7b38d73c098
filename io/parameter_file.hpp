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

// A parameter as the emitter writes it: a number (as its shortest exact text, or inf), a text
// (always quoted, so that a name such as 1.5 or yes stays a text for every YAML reader), or a
// flow list of numbers.
struct ParameterValue {
  enum class Kind { number, text, list } kind = Kind::number;
  std::vector<std::string> items;  // one for a number or a text
};

struct EmittedParameter {
  std::string key;  // "Section:name"; a section's keys are consecutive
  ParameterValue value;
};

// A parameter file (yaml-cpp's emitter) that read_parameter_text reads back to the same entries:
// the comment on top, then one block map per section.
std::string emit_parameters(const std::string& comment, const std::vector<EmittedParameter>& parameters);

}  // namespace sphtask::io
