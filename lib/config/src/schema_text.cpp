// The texts of a schema row that both generated documents show.

#include <sstream>

#include "smcpc/config/schema.hpp"
#include "suggest.hpp"

namespace smcpc::config {
namespace {

std::string numbers_of(const SchemaEntry& e) {
  std::string text = "[";
  for (std::size_t i = 0; i < e.count && i < e.value.size(); ++i) {
    text += (i == 0 ? "" : ", ") + format_number(e.value[i]);
  }
  return text + "]";
}

std::string number_range(const Interval& i) {
  const bool unbounded_above = i.hi == kInfinity;
  if (i.lo == -kInfinity && unbounded_above) return "finite";
  if (i.lo == 0.0 && unbounded_above) return i.lo_closed ? ">= 0" : "> 0";
  return "in " + interval_text(i);
}

std::string integer_range(long long lo, long long hi) {
  return hi == kNoMaximum ? ">= " + std::to_string(lo)
                          : std::to_string(lo) + ".." + std::to_string(hi);
}

std::string keys_range(const SchemaEntry& e) {
  if (!e.keys_like.empty()) return "the keys of " + std::string(e.keys_like);
  if (e.is_placeholder() && !e.keys.empty()) return "keys: " + detail::join(e.keys);
  return {};
}

std::string base_range(const SchemaEntry& e) {
  switch (e.type) {
    case KeyType::map:
      return keys_range(e);
    case KeyType::list:
      return e.count > 0 ? "at least " + std::to_string(e.count) : std::string();
    case KeyType::text:
      return "non-empty";
    case KeyType::name:
    case KeyType::names:
      return "only " + std::string(kNameCharacters);
    case KeyType::host:
      return "only " + std::string(kHostCharacters);
    case KeyType::address:
      return "dotted quad, such as 127.0.0.1";
    case KeyType::addresses:
      return "each a dotted quad";
    case KeyType::keyword:
      return detail::join(e.values);
    case KeyType::keyword_or_map:
      return detail::join(e.values) + ", or a map of the keys below";
    case KeyType::boolean:
      return "true, false";
    case KeyType::number:
      return number_range(e.interval);
    case KeyType::numbers:
      return "each " + number_range(e.interval) +
             (e.values.empty() ? std::string() : ", or " + detail::join(e.values));
    case KeyType::integer:
      return integer_range(e.min, e.max);
    case KeyType::steps:
      return ">= 0";
    case KeyType::seed:
      return "0..2^64-1";
  }
  return {};
}

}  // namespace

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string interval_text(const Interval& i) {
  return (i.lo_closed ? "[" : "(") + format_number(i.lo) + ", " + format_number(i.hi) +
         (i.hi_closed ? "]" : ")");
}

std::string schema_type_text(const SchemaEntry& e) {
  switch (e.type) {
    case KeyType::map:
      return "map";
    case KeyType::list:
      return "list of maps";
    case KeyType::text:
      return "string";
    case KeyType::name:
      return "name";
    case KeyType::names:
      return e.count > 0 ? "list of " + std::to_string(e.count) + " names" : "list of names";
    case KeyType::host:
      return "host name";
    case KeyType::address:
      return "IPv4 address";
    case KeyType::addresses:
      return "list of IPv4 addresses";
    case KeyType::keyword:
      return "keyword";
    case KeyType::keyword_or_map:
      return "keyword or map";
    case KeyType::boolean:
      return "boolean";
    case KeyType::number:
      return "number";
    case KeyType::numbers:
      return "list of " + std::to_string(e.count) + " numbers";
    case KeyType::integer:
    case KeyType::steps:
    case KeyType::seed:
      return "integer";
  }
  return {};
}

std::string schema_range_text(const SchemaEntry& e) {
  std::string range = base_range(e);
  if (!e.constraint.empty()) {
    range += (range.empty() ? "" : "; ") + std::string(e.constraint);
  }
  return range;
}

std::string schema_default_text(const SchemaEntry& e) {
  if (e.required) return "required";
  if (!e.default_text.empty()) return std::string(e.default_text);
  if (!e.has_value) return {};
  return e.type == KeyType::numbers ? numbers_of(e) : format_number(e.value[0]);
}

}  // namespace smcpc::config
