/// @file entries.cc
/// @brief The typed entries of Entries: each one a pattern plus its field access.

#include "mesowall/compare/parameters/entries.h"

#include "mesowall/common/text.h"

#include "mesowall/compare/case.h"

#include <iomanip>
#include <sstream>

namespace mesowall::compare::parameters {

namespace P = dealii::Patterns;

ModelSet models(std::initializer_list<Model> list) {
  ModelSet s = 0;
  for (Model m : list)
    s |= 1u << static_cast<unsigned>(m);
  return s;
}

bool contains(ModelSet s, Model m) {
  return (s >> static_cast<unsigned>(m)) & 1u;
}

std::string selection_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : "|") + n;
  return s;
}

std::string full_precision(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

void Entries::section(const std::string& path, ModelSet readers) {
  path_ = path;
  readers_ = readers;
}

void Entries::entry(const std::string& name, std::shared_ptr<const P::PatternBase> pattern,
                    const std::string& default_value, const std::string& doc, Field field) {
  visit(Info{path_, name, default_value, std::move(pattern), doc, readers_}, field);
}

void Entries::quantity(const std::string& name, double& x, const QuantityPattern& pattern,
                       const std::string& default_value, const std::string& doc) {
  auto p = std::make_shared<QuantityPattern>(pattern);
  entry(name, p, default_value, doc,
        Field{[&x] { return full_precision(x); },
              [&x, p](const std::string& v) { x = p->convert(v); }});
}

void Entries::quantity(const std::string& name, double& x, const QuantityPattern& pattern,
                       double keyword_value, const std::string& default_value,
                       const std::string& doc) {
  auto p = std::make_shared<QuantityPattern>(pattern);
  entry(name, p, default_value, doc,
        Field{[&x] { return full_precision(x); },
              [&x, p, keyword_value](const std::string& v) {
                x = v == p->keyword() ? keyword_value : p->convert(v);
              }});
}

void Entries::integer(const std::string& name, int& x, int min, int max,
                      const std::string& default_value, const std::string& doc) {
  entry(
      name, std::make_shared<P::Integer>(min, max), default_value, doc,
      Field{[&x] { return std::to_string(x); }, [&x](const std::string& v) { x = std::stoi(v); }});
}

void Entries::integer(const std::string& name, long& x, long min, long max,
                      const std::string& default_value, const std::string& doc) {
  entry(
      name, std::make_shared<P::Integer>(static_cast<int>(min), static_cast<int>(max)),
      default_value, doc,
      Field{[&x] { return std::to_string(x); }, [&x](const std::string& v) { x = std::stol(v); }});
}

void Entries::boolean(const std::string& name, bool& x, const std::string& default_value,
                      const std::string& doc) {
  entry(name, std::make_shared<P::Bool>(), default_value, doc,
        Field{[&x] { return std::string(x ? "true" : "false"); },
              [&x](const std::string& v) { x = v == "true" || v == "yes"; }});
}

void Entries::text(const std::string& name, std::string& x, const std::string& default_value,
                   const std::string& doc) {
  entry(name, std::make_shared<P::Anything>(), default_value, doc,
        Field{[&x] { return x; }, [&x](const std::string& v) { x = v; }});
}

} // namespace mesowall::compare::parameters
