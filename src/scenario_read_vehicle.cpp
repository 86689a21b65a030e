// The scenario reader's vehicle blocks (scenario_reader.hpp): nominal_vehicle, the nominal
// model itself, and a thruster layout, each value checked where it is read.
#include <string>
#include <utility>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "rovsmc/thrusters.hpp"
#include "scenario_fields.hpp"
#include "scenario_reader.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

// nominal_vehicle is the nominal model itself, in place of nominal_scale x vehicle. Its missing
// keys keep the values of that default nominal model (0.8 x the plant's), so that
// `--set nominal_vehicle.mass=4` changes one parameter of the model and nothing else. A
// nominal_scale other than the default would then mean nothing: it is rejected.
void Reader::read_nominal_vehicle(const Tree& root, ClosedLoopParameters& loop) {
  const double default_scale = ClosedLoopParameters{}.nominal_scale;
  if (loop.nominal_scale != default_scale) {
    const std::string given = location(root.key("nominal_vehicle")->origin, source());
    fail_relation({"nominal_scale"}, "nominal_scale",
                  number_text(loop.nominal_scale) + " conflicts with nominal_vehicle (given at " +
                      given +
                      "), which is the nominal model itself; remove nominal_scale (or set it to " +
                      number_text(default_scale) +
                      ") and give the model in nominal_vehicle, or remove nominal_vehicle",
                  "nominal_scale (model = nominal_scale x vehicle) or nominal_vehicle (the model's "
                  "own values), not both");
  }
  VehicleParameters nominal = scaled(loop.plant, loop.nominal_scale);
  FieldReader(*this, root, "", "", nullptr).section("nominal_vehicle", [&](auto& a) {
    fields(a, nominal);
  });
  loop.nominal_vehicle = nominal;
}

// A layout: 1..kMaxThrusters maps of fields(ThrusterSpec), each thruster's missing limits and
// lag those of the section (`t`, read before), then layout_problem()'s checks, each located at
// the thruster and key at fault. angle_deg and lever_arm given with it are refused: they only
// describe the paper's shortcut, which a layout replaces.
void Reader::read_layout(const Tree& section, const std::string& path, ThrusterParameters& t,
                         const std::vector<const Key*>& shortcut_given) {
  const Tree* n = section.find(kLayout.key);
  if (n == nullptr) return;
  const std::string p = join(path, kLayout.key);
  const std::string count = "1 to " + std::to_string(kMaxThrusters) + " thrusters";
  if (!shortcut_given.empty()) {
    const Key& k = *shortcut_given.front();
    fail(k.origin, join(path, k.name),
         "describes the paper's five thrusters of eq. (7) and means nothing with a layout "
         "(given at " +
             location(section.key(kLayout.key)->origin, source()) + "); remove it",
         "angle_deg and lever_arm without a layout, or a layout without them");
  }
  if (n->kind != Tree::Kind::kList || n->children.empty()) {
    fail(n->origin, p,
         n->kind == Tree::Kind::kList ? "no thrusters"
                                      : "expected a list of thrusters, found " + describe(*n),
         count + ", each a map of name, position, direction, ...");
  }
  if (n->children.size() > static_cast<std::size_t>(kMaxThrusters)) {
    fail(n->origin, p, std::to_string(n->children.size()) + " thrusters", count);
  }
  const std::vector<std::string_view> keys = keys_of([](auto& a) {
    ThrusterSpec spec;
    fields(a, spec);
  });
  t.layout.clear();
  for (std::size_t i = 0; i < n->children.size(); ++i) {
    const Tree& entry = n->children[i];
    const std::string ep = p + "[" + std::to_string(i) + "]";
    if (entry.kind != Tree::Kind::kMap) {
      fail(entry.origin, ep,
           "expected a thruster (a map of name, position, direction, ...), "
           "found " +
               describe(entry));
    }
    check_keys(entry, ep, keys);
    ThrusterSpec spec;
    spec.max_forward = t.max_forward;
    spec.max_backward = t.max_backward;
    spec.time_constant = t.time_constant;
    FieldReader reader(*this, entry, ep, "", nullptr, /*thruster=*/true);
    fields(reader, spec);
    t.layout.push_back(std::move(spec));
  }
  const auto problem = layout_problem(t);
  if (!problem) return;
  // "layout[2].direction": the value of that key of thruster 2; "layout": the list.
  const Origin* at = &n->origin;
  if (problem->index >= 0) {
    const Tree& entry = n->children[static_cast<std::size_t>(problem->index)];
    const std::size_t dot = problem->key.find("].");
    const Tree* value =
        dot == std::string::npos ? nullptr : entry.find(problem->key.substr(dot + 2));
    at = value ? &value->origin : &entry.origin;
  }
  if (problem->rank_deficient) {
    throw UnactuatedLayoutError(message(location(*at, source()), join(path, problem->key),
                                        problem->problem, problem->allowed),
                                t);
  }
  fail(*at, join(path, problem->key), problem->problem, problem->allowed);
}

}  // namespace rovsmc::detail
