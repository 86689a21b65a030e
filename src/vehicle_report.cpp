#include "rovsmc/vehicle_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "json_documents.hpp"
#include "json_text.hpp"
#include "rovsmc/dof.hpp"
#include "rovsmc/output_file.hpp"
#include "scenario_fields.hpp"

namespace rovsmc {

namespace {

using detail::Json;

constexpr std::array<const char*, kDof> kDofRows = {"X", "Y", "Z", "N"};
constexpr std::array<const char*, kDof> kDofUnits = {"N", "N", "N", "N m"};
constexpr const char* kFrame = "body: x forward, y starboard, z down (Fossen, SNAME)";

// One parameter of the vehicle as the scenario's field list declares it (scenario_fields.hpp:
// its key path, unit and meaning), so that the report cannot disagree with the schema.
struct Parameter {
  std::string section;  // "" or "added_mass", ...
  std::string key;
  std::string unit;
  std::string meaning;
  double value = 0.0;
};

class ParameterList {
 public:
  std::vector<Parameter> rows;
  void number(const detail::Field& f, double v) {
    rows.push_back({section_, std::string(f.key), std::string(f.unit), std::string(f.meaning), v});
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    section_ = key;
    visit(*this);
    section_.clear();
  }

 private:
  std::string section_;
};

std::vector<Parameter> parameters_of(const VehicleParameters& plant) {
  ParameterList list;
  detail::fields(list, plant);
  return list.rows;
}

std::string number(double v) {
  return format_double(v);
}

std::string vector_text(const Vec3& v) {
  return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
}

// Rows of cells as columns padded to their widest cell, each line indented by two spaces.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = " ";
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += ' ' + row[c];
      if (c + 1 < row.size()) line.append(width[c] - row[c].size(), ' ');
    }
    out += line + '\n';
  }
  return out;
}

AllocationRank rank_of(const Thrusters& t) {
  return allocation_rank(t.allocation_matrix(), t.count());
}

// `v` to `digits` significant digits, for numbers a person reads rather than a program.
std::string digits(double v, int digits) {
  std::array<char, 32> buffer;
  std::snprintf(buffer.data(), buffer.size(), "%.*g", digits, v);
  return buffer.data();
}

// "-0.196 Y + 0.981 N": a unit direction of body force/moment, 3 digits, zero components left
// out, an axis alone by its name ("Z").
std::string direction_text(const Vec4& d) {
  std::string out;
  for (int j = 0; j < kDof; ++j) {
    const double v = d[j];
    if (std::abs(v) < 5e-4) continue;
    const std::string magnitude = std::abs(v) > 1.0 - 5e-4 ? "" : digits(std::abs(v), 3) + " ";
    out += (out.empty() ? (v < 0 ? "-" : "") : (v < 0 ? " - " : " + ")) + magnitude +
           kDofRows[static_cast<std::size_t>(j)];
  }
  return out;
}

// B's singular values (4 digits; "0" for those the rank does not count) and its rank.
std::string singular_values_text(const AllocationRank& rank, int n) {
  std::string out = "  singular values of B:";
  for (int k = 0; k < std::min(n, kDof); ++k) {
    out += " " + (k < rank.rank ? digits(rank.singular_values[k], 4) : std::string("0"));
  }
  return out + "\n  rank of B: " + std::to_string(rank.rank) + "\n";
}

// The allocation matrix's rows and columns, a thruster per column.
std::string matrix_text(const AllocationMatrix& b, const std::vector<ThrusterSpec>& layout) {
  std::vector<std::vector<std::string>> rows(1, std::vector<std::string>{""});
  for (const ThrusterSpec& s : layout) rows[0].push_back(s.name);
  for (int r = 0; r < kDof; ++r) {
    rows.push_back({kDofRows[static_cast<std::size_t>(r)]});
    for (std::size_t c = 0; c < layout.size(); ++c) {
      rows.back().push_back(number(b(r, static_cast<Eigen::Index>(c))));
    }
  }
  return "\nAllocation matrix B (4 x " + std::to_string(layout.size()) +
         "), body force (X, Y, Z, N) = B f:\n" + table(rows);
}

std::string parameters_text(const VehicleParameters& plant) {
  std::vector<std::vector<std::string>> rows;
  for (const Parameter& p : parameters_of(plant)) {
    rows.push_back(
        {(p.section.empty() ? "" : p.section + ".") + p.key, number(p.value), p.unit, p.meaning});
  }
  const VehicleModel model(plant);
  const Vec4 m = model.inertia();
  std::string out = "Rigid body and hydrodynamics (SNAME derivatives):\n" + table(rows);
  out += "  inertia M = diag(m - X_udot, m - Y_vdot, m - Z_wdot, I_z - N_rdot): " + number(m[0]) +
         " kg, " + number(m[1]) + " kg, " + number(m[2]) + " kg, " + number(m[3]) + " kg m^2\n";
  out += "  net buoyancy W_B - W: " + number(plant.buoyancy - plant.weight) +
         " N (positive: rises when unpowered)\n";
  return out;
}

std::string thrusters_text(const ThrusterParameters& p, const std::vector<ThrusterSpec>& layout) {
  std::string out = "\nThrusters: " + std::to_string(layout.size()) +
                    (p.saturate ? ", saturation on (each command clamped to its limits)\n"
                                : ", saturation off (thrusters.saturate: the limits are not "
                                  "applied)\n");
  std::vector<std::vector<std::string>> rows = {{"name", "position [m]", "direction",
                                                 "max_forward [N]", "max_backward [N]",
                                                 "time_constant [s]"}};
  for (const ThrusterSpec& s : layout) {
    rows.push_back({s.name, vector_text(s.position), vector_text(s.direction),
                    number(s.max_forward), number(s.max_backward), number(s.time_constant)});
  }
  return out + table(rows);
}

std::string matrices_text(const Thrusters& t, const std::vector<ThrusterSpec>& layout) {
  const int n = t.count();
  std::vector<std::vector<std::string>> p_rows = {{"", "X", "Y", "Z", "N"}};
  for (int r = 0; r < n; ++r) {
    p_rows.push_back({layout[static_cast<std::size_t>(r)].name});
    for (int c = 0; c < kDof; ++c)
      p_rows.back().push_back(number(t.allocation_pseudoinverse()(r, c)));
  }
  return matrix_text(t.allocation_matrix(), layout) + singular_values_text(rank_of(t), n) +
         "\nPseudo-inverse B+ = B^T (B B^T)^-1 (" + std::to_string(n) +
         " x 4), f_cmd = clamp(B+ tau):\n" + table(p_rows);
}

std::string ranges_text(const Thrusters& t) {
  std::string out = "\nRange of each DOF alone within the limits (the other three zero):\n";
  std::vector<std::vector<std::string>> rows;
  for (int j = 0; j < kDof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const DofRange r = dof_range(t, j);
    const std::string label =
        std::string(kDofNames[i].name) + " " + kDofRows[i] + " [" + kDofUnits[i] + "]";
    if (r.bounded()) {
      rows.push_back({label, number(r.min), "...", number(r.max)});
    } else {
      rows.push_back({label, "unbounded (saturation off)"});
    }
  }
  return out + table(rows);
}

}  // namespace

std::string vehicle_report_text(const VehicleParameters& plant,
                                const ThrusterParameters& thrusters) {
  const Thrusters t(thrusters);
  const std::vector<ThrusterSpec> layout = t.layout();
  return std::string("Vehicle (the plant); frame ") + kFrame +
         "; DOF order surge X, sway Y, heave Z, yaw N\n\n" + parameters_text(plant) +
         thrusters_text(thrusters, layout) + matrices_text(t, layout) + ranges_text(t);
}

std::string unactuated_layout_text(const ThrusterParameters& thrusters) {
  const std::vector<ThrusterSpec> layout = resolved_layout(thrusters);
  const AllocationMatrix b = allocation_matrix(layout);
  const AllocationRank rank = allocation_rank(b, static_cast<int>(layout.size()));
  std::string out = std::string("Thruster layout; frame ") + kFrame +
                    "; DOF order surge X, sway Y, heave Z, yaw N\n" +
                    thrusters_text(thrusters, layout) + matrix_text(b, layout) +
                    singular_values_text(rank, static_cast<int>(layout.size()));
  out +=
      "\nDirections of body force/moment (X, Y, Z, N) that no thrust reaches (B f has no "
      "component along them):\n";
  for (const Vec4& d : rank.unactuated) out += "  " + direction_text(d) + "\n";
  return out;
}

namespace detail {
Json vehicle_report_document(const VehicleParameters& plant, const ThrusterParameters& thrusters) {
  const Thrusters t(thrusters);
  const int n = t.count();
  Json j;
  j["frame"] = kFrame;
  Json values = Json::object(), units = Json::object();
  for (const Parameter& p : parameters_of(plant)) {
    if (p.section.empty()) {
      values[p.key] = p.value;
      units[p.key] = p.unit;
    } else {
      values[p.section][p.key] = p.value;
      units[p.section][p.key] = p.unit;
    }
  }
  j["vehicle"] = values;
  j["vehicle_units"] = units;
  const Vec4 m = VehicleModel(plant).inertia();
  j["inertia"] = {m[0], m[1], m[2], m[3]};
  j["net_buoyancy"] = plant.buoyancy - plant.weight;
  j["saturate"] = thrusters.saturate;
  Json list = Json::array();
  for (const ThrusterSpec& s : t.layout()) {
    list.push_back({{"name", s.name},
                    {"position", {s.position.x(), s.position.y(), s.position.z()}},
                    {"direction", {s.direction.x(), s.direction.y(), s.direction.z()}},
                    {"max_forward", s.max_forward},
                    {"max_backward", s.max_backward},
                    {"time_constant", s.time_constant}});
  }
  j["thrusters"] = list;
  Json b = Json::array(), pinv = Json::array();
  for (int r = 0; r < kDof; ++r) {
    Json row = Json::array();
    for (int c = 0; c < n; ++c) row.push_back(t.allocation_matrix()(r, c));
    b.push_back(row);
  }
  for (int r = 0; r < n; ++r) {
    Json row = Json::array();
    for (int c = 0; c < kDof; ++c) row.push_back(t.allocation_pseudoinverse()(r, c));
    pinv.push_back(row);
  }
  j["allocation_matrix"] = b;
  j["allocation_pseudoinverse"] = pinv;
  j["rank"] = rank_of(t).rank;
  Json ranges = Json::object();
  for (int d = 0; d < kDof; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const DofRange r = dof_range(t, d);
    ranges[kDofNames[i].name] = {
        {"min", r.min}, {"max", r.max}, {"unit", kDofUnits[i]}, {"bounded", r.bounded()}};
  }
  j["dof_range"] = ranges;
  return j;
}
}  // namespace detail

std::string vehicle_report_json(const VehicleParameters& plant,
                                const ThrusterParameters& thrusters) {
  return detail::json_text(detail::vehicle_report_document(plant, thrusters));
}

}  // namespace rovsmc
