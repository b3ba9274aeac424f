/// @file cache_key.cc
/// @brief model_input_key() from the declared entries of the case.

#include "mesowall/compare/pipeline/cache_key.h"

#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/compare/parameters/parameter_file.h"

namespace mesowall::compare {

std::string model_input_key(const Case& c, Model m) {
  Case bound = c; // the entry list binds fields by reference; the value writer only reads them
  const auto entries = [&bound](parameters::Entries& e) { parameters::entries_of(e, bound); };
  return to_string(m) + "\n" + parameters::entry_values(entries, m);
}

} // namespace mesowall::compare
