#pragma once
/// @file summary.h
/// @brief A tiny JSON writer (no external library: string escaping, NaN/inf as null) and the
/// summary.json of one case run (conventions §6).

#include <sstream>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Streaming JSON writer with indentation. Usage: begin_object(); key("a"); value(1.0); ...
/// end_object(); str(). Keys and string values are escaped (", \, control characters as \uXXXX);
/// non-finite numbers are written as null.
class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// The key of the next value (inside an object).
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double x);
  JsonWriter& value(long x);
  JsonWriter& value(int x) { return value(static_cast<long>(x)); }
  JsonWriter& value(bool b);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& null();
  /// An array of numbers on one line.
  JsonWriter& value(const std::vector<double>& v);
  JsonWriter& value(const std::vector<int>& v);
  /// The document so far.
  std::string str() const { return out_.str(); }

  /// `s` as a JSON string literal, quotes included.
  static std::string escape(const std::string& s);

 private:
  void before_value();
  void newline();
  std::ostringstream out_;
  std::vector<bool> first_; ///< per open container: nothing written yet
  std::vector<bool> is_object_;
  bool after_key_ = false;
};

/// Writes text to path atomically (path + ".tmp", then rename); throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace mesowall::compare
