// How the library writes JSON: documents are built as nlohmann::ordered_json (keys in insertion
// order) and written by json_text(). Internal (not installed).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "rovsmc/metrics.hpp"

namespace rovsmc::detail {

using Json = nlohmann::ordered_json;

/// `document` in the layout of nlohmann's dump(2) (one key or element per line, 2-space
/// indent, "key": value, "{}" and "[]" when empty), plus a final newline, with one difference:
/// a floating-point number is written as format_double writes it (the shortest text that reads
/// back to the same double: 50 not 50.0, 1e-05), the one number format of every rovsmc output;
/// a non-finite one as null. Invalid UTF-8 in a string is replaced (U+FFFD), never thrown.
std::string json_text(const Json& document);

/// The machine-readable metric list ("metric_schema" in metrics.json and summary.json): per
/// metric_list() entry, {"name", "unit", "shape", "components", "description"}, the components
/// named for metrics shaped like `shape` (its thruster count).
Json metric_schema_json(const Metrics& shape);

/// One metric's values in `m`: a number for a scalar, else an object keyed by its components.
Json metric_json(const MetricInfo& metric, const Metrics& m);

}  // namespace rovsmc::detail
