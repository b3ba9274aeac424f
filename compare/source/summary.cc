/// @file summary.cc
/// @brief JsonWriter and atomic file writing.

#include "mesowall/compare/summary.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace mesowall::compare {

std::string JsonWriter::escape(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
    case '"':
      o += "\\\"";
      break;
    case '\\':
      o += "\\\\";
      break;
    case '\n':
      o += "\\n";
      break;
    case '\r':
      o += "\\r";
      break;
    case '\t':
      o += "\\t";
      break;
    case '\b':
      o += "\\b";
      break;
    case '\f':
      o += "\\f";
      break;
    default:
      if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        o += buf;
      } else {
        o += static_cast<char>(c); // UTF-8 bytes pass through unchanged
      }
    }
  }
  return o + "\"";
}

void JsonWriter::newline() {
  out_ << '\n' << std::string(2 * first_.size(), ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (is_object_.back())
      throw std::logic_error("JsonWriter: value inside an object needs a key");
    if (!first_.back())
      out_ << ',';
    first_.back() = false;
    newline();
  }
}

JsonWriter& JsonWriter::key(const std::string& k) {
  if (first_.empty() || !is_object_.back())
    throw std::logic_error("JsonWriter: key outside an object");
  if (!first_.back())
    out_ << ',';
  first_.back() = false;
  newline();
  out_ << escape(k) << ": ";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ << '{';
  first_.push_back(true);
  is_object_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  const bool empty = first_.back();
  first_.pop_back();
  is_object_.pop_back();
  if (!empty)
    newline();
  out_ << '}';
  if (first_.empty())
    out_ << '\n';
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ << '[';
  first_.push_back(true);
  is_object_.push_back(false);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  const bool empty = first_.back();
  first_.pop_back();
  is_object_.pop_back();
  if (!empty)
    newline();
  out_ << ']';
  return *this;
}

namespace {
std::string number(double x) {
  if (!std::isfinite(x))
    return "null";
  std::ostringstream o;
  o << std::setprecision(std::numeric_limits<double>::max_digits10) << x;
  return o.str();
}
} // namespace

JsonWriter& JsonWriter::value(double x) {
  before_value();
  out_ << number(x);
  return *this;
}
JsonWriter& JsonWriter::value(long x) {
  before_value();
  out_ << x;
  return *this;
}
JsonWriter& JsonWriter::value(bool b) {
  before_value();
  out_ << (b ? "true" : "false");
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& s) {
  before_value();
  out_ << escape(s);
  return *this;
}
JsonWriter& JsonWriter::null() {
  before_value();
  out_ << "null";
  return *this;
}
JsonWriter& JsonWriter::value(const std::vector<double>& v) {
  before_value();
  out_ << '[';
  for (std::size_t i = 0; i < v.size(); ++i)
    out_ << (i ? ", " : "") << number(v[i]);
  out_ << ']';
  return *this;
}
JsonWriter& JsonWriter::value(const std::vector<int>& v) {
  before_value();
  out_ << '[';
  for (std::size_t i = 0; i < v.size(); ++i)
    out_ << (i ? ", " : "") << v[i];
  out_ << ']';
  return *this;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out)
      throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out)
      throw std::runtime_error("error while writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

} // namespace mesowall::compare
