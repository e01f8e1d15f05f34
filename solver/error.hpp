#pragma once
// Errors: LIFTOFF_REQUIRE is always on; LIFTOFF_ASSERT only in debug builds. Both add the
// function, file and line. Input errors carry the file, line, field and offending value.
#include <stdexcept>
#include <string>

namespace liftoff {

/// A failure inside liftoff (a violated precondition, a diverging solve...).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A problem with user input. what() reads "FILE:LINE: field 'FIELD': MESSAGE".
class InputError : public Error {
 public:
  InputError(std::string file, int line, std::string field, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, field_, message_;
  int line_;
};

[[noreturn]] void fail(const char* func, const char* file, int line, const std::string& msg);

}  // namespace liftoff

#define LIFTOFF_REQUIRE(cond, msg)                                               \
  do {                                                                           \
    if (!(cond)) ::liftoff::fail(__func__, __FILE__, __LINE__, std::string(msg)); \
  } while (0)

#ifndef NDEBUG
#define LIFTOFF_ASSERT(cond, msg) LIFTOFF_REQUIRE(cond, msg)
#else
#define LIFTOFF_ASSERT(cond, msg) ((void)0)
#endif
