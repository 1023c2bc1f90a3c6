// network: the seed and the impairments of the links between the processes.

#include <cmath>
#include <string>

#include "parse_sections.hpp"

namespace smcpc::config::detail {
namespace {

static_assert(schema_enum_is("network.impairments[].flow", Flow::pose, "pose") &&
              schema_enum_is("network.impairments[].flow", Flow::prediction, "prediction") &&
              schema_enum_is("network.impairments[].flow", Flow::command, "command") &&
              schema_enum_is("network.impairments[].flow", Flow::any, "any"));

// A number of `row` inside the row's interval (Reader checks only its sign).
void read_within(Reader& r, const MapView& m, const SchemaEntry& row, const char* what,
                 double& into) {
  const Cursor* c = m.get(row);
  if (c == nullptr) return;
  const auto v = r.number(*c, row);
  if (!v) return;
  if (row.interval.contains(*v)) {
    into = *v;
  } else {
    r.fail(*c, std::string("expected ") + what + " in " + interval_text(row.interval) + ", got " +
                   Reader::describe(c->node));
  }
}

// [min, max]: two whole numbers of steps, min <= max.
void read_extra_delay(Reader& r, const MapView& m, ImpairmentConfig& out) {
  constexpr const SchemaEntry& row = schema_at("network.impairments[].extra_delay");
  const Cursor* c = m.get(row);
  if (c == nullptr) return;
  const auto d = r.numbers(*c, row);
  if (!d) return;
  const double lo = (*d)[0];
  const double hi = (*d)[1];
  constexpr double kMaxSteps = 1e6;
  if (lo != std::floor(lo) || hi != std::floor(hi) || hi > kMaxSteps) {
    r.fail(*c, "expected two whole numbers of steps [min, max] (at most 1000000), got " +
                   Reader::describe(c->node));
  } else if (lo > hi) {
    r.fail(*c, "expected [min, max] with min <= max, got min " + format_number(lo) + " > max " +
                   format_number(hi));
  } else {
    out.extra_delay = {static_cast<int>(lo), static_cast<int>(hi)};
  }
}

// A chain whose lost runs last `burst` samples on average has good runs of
// burst (1 - loss) / loss samples: at least one, so loss <= burst / (burst + 1).
void check_burst(Reader& r, const MapView& m, const ImpairmentConfig& e) {
  constexpr const SchemaEntry& row = schema_at("network.impairments[].burst");
  const Cursor* c = m.get(row);
  if (c == nullptr || e.burst <= 1.0 || e.loss >= 1.0) return;
  const double most = e.burst / (e.burst + 1.0);
  if (e.loss > most) {
    r.fail(*c, "a mean run of " + format_number(e.burst) + " lost samples cannot give loss " +
                   format_number(e.loss) +
                   ": the good runs between would be shorter than one "
                   "sample (loss <= burst / (burst + 1) = " +
                   format_number(most) + "; burst: 1 makes the losses independent)");
  }
}

void read_impairment(Reader& r, const Cursor& element, const MapView& m, ParsedScenario& out) {
  ImpairmentConfig e;
  ImpairmentMarks marks;
  e.mark = r.mark(element);
  r.read(m, schema_at("network.impairments[].flow"), e.flow);
  if (const Cursor* c = m.get(schema_at("network.impairments[].from"))) {
    marks.from = read_names(r, *c, "a list of agent names");
    for (const NameRef& n : marks.from) e.from.push_back(n.name);
  }
  if (const Cursor* c = m.get(schema_at("network.impairments[].to"))) {
    if (e.flow != Flow::prediction) {
      r.fail(*c,
             "'to' names the receivers of a prediction, and this entry's flow is not "
             "prediction (pose and command samples have one receiver: the agent's own "
             "controller or actuator; select them with 'from')");
    } else {
      marks.to = read_names(r, *c, "a list of agent names");
      for (const NameRef& n : marks.to) e.to.push_back(n.name);
    }
  }
  read_within(r, m, schema_at("network.impairments[].loss"), "a probability", e.loss);
  read_within(r, m, schema_at("network.impairments[].burst"), "a mean run length", e.burst);
  check_burst(r, m, e);
  read_extra_delay(r, m, e);
  out.scenario.network.impairments.push_back(std::move(e));
  out.impairments.push_back(std::move(marks));
}

}  // namespace

void read_network(Reader& r, const Cursor& at, ParsedScenario& out) {
  const std::optional<MapView> m = r.map(at, schema_at("network"));
  if (!m) return;
  r.read(*m, schema_at("network.seed"), out.scenario.network.seed);
  constexpr const SchemaEntry& rows = schema_at("network.impairments");
  const Cursor* c = m->get(rows);
  if (c == nullptr) return;
  const auto list = r.list(*c, "a list of impairments");
  if (!list) return;
  for (const Cursor& element : *list) {
    if (const std::optional<MapView> e = r.map(element, rows)) {
      read_impairment(r, element, *e, out);
    }
  }
}

}  // namespace smcpc::config::detail
