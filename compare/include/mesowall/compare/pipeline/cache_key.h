#pragma once
/// @file cache_key.h
/// @brief The key under which a model's result is reused: equal keys, equal inputs.

#include "mesowall/compare/case.h"

#include <string>

namespace mesowall::compare {

/// The model's name and the value of every case entry the model reads (the entries declared
/// with that model among their readers, parameters/case_parameters.cc), at full precision: two
/// cases with equal keys give the model equal inputs, so its result can be reused. An entry added
/// to the schema is in the key of every model it names, with nothing else to edit.
std::string model_input_key(const Case& c, Model m);

} // namespace mesowall::compare
