#pragma once
/// @file parameter_file.h
/// @brief A case file read with dealii::ParameterHandler: the declared entries of one schema,
/// deal.II's own .prm parser, and the line on which each entry was set, so that every problem
/// (grammar, unknown entry, pattern, an entry set twice, a physical inconsistency found later)
/// is a CaseError "<file>:<line>: entry '<entry>': <problem> (value '<value>')".

#include "mesowall/compare/parameters/entries.h"

#include <deal.II/base/parameter_handler.h>

#include <map>
#include <string>
#include <vector>

namespace mesowall::compare::parameters {

struct Mismatch;

/// The entries of a schema walked over a scratch object (e.g. `[](Entries& e) { Case c;
/// entries_of(e, c); }`) or bound to a target.
using Schema = std::function<void(Entries&)>;

/// The declared entries of a schema, in declaration order.
std::vector<Entries::Info> declared_entries(const Schema& schema);

/// One parsed case file.
class ParameterFile {
 public:
  /// Declares every entry of the schema in the handler.
  explicit ParameterFile(const Schema& schema);

  /// Parses the text with ParameterHandler::parse_input (once per object); file names the
  /// messages. Throws CaseError on the first problem (nothing is read into any struct then).
  void parse(const std::string& text, const std::string& file);
  /// Reads the parsed values into the fields the schema binds (the same entry list, bound to the
  /// target); a value a field refuses throws CaseError at its line.
  void read(const Schema& bound) const;

  /// The error for entry q ("path/name"): at the line where it was set with the value written
  /// there, or at line 0 with the default marked "(default)" when the file does not set it.
  CaseError error(const std::string& q, const std::string& problem) const;
  /// True if the file sets entry q.
  bool is_set(const std::string& q) const { return set_.count(q) > 0; }
  /// The file name given to parse().
  const std::string& file() const { return file_; }
  /// The number of lines of the parsed text.
  int n_lines() const { return n_lines_; }

  /// The declared entries (declaration order).
  const std::vector<Entries::Info>& entries() const { return entries_; }

 private:
  struct Where {
    int line = 0;
    std::string value;
  };
  /// Declares the entries with a pattern that reports a mismatch and a line-recording action.
  void declare(const std::shared_ptr<Mismatch>& mismatch);
  std::vector<Entries::Info> entries_;
  mutable dealii::ParameterHandler prm_;
  std::map<std::string, Where> set_;
  std::string file_;
  int n_lines_ = 0;
  const int* current_line_ = nullptr; ///< the line deal.II is reading, during parse()
};

/// A documented .prm of every entry of the schema at its default, nested by subsection, in
/// declaration order (what `mesowall template` prints); header lines are written first as
/// comments.
std::string template_text(const Schema& schema, const std::string& header);

/// "path/name=value" lines of every entry that a model in `readers` reads, with the values of
/// the fields the schema binds (canonical text: project units, 17 digits).
std::string entry_values(const Schema& bound, Model m);

/// The value of top-level or nested entry `path/name` of a .prm text, read by deal.II with every
/// other entry skipped, or "" when the text does not set it or does not parse.
std::string peek_entry(const std::string& text, const std::string& path, const std::string& name);

} // namespace mesowall::compare::parameters
