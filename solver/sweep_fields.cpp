// Case fields set by their dotted TOML key (solver/sweep.hpp: set_case_fields). Host-only (toml++
// does not compile under nvcc): it includes no Kokkos header.
#include <toml++/toml.h>

#include "solver/case_internal.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/sweep.hpp"
#include "solver/sweep_internal.hpp"

namespace liftoff {

using detail::kCmdLine;
using detail::to_number;
using detail::trim;

// ------------------------------------------------------------------ case fields

namespace {

/// "slider.rail[2].depth_um" (1-based, as the reader's messages count) -> toml++ path
/// "slider.rail[1].depth_um"; the parent path and the last key.
struct TomlKey {
  std::string toml_path, parent, key;
};

TomlKey toml_key(const std::string& path, const std::string& label) {
  TomlKey k;
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) throw InputError(kCmdLine, 0, label, "unclosed '[' in '" + path + "'");
      auto n = to_number(path.substr(i + 1, close - i - 1));
      if (!n || *n < 1 || *n != std::floor(*n))
        throw InputError(kCmdLine, 0, label, "array index in '" + path + "' must be 1, 2, ...");
      out += "[" + std::to_string(static_cast<long>(*n) - 1) + "]";
      i = close;
    } else {
      out += path[i];
    }
  }
  k.toml_path = out;
  const size_t dot = out.find_last_of('.');
  k.parent = dot == std::string::npos ? "" : out.substr(0, dot);
  k.key = dot == std::string::npos ? out : out.substr(dot + 1);
  if (k.key.empty() || k.key.find('[') != std::string::npos)
    throw InputError(kCmdLine, 0, label, "'" + path + "' does not name a key");
  return k;
}

std::string toml_value_text(const std::string& v, const toml::node* existing) {
  const bool is_string = existing && existing->is_string();
  if (!is_string) {
    if (to_number(v)) return v;
    if (v == "true" || v == "false") return v;
    if (!v.empty() && (v.front() == '[' || v.front() == '"')) return v;  // written as TOML
  }
  std::string q = "\"";
  for (char ch : v) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

}  // namespace

Case set_case_fields(const Case& base, const std::vector<std::string>& paths,
                     const std::vector<std::string>& values, const std::vector<std::string>& labels) {
  LIFTOFF_REQUIRE(paths.size() == values.size() && labels.size() == values.size(), "one value per path");
  if (paths.empty()) return base;
  std::vector<std::string> lines = detail::split_lines(write_case_toml(base));
  std::string label_all;
  for (size_t k = 0; k < paths.size(); ++k) label_all += (k ? ", " : "") + labels[k] + "=" + values[k];
  for (size_t k = 0; k < paths.size(); ++k) {
    const std::string& label = labels[k];
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    toml::table root;
    try {
      root = toml::parse(std::string_view(text), std::string_view("(written case)"));
    } catch (const toml::parse_error& e) {
      throw InputError(kCmdLine, 0, labels[k > 0 ? k - 1 : 0],
                       "the value made the case unreadable: " + std::string(e.description()));
    }
    const TomlKey key = toml_key(paths[k], label);
    toml::node_view<toml::node> node = root.at_path(key.toml_path);
    const std::string value_text = toml_value_text(values[k], node.node());
    const std::string new_line = key.key + " = " + value_text;
    if (node) {
      if (node.is_table() || node.is_array_of_tables())
        throw InputError(kCmdLine, 0, label, "'" + paths[k] + "' is a section, not a field");
      const int line = static_cast<int>(node.node()->source().begin.line);
      if (line < 1 || line > static_cast<int>(lines.size()) ||
          trim(lines[line - 1]).rfind(key.key, 0) != 0 || node.node()->source().end.line != node.node()->source().begin.line)
        throw InputError(kCmdLine, 0, label, "cannot set '" + paths[k] + "' (not a one-line field of the case)");
      lines[line - 1] = new_line;
      continue;
    }
    // not written (an optional field): insert it right after its section's header
    toml::node* parent = key.parent.empty() ? static_cast<toml::node*>(&root) : root.at_path(key.parent).node();
    if (!parent || !parent->is_table())
      throw InputError(kCmdLine, 0, label, "no section '" + key.parent + "' for '" + paths[k] + "'");
    const int hline = static_cast<int>(parent->source().begin.line);
    if (key.parent.empty()) {
      lines.insert(lines.begin(), new_line);
    } else {
      if (hline < 1 || hline > static_cast<int>(lines.size()) || trim(lines[hline - 1]).rfind('[', 0) != 0)
        throw InputError(kCmdLine, 0, label, "cannot set '" + paths[k] + "' (section '" + key.parent +
                                                 "' has no header in the case)");
      lines.insert(lines.begin() + hline, new_line);
    }
  }
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  try {
    Case c = parse_case_toml(text, base.source_file.empty() ? "(case)" : base.source_file);
    c.source_file = base.source_file;
    return c;
  } catch (const InputError& e) {
    // name the --set that the reader refused (the field is the dotted key it names)
    std::string lab = label_all;
    for (size_t k = 0; k < paths.size(); ++k) {
      const TomlKey key = toml_key(paths[k], labels[k]);
      if (e.field().find(key.key) != std::string::npos) lab = labels[k] + "=" + values[k];
    }
    throw InputError(kCmdLine, 0, lab,
                     "the case reader refused it: field '" + e.field() + "': " + e.message());
  }
}

}  // namespace liftoff
