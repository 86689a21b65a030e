// A key path of the base scenario (study_reader.hpp's lookup), found through the field lists
// (scenario_fields.hpp: the keys `rovsmc scenario` writes), with its value when that is
// numeric: what the study and tuning files' keys are checked against.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "scenario_fields.hpp"
#include "scenario_tree.hpp"
#include "study_reader.hpp"

namespace rovsmc {

namespace {

using namespace detail;

// The archive that walks `parts` down the fields of the base scenario: at each level it
// collects the keys there and follows the one that matches.
class KeyFinder {
 public:
  KeyFinder(const std::vector<std::string>& parts, std::size_t depth, std::string walked,
            KeyLookup& out)
      : parts_(parts), depth_(depth), walked_(std::move(walked)), out_(out) {}

  void number(const Field& f, double v) { leaf(f.key, {v}); }
  void per_dof(const Field& f, const Vec4& v) {
    leaf(f.key, same_on_every_dof(v) ? std::vector<double>{v[0]}
                                     : std::vector<double>{v[0], v[1], v[2], v[3]});
  }
  void flag(const Field& f, bool) { leaf(f.key, {}); }
  void integer(const Field& f, std::uint64_t v) { leaf(f.key, {static_cast<double>(v)}); }
  void count(const Field& f, int v) { leaf(f.key, {static_cast<double>(v)}); }
  void choice(const Field& f, const auto&) { leaf(f.key, {}); }
  // One number for all thrusters: drawn or swept as that number; a list: swept whole.
  void per_thruster(const Field& f, const ThrustVector& v, int count) {
    leaf(f.key, count == 0 ? std::vector<double>{v[0]} : std::vector<double>{});
  }
  void text(const Field& f, const std::string&) { leaf(f.key, {}); }
  void vector3(const Field& f, const Vec3&) { leaf(f.key, {}); }  // swept whole, not drawn
  void shortcut(const Field& f, double v, const std::vector<ThrusterSpec>& layout) {
    if (layout.empty()) number(f, v);  // no such key with a layout
  }
  // A layout's thruster by its name, as --set takes it: thrusters.layout.NAME.KEY.
  void layout(const Field& f, const ThrusterParameters& t) {
    if (t.layout.empty()) return;
    level(f.key, [&](KeyFinder& a) {
      for (const ThrusterSpec& thruster : t.layout) {
        a.level(thruster.name, [&](KeyFinder& b) { fields(b, thruster); });
      }
    });
  }
  void gain(const Field& f, const GainLaw& g) {
    if (!g.adaptive) return per_dof(f, g.initial);  // a fixed gain is written as its value
    level(f.key, [&](KeyFinder& a) { adaptive_gain_fields(a, g); });
  }
  template <class Visit>
  void section(std::string_view key, Visit&& visit) {
    level(key, visit);
  }
  void nominal_vehicle(std::string_view key, const ClosedLoopParameters& loop) {
    if (loop.nominal_vehicle) section(key, [&](auto& a) { fields(a, *loop.nominal_vehicle); });
  }
  void controllers(std::string_view key, const std::vector<NamedController>& list) {
    level(key, [&](KeyFinder& a) {
      for (const NamedController& c : list) {
        a.level(c.name, [&](KeyFinder& b) {
          fields(b, c.parameters);
          fields(b, c.sampling);
          // A plugin's (or external law's) parameters, by name: controllers.NAME.parameters.P.
          if (external_law(c.parameters.law_type)) {
            b.level(kPluginParameters.key, [&](KeyFinder& d) {
              for (const PluginParameter& p : c.parameters.plugin.parameters) {
                d.leaf(p.name, p.values.size() == 1 ? p.values : std::vector<double>{});
              }
            });
          }
        });
      }
    });
  }

  // After the visit of a level: the part was not among its keys.
  void finish() {
    if (matched_ || !out_.why.empty()) return;
    const std::vector<std::string> names(keys_.begin(), keys_.end());
    out_.why = "no scenario key '" + join(walked_, part()) + "'" + did_you_mean(part(), names);
  }

 private:
  const std::string& part() const { return parts_[depth_]; }
  bool matches(std::string_view key) {
    keys_.emplace_back(key);
    if (matched_ || key != part()) return false;
    matched_ = true;
    return true;
  }
  void leaf(std::string_view key, std::vector<double> base) {
    if (!matches(key)) return;
    if (depth_ + 1 < parts_.size()) {
      out_.why = "'" + join(walked_, key) + "' has no sub-keys";
    } else {
      out_.base = std::move(base);
    }
  }
  template <class Visit>
  void level(std::string_view key, Visit&& visit) {
    if (!matches(key) || depth_ + 1 == parts_.size()) return;  // a whole map: not numeric
    KeyFinder sub(parts_, depth_ + 1, join(walked_, key), out_);
    visit(sub);
    sub.finish();
  }

  const std::vector<std::string>& parts_;
  std::size_t depth_;
  std::string walked_;
  KeyLookup& out_;
  std::vector<std::string_view> keys_;
  bool matched_ = false;
};

}  // namespace

KeyLookup detail::lookup(const Scenario& base, const std::string& key) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  KeyLookup out;
  KeyFinder top(parts, 0, "", out);
  fields(top, base);
  top.finish();
  return out;
}

}  // namespace rovsmc
