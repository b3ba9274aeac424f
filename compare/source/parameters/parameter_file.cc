/// @file parameter_file.cc
/// @brief The declaring, reading and value-writing visitors of a schema, and deal.II's parse of a
/// case file with the line of every entry.
///
/// Lines: deal.II's parser reads the text line by line through a stream buffer that hands out one
/// line at a time, and every declared entry has an action (ParameterHandler::add_action) that
/// records the line the buffer is on when deal.II sets the entry. deal.II's own exceptions give
/// the line of a grammar problem; the subsection open at that line is asked of deal.II too, by
/// parsing the text up to that line again with a probe entry in every subsection.

#include "mesowall/compare/parameters/parameter_file.h"

#include "mesowall/compare/case.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <regex>
#include <set>
#include <sstream>

namespace mesowall::compare::parameters {

/// The entry whose value last failed to match its pattern, and that value.
struct Mismatch {
  std::string entry, value;
  const dealii::Patterns::PatternBase* pattern = nullptr;
};

namespace {

namespace P = dealii::Patterns;

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::istringstream s(path);
  std::string p;
  while (std::getline(s, p, '/'))
    parts.push_back(p);
  return parts;
}

/// Collects the declared entries.
class Declaration : public Entries {
 public:
  std::vector<Info> entries;

 protected:
  void visit(const Info& info, const Field&) override { entries.push_back(info); }
};

/// Hands out the text one line per underflow, so that `lines` is the line deal.II is reading.
class LineBuffer : public std::streambuf {
 public:
  explicit LineBuffer(const std::string& text)
      : text_(text) {}
  int lines = 0;

 protected:
  int_type underflow() override {
    if (pos_ >= text_.size())
      return traits_type::eof();
    auto end = text_.find('\n', pos_);
    end = end == std::string::npos ? text_.size() : end + 1;
    line_ = text_.substr(pos_, end - pos_);
    pos_ = end;
    ++lines;
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(line_[0]);
  }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  std::string line_;
};

class RecordingPattern : public P::PatternBase {
 public:
  RecordingPattern(std::string entry, std::shared_ptr<const P::PatternBase> inner,
                   std::shared_ptr<Mismatch> slot)
      : entry_(std::move(entry))
      , inner_(std::move(inner))
      , slot_(std::move(slot)) {}
  bool match(const std::string& v) const override {
    if (inner_->match(v))
      return true;
    *slot_ = Mismatch{entry_, v, inner_.get()};
    return false;
  }
  std::string description(const OutputStyle style) const override {
    return inner_->description(style);
  }
  std::unique_ptr<P::PatternBase> clone() const override {
    return std::make_unique<RecordingPattern>(*this);
  }

 private:
  std::string entry_;
  std::shared_ptr<const P::PatternBase> inner_;
  std::shared_ptr<Mismatch> slot_;
};

/// An entry set twice (thrown by the line-recording action).
struct SetTwice {
  std::string entry, value;
  int line, first_line;
};

/// Line `n` (1-based) of the text.
std::string line_of(const std::string& text, int n) {
  std::istringstream in(text);
  std::string l;
  for (int k = 1; k <= n && std::getline(in, l); ++k)
    if (k == n)
      return l;
  return "";
}

int count_lines(const std::string& text) {
  int n = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return n + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

const char* probe_name = "mesowall subsection probe";

/// The subsection open at the start of line `line` of the text, as deal.II's parser sees it
/// ("a/b"; "" at top level).
std::string subsection_at(const std::vector<Entries::Info>& entries, const std::string& text,
                          int line) {
  dealii::ParameterHandler prm;
  std::string found;
  std::set<std::string> paths{""};
  for (const auto& e : entries) {
    std::string p = e.path;
    paths.insert(p);
    const auto parts = split_path(e.path);
    for (const auto& s : parts)
      prm.enter_subsection(s);
    prm.declare_entry(e.name, "", P::Anything());
    for (std::size_t k = 0; k < parts.size(); ++k)
      prm.leave_subsection();
  }
  for (const auto& p : paths) {
    const auto parts = split_path(p);
    for (const auto& s : parts)
      prm.enter_subsection(s);
    prm.declare_entry(probe_name, "", P::Anything());
    prm.add_action(probe_name, [&found, p](const std::string& v) {
      if (v == "probe")
        found = p;
    });
    for (std::size_t k = 0; k < parts.size(); ++k)
      prm.leave_subsection();
  }
  std::ostringstream head;
  std::istringstream in(text);
  std::string l;
  for (int k = 1; k < line && std::getline(in, l); ++k)
    head << l << '\n';
  head << "set " << probe_name << " = probe\n";
  try {
    std::istringstream s(head.str());
    prm.parse_input(s, "", "", false);
  } catch (...) {
    // the open subsections are not closed: expected; the probe has reported already
  }
  return found;
}

std::string join(const std::string& path, const std::string& name) {
  return path.empty() ? name : path + "/" + name;
}

std::string last_component(const std::string& path) {
  const auto k = path.rfind('/');
  return k == std::string::npos ? path : path.substr(k + 1);
}

} // namespace

std::vector<Entries::Info> declared_entries(const Schema& schema) {
  Declaration d;
  schema(d);
  return d.entries;
}

ParameterFile::ParameterFile(const Schema& schema)
    : entries_(declared_entries(schema)) {}

namespace {

/// The CaseError of an exception of deal.II's parser at `line` (the line the buffer was on).
CaseError grammar_error(const dealii::ExceptionBase& e, const std::vector<Entries::Info>& entries,
                        const std::string& text, const std::string& file, int line, int n_lines) {
  std::ostringstream o;
  e.print_info(o);
  const std::string msg = o.str();
  std::smatch mt;
  if (std::regex_search(msg, mt, std::regex("Line <(\\d+)>")))
    line = std::stoi(mt[1]);
  const std::string here = subsection_at(entries, text, line);
  const std::string raw = trim(line_of(text, line));
  const auto has = [&msg](const char* s) { return msg.find(s) != std::string::npos; };
  if (std::regex_search(msg, mt, std::regex("No entry with name <(.*)> was declared"))) {
    const auto eq = raw.find('=');
    return CaseError(file, line, join(here, mt[1]),
                     here.empty() ? "unknown entry at top level"
                                  : "unknown entry in subsection '" + here + "'",
                     eq == std::string::npos ? std::string() : trim(raw.substr(eq + 1)));
  }
  if (std::regex_search(msg, mt, std::regex("no such subsection to be entered: (.*)"))) {
    std::string path = trim(mt[1]);
    std::replace(path.begin(), path.end(), '.', '/');
    return CaseError(file, line, path, "unknown subsection", last_component(path));
  }
  if (has("Invalid format of 'set'"))
    return CaseError(file, line, join(here, trim(raw.substr(std::min<std::size_t>(3, raw.size())))),
                     "missing '=' and value", "");
  if (has("no subsection to leave"))
    return CaseError(file, line, "end", "'end' without an open subsection", raw);
  if (has("Invalid content after 'end'"))
    return CaseError(file, line, here, "unexpected text after 'end'", raw);
  if (has("unequal numbers of 'subsection' and 'end'")) {
    const std::string open = subsection_at(entries, text, n_lines + 1);
    return CaseError(file, n_lines, open.empty() ? "end" : open,
                     "subsection not closed by 'end' before the end of the file",
                     last_component(open));
  }
  if (has("could not be parsed"))
    return CaseError(file, line, here.empty() ? "-" : here,
                     "cannot parse line (expected subsection, set or end)", raw);
  return CaseError(file, line, here.empty() ? "-" : here,
                   "rejected by the parameter parser: " +
                       trim(std::regex_replace(msg, std::regex("\\s+"), " ")),
                   raw);
}

/// Why a value does not match its pattern.
std::string mismatch_reason(const Mismatch& m) {
  if (auto qp = dynamic_cast<const QuantityPattern*>(m.pattern))
    return qp->explain(m.value);
  if (trim(m.value).empty())
    return "missing value";
  return "does not match " + (m.pattern ? m.pattern->description(P::PatternBase::Text) : "");
}

} // namespace

void ParameterFile::declare(const std::shared_ptr<Mismatch>& mismatch) {
  for (const auto& e : entries_) {
    const auto parts = split_path(e.path);
    for (const auto& s : parts)
      prm_.enter_subsection(s);
    const std::string q = e.qualified();
    prm_.declare_entry(e.name, e.default_value, RecordingPattern(q, e.pattern, mismatch), e.doc);
    prm_.add_action(e.name, [this, q](const std::string& value) {
      if (!current_line_)
        return; // the action's first call, with the default
      const int line = *current_line_;
      if (auto it = set_.find(q); it != set_.end())
        throw SetTwice{q, value, line, it->second.line};
      set_[q] = Where{line, value};
    });
    for (std::size_t k = 0; k < parts.size(); ++k)
      prm_.leave_subsection();
  }
}

void ParameterFile::parse(const std::string& text, const std::string& file) {
  file_ = file;
  n_lines_ = count_lines(text);
  auto mismatch = std::make_shared<Mismatch>();
  declare(mismatch);
  LineBuffer buffer(text);
  std::istream in(&buffer);
  struct Tracking { // the actions record lines during this parse only
    const int*& p;
    Tracking(const int*& p_, const int* line)
        : p(p_) {
      p = line;
    }
    ~Tracking() { p = nullptr; }
  } tracking(current_line_, &buffer.lines);
  try {
    prm_.parse_input(in, file, "", false);
  } catch (const SetTwice& e) {
    throw CaseError(file, e.line, e.entry,
                    "set twice (first on line " + std::to_string(e.first_line) + ")", e.value);
  } catch (const dealii::ParameterHandler::ExcInvalidEntryForPattern&) {
    throw CaseError(file, buffer.lines, mismatch->entry, mismatch_reason(*mismatch),
                    mismatch->value);
  } catch (const dealii::ExceptionBase& e) {
    throw grammar_error(e, entries_, text, file, buffer.lines, n_lines_);
  }
}

namespace {

/// Reads the parsed values into the bound fields.
class Reading : public Entries {
 public:
  Reading(dealii::ParameterHandler& prm, const ParameterFile& file)
      : prm_(prm)
      , file_(file) {}

 protected:
  void visit(const Info& info, const Field& field) override {
    const std::string v = trim(prm_.get(split_path(info.path), info.name));
    try {
      field.read(v);
    } catch (const std::invalid_argument& e) {
      throw file_.error(info.qualified(), e.what());
    }
  }

 private:
  dealii::ParameterHandler& prm_;
  const ParameterFile& file_;
};

/// Writes "path/name=value" of the entries a model reads.
class Values : public Entries {
 public:
  explicit Values(Model m)
      : model_(m) {}
  std::ostringstream out;

 protected:
  void visit(const Info& info, const Field& field) override {
    if (contains(info.readers, model_))
      out << info.qualified() << '=' << field.text() << '\n';
  }

 private:
  Model model_;
};

} // namespace

void ParameterFile::read(const Schema& bound) const {
  Reading r(prm_, *this);
  bound(r);
}

CaseError ParameterFile::error(const std::string& q, const std::string& problem) const {
  if (auto it = set_.find(q); it != set_.end())
    return CaseError(file_, it->second.line, q, problem, it->second.value);
  for (const auto& e : entries_)
    if (e.qualified() == q)
      return CaseError(file_, 0, q, problem, e.default_value + " (default)");
  return CaseError(file_, 0, q, problem, "");
}

std::string template_text(const Schema& schema, const std::string& header) {
  const auto entries = declared_entries(schema);
  // subsection paths in order of first appearance, each with its entries
  std::vector<std::string> paths;
  for (const auto& e : entries)
    for (std::string p = e.path;; p = p.substr(0, p.rfind('/'))) {
      if (std::find(paths.begin(), paths.end(), p) == paths.end())
        paths.push_back(p);
      if (p.find('/') == std::string::npos)
        break;
    }
  if (std::find(paths.begin(), paths.end(), "") == paths.end())
    paths.insert(paths.begin(), "");
  std::ostringstream o;
  std::istringstream h(header);
  for (std::string l; std::getline(h, l);)
    o << "# " << l << "\n";
  std::function<void(const std::string&, int)> print = [&](const std::string& path, int depth) {
    const std::string ind(2 * depth, ' ');
    for (const auto& e : entries)
      if (e.path == path)
        o << ind << "# " << e.doc << "\n"
          << ind << "#   " << e.pattern->description(P::PatternBase::Text) << "\n"
          << ind << "set " << e.name << " = " << e.default_value << "\n";
    for (const auto& p : paths) {
      const bool child = path.empty() ? (!p.empty() && p.find('/') == std::string::npos)
                                      : (p.rfind(path + "/", 0) == 0 &&
                                         p.find('/', path.size() + 1) == std::string::npos);
      if (!child)
        continue;
      o << "\n" << ind << "subsection " << last_component(p) << "\n";
      print(p, depth + 1);
      o << ind << "end\n";
    }
  };
  print("", 0);
  return o.str();
}

std::string entry_values(const Schema& bound, Model m) {
  Values v(m);
  bound(v);
  return v.out.str();
}

std::string peek_entry(const std::string& text, const std::string& path, const std::string& name) {
  dealii::ParameterHandler prm;
  const auto parts = split_path(path);
  for (const auto& s : parts)
    prm.enter_subsection(s);
  prm.declare_entry(name, "", P::Anything());
  for (std::size_t k = 0; k < parts.size(); ++k)
    prm.leave_subsection();
  try {
    std::istringstream in(text);
    prm.parse_input(in, "", "", true);
  } catch (...) {
    return "";
  }
  return trim(prm.get(parts, name));
}

} // namespace mesowall::compare::parameters
