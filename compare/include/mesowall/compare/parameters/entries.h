#pragma once
/// @file entries.h
/// @brief The one list of a configuration struct's case-file entries.
///
/// Each struct has one function `entries_of(Entries&, Struct&)` (case_parameters.h) that names
/// every entry once: its subsection, name, default, pattern with unit, documentation, the field
/// it fills and the models that read it. Visitors walk that list to declare the entries in a
/// dealii::ParameterHandler (the step-44 `declare_parameters`), to read a parsed file into the
/// struct (`parse_parameters`), and to write the values a model's result depends on (the result
/// cache key). A new entry is one more line in that function; nothing else lists it.

#include "mesowall/common/text.h"
#include "mesowall/compare/parameters/patterns.h"

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::compare {

enum class Model;

namespace parameters {

/// A set of models (bit k: the model with underlying value k): the models whose result depends on
/// an entry.
using ModelSet = unsigned;
/// The set holding the given models.
ModelSet models(std::initializer_list<Model> list);
/// No model reads the entry (names, tolerances of the comparison).
constexpr ModelSet no_model = 0u;
/// Every model.
constexpr ModelSet every_model = ~0u;
/// True if m is in s.
bool contains(ModelSet s, Model m);

/// The walk over a struct's entries. Derived visitors see each entry through visit().
class Entries {
 public:
  /// What is declared about an entry.
  struct Info {
    std::string path; ///< subsection path "a/b"; "" at top level
    std::string name;
    std::string default_value;
    std::shared_ptr<const dealii::Patterns::PatternBase> pattern;
    std::string doc;
    ModelSet readers = every_model;
    /// "path/name" (name alone at top level): the name in the error messages.
    std::string qualified() const { return path.empty() ? name : path + "/" + name; }
  };
  /// Access to the bound field: its value as canonical text (project units, full precision) and
  /// the conversion of a file value (already matched by the pattern) into the field; read()
  /// throws std::invalid_argument with the reason when the value is not acceptable.
  struct Field {
    std::function<std::string()> text;
    std::function<void(const std::string&)> read;
  };

  virtual ~Entries() = default;

  /// The entries that follow are in subsection `path` ("" top level, "a/b" nested) and are read
  /// by `readers`.
  void section(const std::string& path, ModelSet readers = every_model);

  /// A quantity with a unit (QuantityPattern); the field holds it in the project unit.
  void quantity(const std::string& name, double& x, const QuantityPattern& pattern,
                const std::string& default_value, const std::string& doc);
  /// Same, with the pattern's keyword (e.g. "default", "free") standing for keyword_value.
  void quantity(const std::string& name, double& x, const QuantityPattern& pattern,
                double keyword_value, const std::string& default_value, const std::string& doc);
  /// An integer in [min, max].
  void integer(const std::string& name, int& x, int min, int max, const std::string& default_value,
               const std::string& doc);
  /// A long integer in [min, max].
  void integer(const std::string& name, long& x, long min, long max,
               const std::string& default_value, const std::string& doc);
  /// true | false (also yes | no).
  void boolean(const std::string& name, bool& x, const std::string& default_value,
               const std::string& doc);
  /// Free text.
  void text(const std::string& name, std::string& x, const std::string& default_value,
            const std::string& doc);
  /// One of named options, stored as an enum (or any copyable value).
  template <class E>
  void selection(const std::string& name, E& x,
                 const std::vector<std::pair<std::string, E>>& options,
                 const std::string& default_value, const std::string& doc);
  /// Any other entry: its pattern and its own field access.
  void entry(const std::string& name, std::shared_ptr<const dealii::Patterns::PatternBase> pattern,
             const std::string& default_value, const std::string& doc, Field field);

 protected:
  virtual void visit(const Info& info, const Field& field) = 0;

 private:
  std::string path_;
  ModelSet readers_ = every_model;
};

/// 17 significant digits: equal text, equal double.
std::string full_precision(double x);

/// "a|b|c" of the option names.
std::string selection_names(const std::vector<std::string>& names);

template <class E>
void Entries::selection(const std::string& name, E& x,
                        const std::vector<std::pair<std::string, E>>& options,
                        const std::string& default_value, const std::string& doc) {
  std::vector<std::string> names;
  for (const auto& o : options)
    names.push_back(o.first);
  Field f;
  f.text = [&x, options]() {
    for (const auto& o : options)
      if (o.second == x)
        return o.first;
    return std::string("?");
  };
  f.read = [&x, options, names](const std::string& v) {
    for (const auto& o : options)
      if (o.first == v) {
        x = o.second;
        return;
      }
    throw std::invalid_argument("must be one of " + selection_names(names));
  };
  entry(name, std::make_shared<dealii::Patterns::Selection>(selection_names(names)), default_value,
        doc, std::move(f));
}

} // namespace parameters
} // namespace mesowall::compare
