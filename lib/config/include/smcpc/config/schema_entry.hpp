#pragma once
// What one key of the scenario file is: the type of one row of the schema
// table (schema_table.hpp), and the constexpr builders the table is written
// with. A builder per value type keeps each row short and makes the fields
// that matter for that type the ones it must give.

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>

namespace smcpc::config {

enum class KeyType {
  map,             ///< the keys below it; a `<placeholder>` child stands for its `keys`
  list,            ///< a list of maps, each with the keys below `path[]`
  text,            ///< a non-empty string
  name,            ///< a name: only kNameCharacters
  names,           ///< a list of names (references to other entries)
  host,            ///< a host label: kHostCharacters
  address,         ///< an IPv4 dotted quad
  addresses,       ///< a list of IPv4 dotted quads
  keyword,         ///< one of `values`
  keyword_or_map,  ///< one of `values`, or a map of the keys below it
  boolean,
  number,   ///< a finite number in `interval`
  numbers,  ///< `count` finite numbers, each in `interval`, or one of `values`
  integer,  ///< an integer in min..max
  steps,    ///< a delay: an integer >= 0 [steps]
  seed,     ///< an integer 0..2^64-1
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The numbers a number may take: (lo, hi), [lo, hi], or half-open.
struct Interval {
  double lo = -kInfinity;
  double hi = kInfinity;
  bool lo_closed = false;
  bool hi_closed = false;

  constexpr bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
};

inline constexpr Interval kAnyNumber{};
inline constexpr Interval kPositive{0.0, kInfinity, false, false};
inline constexpr Interval kNonNegative{0.0, kInfinity, true, false};

/// An integer's upper bound when it has none (what the reader calls ">= lo").
inline constexpr long long kNoMaximum = std::numeric_limits<int>::max();

/// Names of clouds, agents and gateways: they become CSV fields, DDS partition
/// names and --set path segments, where ',', '*' or '.' would mean something.
inline constexpr std::string_view kNameCharacters = "letters, digits, '-' and '_'";
constexpr bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_';
}
/// Host labels (hosts.<process>) name machines as `smcpc launch --host` does:
/// host names and addresses, so '.' too.
inline constexpr std::string_view kHostCharacters = "letters, digits, '-', '_' and '.'";
constexpr bool is_host_character(char c) {
  return is_name_character(c) || c == '.';
}

/// One key of the scenario file. Paths: "a.b" is key b in map a; "a[].b" is
/// key b in every element of list a; "a.<x>" is every key of map a, the names
/// `keys` lists (or, when empty, names the scenario itself defines).
struct SchemaEntry {
  std::string_view path;
  KeyType type = KeyType::map;
  std::string_view unit;
  std::string_view meaning;
  bool required = false;
  bool has_value = false;                    ///< `value` holds the default
  std::array<double, 3> value{};             ///< number, numbers, integer, seed: the default
  std::string_view default_text;             ///< the default otherwise, or where it comes from
  Interval interval;                         ///< number, numbers
  long long min = 0;                         ///< integer
  long long max = 0;                         ///< integer
  std::size_t count = 0;                     ///< numbers, names: exactly; list: at least
  std::span<const std::string_view> values;  ///< keyword: the allowed; numbers: a keyword instead
  std::span<const std::string_view> keys;    ///< `<placeholder>`: the keys it stands for
  std::string_view keys_like;                ///< map: takes the keys of this other map
  std::string_view constraint;               ///< checked besides the type and range

  /// The last segment: the key as written in the file.
  constexpr std::string_view key() const {
    const std::size_t dot = path.rfind('.');
    return dot == std::string_view::npos ? path : path.substr(dot + 1);
  }
  constexpr bool is_placeholder() const { return key().starts_with('<'); }

  constexpr SchemaEntry make_required() const {
    SchemaEntry e = *this;
    e.required = true;
    return e;
  }
  /// A default that is not a literal value ("agents[].mass").
  constexpr SchemaEntry defaults_to(std::string_view text) const {
    SchemaEntry e = *this;
    e.default_text = text;
    return e;
  }
  constexpr SchemaEntry also(std::string_view text) const {
    SchemaEntry e = *this;
    e.constraint = text;
    return e;
  }
  constexpr SchemaEntry with_unit(std::string_view text) const {
    SchemaEntry e = *this;
    e.unit = text;
    return e;
  }
  constexpr SchemaEntry with_count(std::size_t n) const {
    SchemaEntry e = *this;
    e.count = n;
    return e;
  }
  /// For a placeholder: the key names it stands for.
  constexpr SchemaEntry for_keys(std::span<const std::string_view> names) const {
    SchemaEntry e = *this;
    e.keys = names;
    return e;
  }
  /// For numbers: a keyword accepted instead (zeta: auto).
  constexpr SchemaEntry or_keyword(std::span<const std::string_view> words) const {
    SchemaEntry e = *this;
    e.values = words;
    return e;
  }
  /// For a map: the keys of another map.
  constexpr SchemaEntry keys_of(std::string_view other) const {
    SchemaEntry e = *this;
    e.keys_like = other;
    return e;
  }
};

namespace schema_rows {

constexpr SchemaEntry row(std::string_view path, KeyType type, std::string_view meaning) {
  SchemaEntry e;
  e.path = path;
  e.type = type;
  e.meaning = meaning;
  return e;
}

constexpr SchemaEntry section(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::map, meaning);
}
/// A list of maps with at least `min_count` elements.
constexpr SchemaEntry list(std::string_view path, std::size_t min_count, std::string_view meaning) {
  return row(path, KeyType::list, meaning).with_count(min_count);
}
constexpr SchemaEntry text(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::text, meaning);
}
constexpr SchemaEntry name(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::name, meaning);
}
constexpr SchemaEntry names(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::names, meaning);
}
constexpr SchemaEntry addresses(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::addresses, meaning);
}
constexpr SchemaEntry host(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::host, meaning);
}
constexpr SchemaEntry address(std::string_view path, std::string_view fallback,
                              std::string_view meaning) {
  return row(path, KeyType::address, meaning).defaults_to(fallback);
}
constexpr SchemaEntry keyword(std::string_view path, std::span<const std::string_view> values,
                              std::string_view fallback, std::string_view meaning) {
  SchemaEntry e = row(path, KeyType::keyword, meaning).defaults_to(fallback);
  e.values = values;
  return e;
}
/// A keyword, or a map of the keys below it (launch.restart.<kind>).
constexpr SchemaEntry keyword_or_map(std::string_view path,
                                     std::span<const std::string_view> values,
                                     std::string_view fallback, std::string_view meaning) {
  SchemaEntry e = keyword(path, values, fallback, meaning);
  e.type = KeyType::keyword_or_map;
  return e;
}
constexpr SchemaEntry boolean(std::string_view path, bool fallback, std::string_view meaning) {
  return row(path, KeyType::boolean, meaning).defaults_to(fallback ? "true" : "false");
}
/// A number without a literal default (required, or defaults_to something).
constexpr SchemaEntry number(std::string_view path, std::string_view unit, Interval range,
                             std::string_view meaning) {
  SchemaEntry e = row(path, KeyType::number, meaning).with_unit(unit);
  e.interval = range;
  return e;
}
constexpr SchemaEntry number(std::string_view path, std::string_view unit, Interval range,
                             double fallback, std::string_view meaning) {
  SchemaEntry e = number(path, unit, range, meaning);
  e.has_value = true;
  e.value = {fallback, 0.0, 0.0};
  return e;
}
constexpr SchemaEntry numbers(std::string_view path, std::size_t count, std::string_view unit,
                              Interval range, std::string_view meaning) {
  SchemaEntry e = number(path, unit, range, meaning).with_count(count);
  e.type = KeyType::numbers;
  return e;
}
constexpr SchemaEntry numbers(std::string_view path, std::size_t count, std::string_view unit,
                              Interval range, std::array<double, 3> fallback,
                              std::string_view meaning) {
  SchemaEntry e = numbers(path, count, unit, range, meaning);
  e.has_value = true;
  e.value = fallback;
  return e;
}
constexpr SchemaEntry integer(std::string_view path, std::string_view unit, long long lo,
                              long long hi, std::string_view meaning) {
  SchemaEntry e = row(path, KeyType::integer, meaning).with_unit(unit);
  e.min = lo;
  e.max = hi;
  return e;
}
constexpr SchemaEntry integer(std::string_view path, std::string_view unit, long long lo,
                              long long hi, long long fallback, std::string_view meaning) {
  SchemaEntry e = integer(path, unit, lo, hi, meaning);
  e.has_value = true;
  e.value = {static_cast<double>(fallback), 0.0, 0.0};
  return e;
}
constexpr SchemaEntry steps(std::string_view path, std::string_view meaning) {
  return row(path, KeyType::steps, meaning).with_unit("steps");
}
constexpr SchemaEntry seed(std::string_view path, long long fallback, std::string_view meaning) {
  SchemaEntry e = row(path, KeyType::seed, meaning);
  e.has_value = true;
  e.value = {static_cast<double>(fallback), 0.0, 0.0};
  return e;
}

}  // namespace schema_rows

}  // namespace smcpc::config
