#include "solver/error.hpp"

namespace liftoff {

static std::string format_input_error(const std::string& file, int line, const std::string& field,
                                      const std::string& message) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) s += "field '" + field + "': ";
  return s + message;
}

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : Error(format_input_error(file, line, field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      message_(std::move(message)),
      line_(line) {}

void fail(const char* func, const char* file, int line, const std::string& msg) {
  throw Error(msg + " [in " + func + " at " + file + ":" + std::to_string(line) + "]");
}

}  // namespace liftoff
