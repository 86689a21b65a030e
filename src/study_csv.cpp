// The study's runs.csv: written from typed runs, and read back by column name (study merge of
// shards written on other machines), with every field checked.
#include <algorithm>
#include <cassert>
#include <charconv>
#include <map>
#include <span>

#include "rovsmc/output_file.hpp"
#include "rovsmc/study.hpp"

namespace rovsmc {

namespace {

// The columns before the value columns, and between them and the metrics.
constexpr const char* kSampleColumn = "sample";
constexpr std::array<const char*, 3> kRunColumns{"controller", "status", "reason"};

std::string sanitize(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    if (c == '"') c = '\'';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// A number as append_double writes it (shortest round trip; nan, inf, -inf), the whole field.
bool parse_number(const std::string& text, double& value) {
  const char* const end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  return !text.empty() && result.ec == std::errc() && result.ptr == end;
}

// Where each column of the study's runs.csv is in a file's header; throws if one is missing,
// repeated or unknown.
std::vector<std::size_t> column_positions(const std::vector<std::string>& expected,
                                          const std::vector<std::string>& header,
                                          const std::string& where) {
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (std::find(expected.begin(), expected.end(), header[i]) == expected.end()) {
      throw StudyError(where + "unknown column '" + header[i] +
                       "' (a runs.csv of another study, or of another rovsmc version?)");
    }
    if (!position.emplace(header[i], i).second) {
      throw StudyError(where + "column '" + header[i] + "' appears twice");
    }
  }
  std::vector<std::size_t> positions;
  for (const std::string& name : expected) {
    const auto it = position.find(name);
    if (it == position.end()) {
      throw StudyError(where + "no column '" + name +
                       "' (a runs.csv of another study, or of another rovsmc version?)");
    }
    positions.push_back(it->second);
  }
  return positions;
}

// One body row, its fields in the order of runs_csv_columns(study) (already checked in number).
StudyRun read_run(const Study& study, const std::vector<std::string>& field,
                  const std::vector<std::string>& columns, const std::string& where) {
  const auto bad = [&](std::size_t column, const std::string& what) {
    return StudyError(where + "column '" + columns[column] + "' is '" + field[column] + "'; " +
                      what);
  };
  StudyRun run;
  const char* const end = field[0].data() + field[0].size();
  const auto parsed = std::from_chars(field[0].data(), end, run.sample);
  if (field[0].empty() || parsed.ec != std::errc() || parsed.ptr != end || run.sample < 0 ||
      run.sample >= study.total_samples()) {
    throw bad(0, "allowed: an integer 0.." + std::to_string(study.total_samples() - 1));
  }
  const std::size_t values = study.value_columns().size();
  // The values typed once, here: a number where the field is one, as the sample ran with it.
  for (std::size_t v = 1; v <= values; ++v) run.values.push_back(study_value(field[v]));
  std::size_t k = 1 + values;
  run.controller = field[k];
  if (std::find(study.controllers.begin(), study.controllers.end(), run.controller) ==
      study.controllers.end()) {
    throw bad(k, "not a controller of the study");
  }
  const std::optional<StudyRun::Status> status = parse_status(field[++k]);
  if (!status) throw bad(k, "allowed: ok, diverged, failed, interrupted");
  run.status = *status;
  run.reason = field[++k];
  const std::size_t first_metric = k + 1;
  const bool ok = run.status == StudyRun::Status::kOk;
  const Metrics shape = metrics_shape(study);
  // An ok run's thruster count: the numbers of the first per-thruster metric, the rest of its
  // thruster_columns() fields empty (a vehicle with fewer thrusters than the study's largest).
  if (ok) {
    std::size_t j = first_metric;
    for (const MetricInfo& metric : metric_list()) {
      if (metric.reported_in != nullptr) continue;  // not a runs.csv column (metric_columns)
      const std::size_t count = metric.values(shape).size();
      if (metric.shape == MetricShape::kPerThruster) {
        std::size_t given = 0;
        while (given < count && !field[j + given].empty()) ++given;
        if (given == 0) throw bad(j, "allowed: a number (or nan, inf, -inf)");
        run.metrics.thruster_count = static_cast<int>(given);
        break;
      }
      j += count;
    }
  }
  k = first_metric;
  for (const MetricInfo& metric : metric_list()) {
    if (metric.reported_in != nullptr) continue;  // not a runs.csv column (metric_columns)
    const std::span<double> run_values = metric.values(run.metrics);
    for (std::size_t i = 0; i < metric.values(shape).size(); ++i, ++k) {
      if (!ok) {
        if (!field[k].empty()) throw bad(k, "allowed: empty, as the run is not ok");
      } else if (i >= run_values.size()) {
        if (!field[k].empty()) {
          throw bad(k, "allowed: empty, past the run's " + std::to_string(run_values.size()) +
                           " thrusters (the numbers its first per-thruster metric gives)");
        }
      } else if (!parse_number(field[k], run_values[i])) {
        throw bad(k, "allowed: a number (or nan, inf, -inf)");
      }
    }
  }
  return run;
}

}  // namespace

std::vector<std::string> runs_csv_columns(const Study& study) {
  std::vector<std::string> columns{kSampleColumn};
  for (const std::string& c : study.value_columns()) columns.push_back(c);
  columns.insert(columns.end(), kRunColumns.begin(), kRunColumns.end());
  for (const std::string& m : metric_columns(metrics_shape(study))) columns.push_back(m);
  return columns;
}

Metrics metrics_shape(const Study& study) {
  Metrics shape;
  shape.thruster_count = study.thruster_columns();
  return shape;
}

std::vector<std::optional<double>> metric_fields(const Study& study, const StudyRun& run) {
  const Metrics shape = metrics_shape(study);
  const bool ok = run.status == StudyRun::Status::kOk;
  std::vector<std::optional<double>> fields;
  for (const MetricInfo& metric : metric_list()) {
    if (metric.reported_in != nullptr) continue;  // not a runs.csv column (metric_columns)
    const std::span<const double> values = metric.values(run.metrics);
    const std::size_t columns = metric.values(shape).size();
    assert(!ok || values.size() <= columns);  // run_sample fails a vehicle with more thrusters
    for (std::size_t i = 0; i < columns; ++i) {
      fields.push_back(ok && i < values.size() ? std::optional<double>(values[i]) : std::nullopt);
    }
  }
  return fields;
}

std::string runs_csv_header(const Study& study) {
  std::string header;
  for (const std::string& c : runs_csv_columns(study)) header += (header.empty() ? "" : ",") + c;
  return header + "\n";
}

std::string runs_csv_row(const Study& study, const StudyRun& run) {
  std::string row = std::to_string(run.sample);
  for (const StudyValue& v : run.values) row += "," + sanitize(v.text);
  row += "," + run.controller + "," + status_name(run.status) + "," + sanitize(run.reason);
  for (const std::optional<double>& v : metric_fields(study, run)) {
    row += ',';
    if (v) append_double(row, *v);
  }
  return row + "\n";
}

std::string runs_csv(const Study& study, const std::vector<StudyRun>& runs) {
  std::string csv = runs_csv_header(study);
  for (const StudyRun& run : runs) csv += runs_csv_row(study, run);
  return csv;
}

std::vector<StudyRun> read_runs_csv(const Study& study, const std::string& text,
                                    const std::string& source) {
  const std::vector<std::string> columns = runs_csv_columns(study);
  const std::size_t header_end = text.find('\n');
  if (header_end == std::string::npos) {
    throw StudyError(source + ":1: no header line (an empty or truncated runs.csv)");
  }
  const std::vector<std::size_t> position =
      column_positions(columns, split_csv(text.substr(0, header_end)), source + ":1: ");
  std::vector<StudyRun> runs;
  std::size_t start = header_end + 1;
  for (int line = 2; start < text.size(); ++line) {
    const std::string where = source + ":" + std::to_string(line) + ": ";
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) throw StudyError(where + "truncated row (no newline)");
    const std::vector<std::string> fields = split_csv(text.substr(start, end - start));
    start = end + 1;
    if (fields.size() != columns.size()) {
      throw StudyError(where + std::to_string(fields.size()) + " fields; expected " +
                       std::to_string(columns.size()));
    }
    std::vector<std::string> ordered;
    for (const std::size_t p : position) ordered.push_back(fields[p]);
    runs.push_back(read_run(study, ordered, columns, where));
  }
  return runs;
}

void sort_runs(const Study& study, std::vector<StudyRun>& runs) {
  const auto order = [&](const std::string& c) {
    return std::find(study.controllers.begin(), study.controllers.end(), c) -
           study.controllers.begin();
  };
  std::stable_sort(runs.begin(), runs.end(), [&](const StudyRun& a, const StudyRun& b) {
    if (a.sample != b.sample) return a.sample < b.sample;
    return order(a.controller) < order(b.controller);
  });
}

}  // namespace rovsmc
