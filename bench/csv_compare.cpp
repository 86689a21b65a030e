// rovsmc_csv_compare A.csv B.csv: how far two time-series CSVs of `rovsmc run` are apart, for
// checking an optimization against reference output (docs/performance.md). Prints, for the
// positions (x, y, z, psi) and for all columns: whether every number is bit-identical, the
// largest absolute difference, the largest difference relative to the column's largest
// magnitude over the run (normwise), and the largest pointwise relative difference where the
// value is at least 1e-3 in magnitude (near a zero crossing a pointwise ratio says nothing).
// Exit status 0 when the files have the same header and shape, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
};

bool read_table(const char* path, Table& table) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "rovsmc_csv_compare: cannot open %s\n", path);
    return false;
  }
  std::string line;
  std::getline(in, line);
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');) table.header.push_back(name);
  table.columns.assign(table.header.size(), {});
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      char* end = nullptr;
      table.columns[c].push_back(std::strtod(p, &end));  // nan, inf, -inf included
      p = *end == ',' ? end + 1 : end;
    }
  }
  return true;
}

struct Difference {
  bool identical = true;
  double absolute = 0.0;
  double normwise = 0.0;
  double pointwise = 0.0;
};

void accumulate(const std::vector<double>& a, const std::vector<double>& b, Difference& d) {
  double scale = 0.0;
  for (const double v : b) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool same = a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i]));
    d.identical = d.identical && same && std::signbit(a[i]) == std::signbit(b[i]);
    if (same) continue;
    const double diff = std::abs(a[i] - b[i]);
    d.absolute = std::max(d.absolute, diff);
    if (scale > 0.0) d.normwise = std::max(d.normwise, diff / scale);
    const double magnitude = std::max(std::abs(a[i]), std::abs(b[i]));
    if (magnitude >= 1e-3) d.pointwise = std::max(d.pointwise, diff / magnitude);
  }
}

void print(const char* name, const Difference& d) {
  std::printf(
      "  %-22s bit-identical: %-3s  max |a-b| %.3e  normwise %.3e  pointwise(|v|>=1e-3) %.3e\n",
      name, d.identical ? "yes" : "no", d.absolute, d.normwise, d.pointwise);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: rovsmc_csv_compare A.csv B.csv\n");
    return 1;
  }
  Table a, b;
  if (!read_table(argv[1], a) || !read_table(argv[2], b)) return 1;
  if (a.header != b.header || a.columns.empty() || a.columns[0].size() != b.columns[0].size()) {
    std::fprintf(stderr, "rovsmc_csv_compare: different header or number of rows\n");
    return 1;
  }
  Difference positions, all;
  for (std::size_t c = 0; c < a.header.size(); ++c) {
    const std::string& name = a.header[c];
    if (name == "x" || name == "y" || name == "z" || name == "psi") {
      accumulate(a.columns[c], b.columns[c], positions);
    }
    accumulate(a.columns[c], b.columns[c], all);
  }
  std::printf("%s vs %s: %zu rows\n", argv[1], argv[2], a.columns[0].size());
  print("positions (x,y,z,psi)", positions);
  print("all 42 columns", all);
  return 0;
}
